"""What collides: each robot's links (with the shapes its file gives them, or the ones the scene draws) and the
scene's bodies, and which pairs of them are checked.

A link's shapes come, in this order, from the robot file's `collision:` / `base_collision:` keys, a URDF's
<collision> elements (its <visual> ones for a link that has none), or the primitives the viewer draws for it
(app.geometry.robot_shapes). The tool frame's drawn shapes belong to the tip link.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from app.geometry import robot_shapes
from app.kinematics import Robot
from app.kinematics.shapes import CollisionShape, MeshData
from app.robotfile.collision import BASE_NAME
from app.robotfile.scene import Scene
from app.robotfile.xacro_in import is_urdf_source


@dataclass(frozen=True, eq=False)
class Part:
    """One rigid thing that collides: a robot's link (robot: its index in the scene, frame: its fk_frames index) or a
    body (robot = frame = -1), with its shapes in that frame (the world for a body); listed: a Pendant file's
    `collision:` keys gave the shapes (every pair of such links is checked), rather than the drawn ones or a URDF's
    <collision> elements (a URDF cannot say which of its pairs to skip: see CollisionWorld._default_contacts)."""

    name: str
    robot: int
    frame: int
    shapes: tuple[CollisionShape, ...]
    listed: bool = False


Found = dict[int, list[CollisionShape]]  # frame -> its shapes


def _drawn(robot: Robot) -> Found:
    nj = len(robot.joints)
    out: Found = {}
    for s in robot_shapes(robot):
        frame, T = (robot.tip + 1, robot.tool @ s.T) if s.frame == nj + 1 else (s.frame, s.T)
        out.setdefault(frame, []).append(CollisionShape(s.kind, s.size, T))
    return out


def _urdf(robot: Robot, mesh_root: str | None) -> Found:
    """A URDF's collision shapes per frame; a link without <collision> keeps its <visual> ones (what is drawn)."""
    from app.robotfile.urdf_visuals import Primitive, urdf_visuals

    assert robot.source is not None
    found: Found = {}
    for collision in (True, False):
        this: dict[int, list[CollisionShape]] = {}
        for v in urdf_visuals(robot.source, root=mesh_root, collision=collision).items:
            g = v.geometry
            if isinstance(g, Primitive):
                this.setdefault(v.frame, []).append(CollisionShape(g.kind, g.size, v.T_frame_visual))
                continue
            # a <collision> mesh is one trimesh; a <visual> one comes in parts, each with its own look
            for m in [p.mesh for p in g] if isinstance(g, tuple) else [g]:
                mesh = MeshData(np.asarray(m.vertices), np.asarray(m.faces), v.link)
                this.setdefault(v.frame, []).append(CollisionShape("mesh", (), v.T_frame_visual, mesh))
        for frame, shapes in this.items():
            found.setdefault(frame, shapes)
    return found


def link_names(robot: Robot) -> list[str]:
    """Part names of a robot's frames 0 .. nj: "base", then each link by its joint's name."""
    return [BASE_NAME, *(j.name for j in robot.joints)]


def robot_parts(robot: Robot, index: int = 0, prefix: str = "", mesh_root: str | None = None) -> list[Part]:
    """The links of `robot` (frames 0 .. nj) that have shapes, named prefix + link name."""
    is_urdf = is_urdf_source(robot.source)
    fallback = _urdf(robot, mesh_root) if is_urdf else _drawn(robot)
    out = []
    for frame, name in enumerate(link_names(robot)):
        given = robot.collision.shapes(frame) if robot.collision is not None else None
        shapes = tuple(given) if given is not None else tuple(fallback.get(frame, ()))
        if shapes:
            out.append(Part(prefix + name, index, frame, shapes, given is not None))
    return out


def scene_parts(scene: Scene, mesh_root: str | None = None) -> list[Part]:
    """Every robot's links (prefixed "robot/" when there are several), then the bodies that collide."""
    several = len(scene.robots) > 1
    out: list[Part] = []
    for i, sr in enumerate(scene.robots):
        out += robot_parts(sr.robot, i, f"{sr.name}/" if several else "", mesh_root)
    out += [Part(b.name, -1, -1, (b.shape,)) for b in scene.bodies if b.collide]
    return out


def adjacent(robot: Robot, f1: int, f2: int) -> bool:
    """True when frame f1's link is the parent or a child of frame f2's (frames as fk_frames numbers them)."""

    def parent(f: int) -> int:
        return robot.joints[f - 1].parent + 1 if f > 0 else -1

    return parent(f1) == f2 or parent(f2) == f1


def checked_pairs(scene: Scene, parts: list[Part]) -> list[tuple[int, int]]:
    """Index pairs (i < j) of parts to check: a robot's links against each other except parent/child links, robots
    against each other and against every body; bodies never against bodies; the allowed pairs of each robot file and of
    the scene are skipped."""
    allowed: set[frozenset[str]] = {frozenset(p) for p in scene.allowed_collisions}
    several = len(scene.robots) > 1
    for sr in scene.robots:
        if sr.robot.collision is not None:
            prefix = f"{sr.name}/" if several else ""
            allowed |= {frozenset((prefix + a, prefix + b)) for a, b in sr.robot.collision.allowed}
    out = []
    for i, a in enumerate(parts):
        for j in range(i + 1, len(parts)):
            b = parts[j]
            if a.robot < 0 and b.robot < 0:
                continue
            if a.robot == b.robot and adjacent(scene.robots[a.robot].robot, a.frame, b.frame):
                continue
            if frozenset((a.name, b.name)) in allowed:
                continue
            out.append((i, j))
    return out
