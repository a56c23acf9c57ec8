"""Collision queries against answers known in closed form: spheres on a planar arm against a sphere and a box,
self-collision of a folded arm (adjacent links never, allowed pairs skipped), robots against each other, a floor."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import app
from app.collision import world
from app.kinematics import to_modified
from app.robotfile import Scene, load_scene, robot_from_yaml, scene_from_yaml

from .planar import ARM, R_TIP, tip, write_scene


def _scene(tmp_path: Path, bodies: list[str]) -> Scene:
    return load_scene(write_scene(tmp_path, bodies))


def test_sphere_on_arm_against_a_sphere(tmp_path: Path) -> None:
    # obstacle: a sphere of radius 0.4 at (1.2, 1.1, 0); contact exactly when |tip - c| < 0.1 + 0.4
    scene = _scene(tmp_path, ["{name: ball, sphere: {radius: 0.4, pose: {xyz: [1.2, 1.1, 0]}}}"])
    centre, radii = np.array([1.2, 1.1, 0.0]), R_TIP + 0.4
    rng = np.random.default_rng(7)
    Q = rng.uniform(-math.pi, math.pi, (400, 2))
    hits = 0
    for q in Q:
        gap = float(np.linalg.norm(tip(q) - centre)) - radii
        if abs(gap) < 1e-6:
            continue  # touching within rounding: either answer is right
        d, a, b = app.clearance(scene, [q])
        assert (a, b) == ("J2", "ball")
        assert d == pytest.approx(gap, abs=1e-6)
        colliding = app.in_collision(scene, [q])
        assert colliding == (gap < 0)
        hits += colliding
        contacts = app.collisions(scene, [q])
        assert [(c.a, c.b) for c in contacts] == ([("J2", "ball")] if gap < 0 else [])
        if gap < 0:
            assert contacts[0].depth == pytest.approx(-gap, abs=1e-6)
    assert 5 < hits < 395  # the sample covers both answers


def test_sphere_on_arm_against_a_box(tmp_path: Path) -> None:
    # obstacle: a box 0.4 x 0.6 x 0.2 centred at (0.5, 1.5, 0), axis-aligned. The distance from a point p to it is
    # |max(|p - c| - h, 0)| (h the half edges) outside; the sphere touches when that is below its radius.
    scene = _scene(tmp_path, ["{name: crate, box: {size: [0.4, 0.6, 0.2], pose: {xyz: [0.5, 1.5, 0]}}}"])
    c, h = np.array([0.5, 1.5, 0.0]), np.array([0.2, 0.3, 0.1])
    rng = np.random.default_rng(3)
    checked = hits = 0
    for q in rng.uniform(-math.pi, math.pi, (400, 2)):
        p = tip(q)
        outside = np.maximum(np.abs(p - c) - h, 0.0)
        if not np.any(outside > 0):
            continue  # centre inside the box: the distance there is not this formula
        gap = float(np.linalg.norm(outside)) - R_TIP
        if abs(gap) < 1e-6:
            continue
        d, _, _ = app.clearance(scene, [q])
        assert app.in_collision(scene, [q]) == (gap < 0)
        if gap > 0:  # outside the box the library's distance is exact
            assert d == pytest.approx(gap, abs=1e-6)
        else:
            assert d <= 0
        checked += 1
        hits += gap < 0
    assert checked > 300 and hits > 5


# A 4-link planar arm of capsules, each along its own link (standard DH, a = 0.5 m: link i's frame sits at the far
# end of link i, so the capsule is centred 0.25 m behind it along x, its axis turned onto x).
_LINK = "{capsule: {radius: 0.05, length: 0.4, pose: {xyz: [-0.25, 0, 0], rpy: [0, 90, 0]}}}"
FOLD = "name: folder\nunits: {length: m, angle: deg}\nbase_collision: []\njoints:\n" + "".join(
    f"  - {{type: revolute, a: 0.5, name: L{i}, collision: [{_LINK}]}}\n" for i in range(1, 5)
)


def test_folded_arm_collides_with_itself_adjacent_links_never() -> None:
    robot = robot_from_yaml(FOLD)
    assert not app.in_collision(robot, np.zeros(4))
    # straight: L1's segment spans x in [0.05, 0.45], L3's [1.05, 1.45], both of radius 0.05: 0.6 - 0.1 = 0.5 apart
    # (L2-L4 likewise); adjacent links' caps meet (0.55 - 0.45 - 0.1 = 0) but are not checked
    d, a, b = app.clearance(robot, np.zeros(4))
    assert d == pytest.approx(0.5, abs=1e-9) and {a, b} in ({"L1", "L3"}, {"L2", "L4"})
    # folded back on itself: q2 = q3 = 180° lays link 3 on top of link 1
    folded = np.radians([0, 180, 180, 0])
    names = {frozenset((c.a, c.b)) for c in app.collisions(robot, folded)}
    assert frozenset(("L1", "L3")) in names
    # adjacent links overlap at every joint (their caps meet) but are never reported
    rng = np.random.default_rng(5)
    for q in rng.uniform(-math.pi, math.pi, (200, 4)):
        for c in app.collisions(robot, q):
            i, j = int(c.a[1]), int(c.b[1])
            assert abs(i - j) >= 2


def test_allowed_pair_is_skipped() -> None:
    robot = robot_from_yaml(FOLD + "allowed_collisions: [[L1, L3]]\n")
    folded = np.radians([0, 180, 180, 0])
    assert frozenset(("L1", "L3")) not in {frozenset((c.a, c.b)) for c in app.collisions(robot, folded)}
    plain = robot_from_yaml(FOLD)
    assert world(robot).n_pairs == world(plain).n_pairs - 1


# Four links along z, turning about x: link 1's and link 3's <collision> spheres (radius 0.12, centres 0.1 m apart
# whatever q: l3's sits on J2's axis) overlap at every pose, as Franka's capsules of links 1 and 3 do (franka_ros
# panda.urdf.xacro: 300 of 300 random poses, 2026-12-18); link 1's sphere and link 4's box only meet when it folds.
_URDF3 = """<?xml version="1.0"?>
<robot name="three">
  <link name="l0"/>
  <link name="l1"><collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.12"/></geometry></collision></link>
  <link name="l2"/>
  <link name="l3"><collision><geometry><sphere radius="0.12"/></geometry></collision></link>
  <link name="l4"><collision><origin xyz="0 0 0.2"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <joint name="J1" type="revolute"><parent link="l0"/><child link="l1"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="J2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="J3" type="revolute"><parent link="l2"/><child link="l3"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
  <joint name="J4" type="revolute"><parent link="l3"/><child link="l4"/><axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="1" velocity="1"/></joint>
