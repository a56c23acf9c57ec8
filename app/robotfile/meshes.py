"""Reading the mesh files a URDF names, keeping their own look (trimesh; imported where it is used).

A visual mesh keeps what the file says about its appearance, as RViz shows it: COLLADA and glTF/GLB materials and
textures, an OBJ's MTL, per-vertex colours (PLY, OBJ). Each mesh comes back as a list of parts (trimesh.Trimesh with
their visuals, in the mesh file's frame, scale applied), so the viewer can hand them to the browser as they are. A
part with no appearance of its own (a plain STL) is marked so: the viewer paints it with the link's URDF <material>,
or the robot's colour when the link has none.

A collision mesh is one trimesh.Trimesh (parts concatenated, appearance dropped): the geometry collision checking uses.

A COLLADA file with bytes after its closing `</COLLADA>` (KUKA's LBR iiwa meshes in ROS-Industrial's kuka_experimental
carry ~79 kB of NULs and a stray fragment there; RViz draws them) is read up to that tag, and the caller is told how
many bytes were left: a warning, not a link drawn without its mesh.

COLLADA's `<unit meter="...">` is applied (RViz does; trimesh records it but leaves the vertices as written), so a
mesh authored in millimetres is drawn at its true size. COLLADA's up_axis is left as written (every ROS description
package we know writes Z_UP).
"""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

if TYPE_CHECKING:
    import trimesh

_UNIT = re.compile(rb"<unit\b[^>]*\bmeter\s*=\s*\"([^\"]+)\"")
_COLLADA_END = b"</COLLADA>"


class MeshPart(NamedTuple):
    """One piece of a mesh file: mesh (vertices [m] in the file's frame) and whether it carries its own look
    (material, texture or vertex colours)."""

    mesh: trimesh.Trimesh
    own_look: bool


class MeshReadError(Exception):
    """A mesh file that exists but cannot be read as a mesh (the message says why)."""


def _collada_unit(path: Path) -> float:
    """The `<unit meter>` of a COLLADA file [m per file unit], 1 when absent."""
    with path.open("rb") as f:
        head = f.read(8192)
    m = _UNIT.search(head)
    try:
        value = float(m.group(1)) if m else 1.0
    except ValueError:
        return 1.0
    return value if np.isfinite(value) and value > 0 else 1.0


def _has_look(part: trimesh.Trimesh) -> bool:
    import trimesh

    vis = part.visual
    if isinstance(vis, trimesh.visual.TextureVisuals):
        return vis.material is not None
    return bool(getattr(vis, "defined", False))


def _load(path: Path) -> tuple[list[trimesh.Trimesh], float, int]:
    """(the triangle meshes in the file (scene transforms applied), the file's unit [m], the bytes after a COLLADA
    file's closing tag that were not read: 0 for a whole file)."""
    import trimesh

    unit = 1.0
    ignored = 0
    dae = path.suffix.lower() == ".dae"
    if dae:
        try:
            import collada  # noqa: F401  (trimesh reads COLLADA through pycollada)
        except ImportError:
            raise MeshReadError("COLLADA meshes need pycollada (pip install pycollada)") from None
        unit = _collada_unit(path)
    try:
        loaded = trimesh.load(str(path))
    except Exception as e:  # trimesh raises many kinds for bad files
        head = _collada_head(path) if dae else None
        if head is None:
            raise MeshReadError(str(e) or type(e).__name__) from None
        try:
            resolver = trimesh.resolvers.FilePathResolver(str(path))  # textures beside the file
            loaded = trimesh.load(io.BytesIO(head[0]), file_type="dae", resolver=resolver)
        except Exception:
            raise MeshReadError(str(e) or type(e).__name__) from None
        ignored = head[1]
    if isinstance(loaded, trimesh.Scene):
        meshes = [g for g in loaded.dump() if isinstance(g, trimesh.Trimesh)]
    elif isinstance(loaded, trimesh.Trimesh):
        meshes = [loaded]
    else:
        meshes = []
    meshes = [m for m in meshes if len(m.faces) > 0]
    if not meshes:
        raise MeshReadError("the file holds no triangles")
    return meshes, unit, ignored


def _collada_head(path: Path) -> tuple[bytes, int] | None:
    """(the COLLADA file's bytes up to and with its first closing </COLLADA>, how many follow it) when anything but
    white space follows; None otherwise (the file's fault is elsewhere)."""
    data = path.read_bytes()
    end = data.find(_COLLADA_END)
    if end < 0:
        return None
    end += len(_COLLADA_END)
    rest = len(data) - end
    return (data[:end], rest) if data[end:].strip() else None


def _scaled(mesh: trimesh.Trimesh, scale: np.ndarray) -> trimesh.Trimesh:
    if not np.allclose(scale, 1.0):
        T = np.diag([*scale, 1.0])
        mesh.apply_transform(T)
    return mesh


def read_visual_mesh(path: Path, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> tuple[list[MeshPart], int]:
    """(the parts of a visual mesh file with their appearance, vertices [m] (the file's unit and `scale` applied);
    the bytes after a COLLADA file's closing tag left unread, 0 normally: the module docstring).

    Raises MeshReadError when the file is not a readable mesh, OSError when it cannot be opened."""
    meshes, unit, ignored = _load(path)
    s = np.asarray(scale, dtype=np.float64) * unit
    return [MeshPart(_scaled(m, s), _has_look(m)) for m in meshes], ignored


def read_collision_mesh(path: Path, scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> tuple[trimesh.Trimesh, int]:
    """(a collision mesh file as one mesh [m] (parts concatenated, appearance dropped); the bytes left unread, as
    read_visual_mesh says)."""
    import trimesh

    meshes, unit, ignored = _load(path)
    plain = [trimesh.Trimesh(m.vertices, m.faces, process=False) for m in meshes]
    # concatenating meshes gives a mesh (trimesh types it as its general Geometry)
    mesh: trimesh.Trimesh = plain[0] if len(plain) == 1 else trimesh.util.concatenate(plain)  # type: ignore[assignment]
    return _scaled(mesh, np.asarray(scale, dtype=np.float64) * unit), ignored
