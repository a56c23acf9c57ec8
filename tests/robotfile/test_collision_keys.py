"""The collision keys of robot and scene files (collision, base_collision, allowed_collisions, body shapes), URDF
<collision> elements, and their errors."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

import app
from app.collision import world
from app.robotfile import RobotFileError, load_robot, robot_from_yaml, scene_from_yaml

MM_ROBOT = """
units: {length: mm, angle: deg}
base_collision: [{box: {size: [100, 100, 20], pose: {xyz: [0, 0, -10]}}}]
joints:
  - name: J1
    type: revolute
    a: 400
    collision:
      - {sphere: {radius: 20, pose: {xyz: [0, 0, 50]}}}
      - {cylinder: {radius: 25, length: 300, pose: {xyz: [-200, 0, 0], rpy: [0, 90, 0]}}}
  - {name: J2, type: revolute, a: 250, collision: [{capsule: {radius: 15, length: 200}}]}
allowed_collisions: [[base, J2]]
"""


def test_keys_in_the_file_length_unit() -> None:
    robot = robot_from_yaml(MM_ROBOT)
    g = robot.collision
    assert g is not None and g.allowed == (("base", "J2"),)
    (base,) = g.shapes(0) or ()
    assert base.kind == "box" and base.size == pytest.approx((0.1, 0.1, 0.02))
    np.testing.assert_allclose(base.T[:3, 3], [0, 0, -0.01])
    sphere, cyl = g.shapes(1) or ()
    assert sphere.kind == "sphere" and sphere.size == pytest.approx((0.02,))
    np.testing.assert_allclose(sphere.T[:3, 3], [0, 0, 0.05])
    assert cyl.kind == "cylinder" and cyl.size == pytest.approx((0.025, 0.3))
    np.testing.assert_allclose(cyl.T[:3, 2], [1, 0, 0], atol=1e-12)  # ry 90°: the cylinder's z along the link's x
    (cap,) = g.shapes(2) or ()
    assert cap.kind == "capsule" and cap.size == pytest.approx((0.015, 0.2))
    assert g.shapes(3) is None  # the tool frame: nothing given
    names = [p.name for p in world(robot).parts]
    assert names == ["base", "J1", "J2"]


def test_a_link_without_collision_uses_its_drawn_shapes() -> None:
    robot = robot_from_yaml(MM_ROBOT.replace(", collision: [{capsule: {radius: 15, length: 200}}]", ""))
    parts = {p.name: p for p in world(robot).parts}
    assert parts["J1"].listed and not parts["J2"].listed
    assert {s.kind for s in parts["J2"].shapes} <= {"cylinder", "sphere", "box"}


def test_mesh_shape(tmp_path: Path) -> None:
    import trimesh

    # a 10 mm cube as STL, scaled 2x in a mm file: 20 mm edges
    trimesh.creation.box(extents=(10, 10, 10)).export(tmp_path / "cube.stl")
    text = MM_ROBOT.replace("{capsule: {radius: 15, length: 200}}", "{mesh: {file: cube.stl, scale: 2}}")
    (tmp_path / "r.yaml").write_text(text)
    robot = load_robot(tmp_path / "r.yaml")
    assert robot.collision is not None
    (mesh,) = robot.collision.shapes(2) or ()
    assert mesh.kind == "mesh" and mesh.mesh is not None
    np.testing.assert_allclose(np.ptp(mesh.mesh.vertices, axis=0), [0.02, 0.02, 0.02])
    # J2's frame is at the arm's tip; a sphere obstacle 0.1 m beyond it along x: the cube's face is 0.01 m out
    scene_text = (
        "units: {length: m}\nrobots: [{file: r.yaml}]\n"
        "bodies: [{name: ball, sphere: {radius: 0.05, pose: {xyz: [0.75, 0, 0]}}}]\n"
    )
    scene = scene_from_yaml(scene_text, str(tmp_path / "s.yaml"), tmp_path)
    d, a, b = app.clearance(scene, [np.zeros(2)])
    assert (a, b) == ("J2", "ball")
    assert d == pytest.approx(0.75 - 0.65 - 0.01 - 0.05, abs=1e-6)


URDF = """<?xml version="1.0"?>
<robot name="two">
  <link name="base_link">
    <collision><origin xyz="0 0 -0.05"/><geometry><box size="1.0 1.0 0.1"/></geometry></collision>
  </link>
  <link name="upper">
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision>
  </link>
  <link name="lower">
    <collision><origin xyz="0 0 0.4"/><geometry><sphere radius="0.1"/></geometry></collision>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base_link"/><child link="upper"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="lower"/><origin xyz="0 0 0.5"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/>
  </joint>