</robot>
"""


def test_urdf_collision_pairs_touching_at_home_are_skipped(tmp_path: Path) -> None:
    path = tmp_path / "three.urdf"
    path.write_text(_URDF3)
    robot = app.load_robot(path)
    # l1 (frame 1) and l3 (frame 3) are not adjacent, and their spheres overlap by 0.14 m at every pose: a URDF
    # cannot list the pair as allowed (a ROS package's SRDF does), so it is skipped as a "default" collision
    assert not app.in_collision(robot, robot.home)
    rng = np.random.default_rng(11)
    for q in rng.uniform(-3.1, 3.1, (100, 4)):
        assert {"J1", "J3"} not in [{c.a, c.b} for c in app.collisions(robot, q)]
    # every other pair is still checked. Link 4's box is centred 0.2 m out along its z from J2's axis (z = 0.2): at
    # q = 0 it is at z = 0.4, 0.3 from link 1's sphere (at z = 0.1), beyond 0.12 + 0.05; folded back (q2 = 180° - 3°)
    # its centre comes to (0, -0.2 sin 3°, 0.2 - 0.2 cos 3°) = (0, -0.0105, 0.0003), 0.1005 from the sphere's: a contact
    assert not app.in_collision(robot, np.zeros(4))
    folded = np.array([0.0, math.radians(177), 0.0, 0.0])
    assert [{c.a, c.b} for c in app.collisions(robot, folded)] == [{"J1", "J4"}]


def test_check_path_finds_the_first_colliding_sample() -> None:
    robot = robot_from_yaml(FOLD)
    # q2 = 90° stands link 2 up from link 1's end; q3 sweeping 0 → 180° swings link 3 down onto link 2, its end
    # reaching link 1's: the path starts free and ends in contact. The first colliding sample is found by checking
    # each sample alone.
    q3 = np.radians(np.linspace(0, 180, 181))
    Q = np.column_stack([np.zeros(181), np.full(181, math.pi * 0.5), q3, np.zeros(181)])
    each = [app.in_collision(robot, q) for q in Q]
    res = app.check_path(robot, Q)
    assert res.index == each.index(True)
    assert res.contacts and all(c.depth >= 0 for c in res.contacts)
    assert app.check_path(robot, Q[: res.index]).index is None


def test_floor_plane_and_collide_false(tmp_path: Path) -> None:
    # A floor at z = -0.3 (solid below): the tip sphere moves in z = 0, so its clearance is 0.3 - 0.1 = 0.2 at every q;
    # a body with collide: false is not an obstacle at all.
    scene = _scene(
        tmp_path,
        [
            "{name: floor, plane: {normal: [0, 0, 1], offset: -0.3}}",
            "{name: ghost, sphere: {radius: 5}, collide: false}",
        ],
    )
    for q in np.random.default_rng(2).uniform(-3, 3, (20, 2)):
        d, a, b = app.clearance(scene, [q])
        assert d == pytest.approx(0.2, abs=1e-9) and (a, b) == ("J2", "floor")
    assert "ghost" not in world(scene).scene.collision_names


def test_two_robots_in_one_scene(tmp_path: Path) -> None:
    (tmp_path / "arm.yaml").write_text(ARM)
    # the second arm's base at (3, 0, 0): tips at (2, 0) and (1, 0) for q = 0 and q = [180°, 0], 1 m apart
    text = "robots:\n  - {file: arm.yaml, name: a}\n  - {file: arm.yaml, name: b, base: {xyz: [3, 0, 0]}}\n"
    scene = scene_from_yaml(text, "two.yaml", tmp_path)
    d, a, b = app.clearance(scene, [np.zeros(2), np.radians([180, 0])])
    assert d == pytest.approx(1.0 - 2 * R_TIP, abs=1e-9) and (a, b) == ("a/J2", "b/J2")
    # a at [0, 0] reaches (2, 0); b at [120°, 120°] reaches (3 + cos 120° + cos 240°, sin 120° + sin 240°) = (2, 0):
    # the two tip spheres share a centre, so they overlap by the sum of their radii.
    contacts = app.collisions(scene, [np.zeros(2), np.radians([120, 120])])
    assert [(c.a, c.b) for c in contacts] == [("a/J2", "b/J2")]
    assert contacts[0].depth == pytest.approx(2 * R_TIP, abs=1e-6)
    np.testing.assert_allclose(contacts[0].point[:2], [2.0, 0.0], atol=0.11)


def test_shapes_follow_a_change_of_dh_convention() -> None:
    # to_modified moves every link frame to the proximal end of its link; the shapes must stay on their bodies
    robot = robot_from_yaml(FOLD)
    other = to_modified(robot)
    for q in np.random.default_rng(9).uniform(-math.pi, math.pi, (30, 4)):
        assert app.clearance(other, q)[0] == pytest.approx(app.clearance(robot, q)[0], abs=1e-9)
