"""What a URDF draws and collides with: its <visual> and <collision> elements, meshes read, in the chain's frames.

Meshes resolve as ROS resolves them (app.robotfile.packages) for a URDF the operator named; a URDF a browser uploaded
is confined to its upload directory (`root`), and a mesh that escapes it is an error. A mesh that cannot be found or
read is a warning naming the file and line: the link is drawn without it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal, NamedTuple

from ..kinematics.chain import Array
from .errors import RobotFileError
from .meshes import MeshPart, MeshReadError, read_collision_mesh, read_visual_mesh
from .packages import PackageFinder
from .urdf import link_elements

if TYPE_CHECKING:
    import trimesh


@dataclass(frozen=True)
class Primitive:
    """A geometric primitive centred on its frame: box size (x, y, z); cylinder (radius, length) along z; sphere
    (radius,) [m]."""

    kind: Literal["box", "cylinder", "sphere"]
    size: tuple[float, ...]


class UrdfVisual(NamedTuple):
    """One <visual> or <collision> element: its world pose is fk_frames(robot, q)[frame] @ T_frame_visual.

    frame indexes fk_frames' output (0 = base, i + 1 = joint i's frame); geometry is a Primitive, or for a mesh its
    parts with their own look (visuals: tuple[MeshPart, ...]) or one trimesh.Trimesh (collisions); vertices [m] in the
    element's frame, scale applied. rgba: the element's URDF <material> colour (0..1) or None; link: the URDF link;
    mesh: the resolved mesh file (None for a primitive); line: the element's line in the URDF.
    """

    frame: int
    T_frame_visual: Array
    geometry: Primitive | tuple[MeshPart, ...] | trimesh.Trimesh
    rgba: tuple[float, float, float, float] | None
    link: str
    mesh: Path | None = None
    line: int | None = None


class UrdfVisuals(NamedTuple):
    """urdf_visuals' answer: the elements that could be drawn, and a warning (RobotFileError) for each mesh that
    could not be found or read."""

    items: list[UrdfVisual]
    warnings: list[RobotFileError]


def _warning(code: str, urdf: Path, line: int | None, link: str, **params: object) -> RobotFileError:
    return RobotFileError(code, params, file=str(urdf), line=line, path=f"<link name='{link}'>")


def urdf_visuals(path: str | Path, root: str | Path | None = None, collision: bool = False) -> UrdfVisuals:
    """What to draw for the URDF at path (its <visual> elements, or with collision=True its <collision> ones), in
    file order, meshes read.

    root: None for a URDF the operator gave (meshes resolve as ROS does, anywhere); an upload's directory to confine
    every mesh to it (a mesh resolving outside raises RobotFileError urdf_mesh_escape). package:// packages are
    searched in the ROS_PACKAGE_PATH environment variable first (trusted paths only). Frame indices match
    load_urdf(path) whatever tip is chosen.
    """
    p = Path(path)
    finder = PackageFinder(p, root=None if root is None else Path(root))
    items: list[UrdfVisual] = []
    warnings: list[RobotFileError] = []
    # (file, scale) -> (geometry, bytes left unread) or why it could not be read
    read: dict[tuple[Path, tuple[float, float, float]], tuple[tuple[MeshPart, ...] | trimesh.Trimesh, int] | str] = {}
    for lk in link_elements(p):
        for el in lk.collisions if collision else lk.visuals:
            g = el.geom
            T = lk.T_frame_link @ el.T
            if g.kind != "mesh":
                items.append(UrdfVisual(lk.frame, T, Primitive(g.kind, g.size), el.rgba, lk.name, None, el.line))
                continue
            try:
                mesh = finder.resolve(g.filename)
            except LookupError as e:
                searched = finder.searched()
                pkg = str(e.args[0])
                warnings.append(
                    _warning(
                        "urdf_package_missing", p, el.line, lk.name, filename=g.filename, package=pkg, searched=searched
                    )
                )
                continue
            except ValueError as e:
                raise RobotFileError(
                    "urdf_mesh_escape",
                    {"filename": g.filename, "resolved": str(e), "root": str(finder.root)},
                    file=str(p),
                    line=el.line,
                    path=f"<link name='{lk.name}'>",
                ) from None
            if not mesh.is_file():
                found = str(mesh)
                warnings.append(_warning("urdf_mesh_missing", p, el.line, lk.name, filename=g.filename, resolved=found))
                continue
            key = (mesh, g.scale)
            if key not in read:  # a mesh named by several links (left and right limbs) is read once
                try:
                    if collision:
                        read[key] = read_collision_mesh(mesh, g.scale)
                    else:
                        parts, ignored = read_visual_mesh(mesh, g.scale)
                        read[key] = (tuple(parts), ignored)
                except (MeshReadError, OSError) as e:
                    read[key] = str(e)
            got = read[key]
            if isinstance(got, str):
                warnings.append(_warning("urdf_mesh_bad", p, el.line, lk.name, filename=g.filename, reason=got))
                continue
            geometry, ignored = got
            if ignored:
                warnings.append(_warning("urdf_mesh_repaired", p, el.line, lk.name, filename=g.filename, extra=ignored))
            items.append(UrdfVisual(lk.frame, T, geometry, el.rgba, lk.name, mesh, el.line))
    return UrdfVisuals(items, warnings)