</robot>
"""


def test_urdf_collision_primitives(tmp_path: Path) -> None:
    (tmp_path / "two.urdf").write_text(URDF)
    robot = load_robot(tmp_path / "two.urdf")
    parts = {p.name: p for p in world(robot).parts}
    assert set(parts) == {"base", "shoulder", "elbow"}
    assert [s.kind for s in parts["base"].shapes] == ["box"] and parts["base"].shapes[0].size == (1.0, 1.0, 0.1)
    assert [s.kind for s in parts["shoulder"].shapes] == ["cylinder"]
    assert parts["shoulder"].shapes[0].size == (0.05, 0.5)
    # its <collision> sphere, not its <visual>; a URDF's shapes are not a Pendant file's list (pairs touching at home
    # are skipped: CollisionWorld._default_contacts)
    assert parts["elbow"].shapes[0].size == (0.1,) and not parts["elbow"].listed
    # The only pair that is not parent/child: the base box against the sphere. Both joints turn about y, which takes
    # z to u(θ) = (sin θ, 0, cos θ): the sphere's centre is (0, 0, 0.2) + 0.5 u(q1) + 0.4 u(q1 + q2), and its
    # distance to the box (centre (0, 0, -0.05), half edges 0.5, 0.5, 0.05) is |max(|p - c| - h, 0)| - 0.1.
    c, h = np.array([0.0, 0.0, -0.05]), np.array([0.5, 0.5, 0.05])
    checked = hits = 0
    for q in np.random.default_rng(11).uniform(-3.1, 3.1, (300, 2)):
        u1 = np.array([math.sin(q[0]), 0.0, math.cos(q[0])])
        u2 = np.array([math.sin(q[0] + q[1]), 0.0, math.cos(q[0] + q[1])])
        p = np.array([0.0, 0.0, 0.2]) + 0.5 * u1 + 0.4 * u2
        outside = np.maximum(np.abs(p - c) - h, 0.0)
        gap = float(np.linalg.norm(outside)) - 0.1
        if not np.any(outside > 0) or abs(gap) < 1e-6:
            continue
        d, a, b = app.clearance(robot, q)
        assert (a, b) == ("base", "elbow")
        assert app.in_collision(robot, q) == (gap < 0)
        if gap > 0:
            assert d == pytest.approx(gap, abs=1e-6)
        checked += 1
        hits += gap < 0
    assert checked > 200 and hits > 10


@pytest.mark.parametrize(
    ("text", "code", "path"),
    [
        ("joints:\n  - {type: revolute, collision: [{cone: {radius: 1}}]}\n", "unknown_key", "joints[0].collision[0]"),
        ("joints:\n  - {type: revolute, collision: [{sphere: {radius: 1}, box: {}}]}\n", "shape_form", None),
        ("joints:\n  - {type: revolute, collision: [3]}\n", "shape_form", "joints[0].collision[0]"),
        ("joints:\n  - {type: revolute, collision: [{sphere: {radius: 0}}]}\n", "not_positive", None),
        ("joints:\n  - {type: revolute, collision: [{mesh: {file: ../x.stl}}]}\n", "mesh_escape", None),
        ("joints:\n  - {type: revolute, collision: [{mesh: {file: none.stl}}]}\n", "mesh_missing", None),
        ("joints:\n  - {type: revolute, name: A}\nallowed_collisions: [[A]]\n", "allowed_pair", None),
        ("joints:\n  - {type: revolute, name: A}\nallowed_collisions: [[A, B]]\n", "unknown_part", None),
    ],
)
def test_robot_errors(tmp_path: Path, text: str, code: str, path: str | None) -> None:
    (tmp_path / "r.yaml").write_text(text)
    with pytest.raises(RobotFileError) as e:
        load_robot(tmp_path / "r.yaml")
    assert e.value.code == code
    if path is not None:
        assert e.value.path.startswith(path)
    assert str(tmp_path / "r.yaml") in str(e.value)


def test_bad_mesh_file(tmp_path: Path) -> None:
    (tmp_path / "bad.stl").write_text("not a mesh")
    (tmp_path / "r.yaml").write_text("joints:\n  - {type: revolute, collision: [{mesh: {file: bad.stl}}]}\n")
    with pytest.raises(RobotFileError) as e:
        load_robot(tmp_path / "r.yaml")
    assert e.value.code == "mesh_bad"


@pytest.mark.parametrize(
    ("bodies", "code"),
    [
        ("- {name: f, plane: {normal: [0, 0, 0]}}", "bad_normal"),
        ("- {name: f}", "shape_form"),
        ("- {name: f, sphere: {radius: 1}, box: {size: [1, 1, 1]}}", "shape_form"),
    ],
)
def test_scene_body_errors(tmp_path: Path, bodies: str, code: str) -> None:
    (tmp_path / "arm.yaml").write_text("joints:\n  - {type: revolute, a: 1}\n")
    text = "robots: [{file: arm.yaml}]\nbodies:\n" + textwrap.indent(bodies, "  ") + "\n"
    with pytest.raises(RobotFileError) as e:
        scene_from_yaml(text, "s.yaml", tmp_path)
    assert e.value.code == code


def test_scene_bodies_and_allowed(tmp_path: Path) -> None:
    (tmp_path / "arm.yaml").write_text("joints:\n  - {type: revolute, a: 1}\n")
    text = textwrap.dedent(
        """
        units: {length: mm}
        robots: [{file: arm.yaml}]
        bodies:
          - {name: s, sphere: {radius: 100, pose: {xyz: [0, 0, 500]}}}
          - {name: c, cylinder: {radius: 50, length: 200}}
          - {name: k, capsule: {radius: 50, length: 200}, collide: false}
          - {name: floor, plane: {normal: [0, 0, 2], offset: -10}}
        allowed_collisions: [[base, c]]
        """
    )
    scene = scene_from_yaml(text, "s.yaml", tmp_path)
    kinds = {b.name: (b.kind, tuple(b.size), b.collide) for b in scene.bodies}
    assert kinds == {
        "s": ("sphere", (0.1,), True),
        "c": ("cylinder", (0.05, 0.2), True),
        "k": ("capsule", (0.05, 0.2), False),
        "floor": ("plane", (), True),
    }
    floor = scene.bodies[3]
    np.testing.assert_allclose(floor.T[:3, 2], [0, 0, 1])  # the normal, normalised
    np.testing.assert_allclose(floor.T[:3, 3], [0, 0, -0.01])  # offset along it, in the file's unit
    assert scene.allowed_collisions == (("base", "c"),)
    with pytest.raises(RobotFileError) as e:
        scene_from_yaml(text.replace("[[base, c]]", "[[base, k]]"), "s.yaml", tmp_path)
    assert e.value.code == "unknown_part"  # a body that does not collide has nothing to allow
