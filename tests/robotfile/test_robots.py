"""Every file in robots/ loads, and the seed robots' numbers agree with hand derivations (DESIGN.md section 2)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from app import fk, load_robot, load_scene
from app.kinematics.transforms import rotz

ROBOTS = Path(__file__).parents[2] / "robots"
ALL_FILES = sorted(p for p in ROBOTS.glob("*.yaml") if not p.name.endswith(".program.yaml"))  # not robots
ROBOT_FILES = [p for p in ALL_FILES if "robots:" not in p.read_text()]
DEG = math.pi / 180


def test_robot_dir_has_the_expected_files() -> None:
    names = {p.name for p in ALL_FILES}
    expected = {"scara", "fanuc", "cartesian", "walker_leg", "walker", "puma560", "stanford", "ur5", "panda"}
    assert {f"{n}.yaml" for n in expected} <= names


@pytest.mark.parametrize("path", ALL_FILES, ids=lambda p: p.name)
def test_every_file_loads_as_a_scene(path: Path) -> None:
    scene = load_scene(path)
    assert scene.robots
    for r in scene.robots:
        assert r.robot.within_limits(r.q)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.name)
def test_every_robot_file_loads(path: Path) -> None:
    r = load_robot(path)
    assert r.dh is not None and r.n == len(r.dh.rows)
    assert r.home is not None and r.within_limits(r.home)
    for _name, q in r.poses:
        assert r.within_limits(q)
    assert np.all(np.isfinite(fk(r, r.home)))
    assert r.source == str(path)
    assert len(set(r.joint_names)) == r.n


def _p(robot_file: str, q_file: list[float]) -> np.ndarray:
    r = load_robot(ROBOTS / robot_file)
    return fk(r, r.from_file_units(q_file))


def test_scara_hand_derived() -> None:
    # Standard DH by hand at q = 0: A1 = Tx(400); A2 = Rz(90°)·Tz(86)·Tx(250) puts the elbow at (400, 250, 86);
    # A3 = Tz(-92)·Rx(180°); the tool Tz(100) then points down. z = 305 + 86 - 92 - 100 = 199 mm.
    # R = Rz(90°)·Rx(180°) = [[0, 1, 0], [1, 0, 0], [0, 0, -1]].
    T = _p("scara.yaml", [0, 0, 0, 0])
    np.testing.assert_allclose(T[:3, 3], [0.400, 0.250, 0.199], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-12)
    # J4 slides the tool down (its z axis points down after J3's α = 180°).
    np.testing.assert_allclose(_p("scara.yaml", [0, 0, 0, 100])[:3, 3], [0.400, 0.250, 0.099], atol=1e-12)
    # J1 turns the whole arm about world z.
    np.testing.assert_allclose(_p("scara.yaml", [90, 0, 0, 0])[:3, 3], [-0.250, 0.400, 0.199], atol=1e-12)
    # J2 = -90° cancels the offset: the arm is stretched along x to 400 + 250.
    np.testing.assert_allclose(_p("scara.yaml", [0, -90, 0, 0])[:3, 3], [0.650, 0.0, 0.199], atol=1e-12)
    r = load_robot(ROBOTS / "scara.yaml")
    np.testing.assert_allclose(r.pose("seed_start"), np.array([30, 0, 60, 0]) * [DEG, DEG, DEG, 1e-3])
    np.testing.assert_allclose(r.pose("seed_end"), [90 * DEG, 45 * DEG, 90 * DEG, 0.160])
    assert r.qlim[3].tolist() == [0.0, 0.18]
    np.testing.assert_array_equal(r.ik_mask, [1, 1, 1, 0, 0, 1])


def test_cartesian_consequences() -> None:
    """DESIGN.md 'Consequences': tool at (300, 0, 0) mm at q = 0; X moves +y, Y +x, Z +z; U turns about z."""
    T0 = _p("cartesian.yaml", [0, 0, 0, 0])
    np.testing.assert_allclose(T0[:3, 3], [0.3, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(_p("cartesian.yaml", [100, 0, 0, 0])[:3, 3], [0.3, 0.1, 0.0], atol=1e-12)
    np.testing.assert_allclose(_p("cartesian.yaml", [0, 100, 0, 0])[:3, 3], [0.4, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(_p("cartesian.yaml", [0, 0, 100, 0])[:3, 3], [0.3, 0.0, 0.1], atol=1e-12)
    # The far corner of the reachable box x in [300, 700], y in [0, 500], z in [0, 300].
    np.testing.assert_allclose(_p("cartesian.yaml", [500, 400, 300, 0])[:3, 3], [0.7, 0.5, 0.3], atol=1e-12)
    T = _p("cartesian.yaml", [0, 0, 0, 30])
    np.testing.assert_allclose(T[:3, 3], T0[:3, 3], atol=1e-12)  # U does not move the tool point
    dR = T[:3, :3] @ T0[:3, :3].T  # a pure rotation about world z by ±30°
    np.testing.assert_allclose(dR[2], [0, 0, 1], atol=1e-12)
    assert abs(math.atan2(dR[1, 0], dR[0, 0])) == pytest.approx(30 * DEG)
    r = load_robot(ROBOTS / "cartesian.yaml")
    np.testing.assert_allclose(r.pose("seed_goal"), [0.3, 0.2, 0.15, math.pi / 4])


def test_fanuc_hand_derived() -> None:
    # Modified DH by hand at q = 0 (J2's -90° offset points link 2 straight up): shoulder at (312, 0, 670),
    # up 1075 + 225 to z = 1970, forearm d4 = 1280 along +x, then d6 = 215 and the tool 100 along +x: x = 1907.
    T = _p("fanuc.yaml", [0, 0, 0, 0, 0, 0])
    np.testing.assert_allclose(T[:3, 3], [1.907, 0.0, 1.970], atol=1e-12)
    np.testing.assert_allclose(T[:3, 2], [1, 0, 0], atol=1e-12)  # the tool's z axis points along +x


def test_walker_leg_hand_derived() -> None:
    # Standard DH by hand at q = 0 with offsets [90°, 0, -90°]: frame 1 = Rz(90°)Rx(90°) has x1 = world y,
    # z1 = world x; the thigh (0.15 along x1) ends at (0, 0.15, 0); Rz(-90°) about z1 turns x3 to world -z, so the
    # shank a = -0.25 along x3 ends at (0, 0.15, 0.25) — below the hip in the seed's z-down view.
    T = _p("walker_leg.yaml", [0, 0, 0])
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.15, 0.25], atol=1e-12)
    # Knee bent to -90° (cancelling its offset): the leg is straight along the thigh, 0.15 - 0.25 = -0.10 in y.
    np.testing.assert_allclose(_p("walker_leg.yaml", [0, 0, 90])[:3, 3], [0.0, -0.10, 0.0], atol=1e-12)


def test_puma560_matches_the_toolbox() -> None:
    # p560.fkine(qz) in the Robotics Toolbox (Corke, RVC 2nd ed., sec. 7.2.2): t = (0.4521, -0.1500, 0.4318).
    T = _p("puma560.yaml", [0] * 6)
    np.testing.assert_allclose(T[:3, 3], [0.4318 + 0.0203, -0.15005, 0.4318], atol=1e-12)
    r = load_robot(ROBOTS / "puma560.yaml")
    np.testing.assert_allclose(r.pose("qr"), [0, math.pi / 2, -math.pi / 2, 0, 0, 0])


def test_stanford_prismatic() -> None:
    # Standard DH by hand at q = 0 except q3: z = d1 + q3 + d6, y = d2 (the shoulder offset).
    for q3 in (0.3048, 1.0):
        T = _p("stanford.yaml", [0, 0, q3, 0, 0, 0])
        np.testing.assert_allclose(T[:3, 3], [0.0, 0.154, 0.412 + q3 + 0.263], atol=1e-12)
    r = load_robot(ROBOTS / "stanford.yaml")
    assert not r.is_revolute[2]
    np.testing.assert_allclose(r.qlim[2], [12 * 0.0254, 50 * 0.0254])


def test_ur5_zero() -> None:
    # UR5 at q = 0 (arm stretched along -x): x = a2 + a3, y = -(d4 + d6), z = d1 - d5.
    T = _p("ur5.yaml", [0] * 6)
    np.testing.assert_allclose(T[:3, 3], [-0.425 - 0.39225, -(0.10915 + 0.0823), 0.089159 - 0.09465], atol=1e-12)


def test_panda_zero_and_limits() -> None:
    # Panda at q = 0 (outside joint 4's limits, but fk is defined): links stacked upright, x = a4 + a5 + a7 = 0.088,
    # z = d1 + d3 + d5 - flange = 0.926, and the flange's z axis points down.
    r = load_robot(ROBOTS / "panda.yaml")
    T = fk(r, np.zeros(7))
    np.testing.assert_allclose(T[:3, 3], [0.088, 0.0, 0.926], atol=1e-12)
    np.testing.assert_allclose(T[:3, 2], [0, 0, -1], atol=1e-12)
    assert r.units.angle == "rad" and r.dh is not None and r.dh.convention == "modified"
    np.testing.assert_allclose(r.qlim[3], [-3.0718, -0.0698])
    np.testing.assert_allclose(r.qd_max, [2.175] * 4 + [2.61] * 3)
    assert r.home is not None and r.home[6] == math.pi / 4


def test_walker_scene_bases_place_the_feet() -> None:
    # leg1 base = transl(0, 0, -0.05)·rotz(90°): the leg's (0, 0.15, 0.25) foot goes to (-0.15, 0, 0.20).
    scene = load_scene(ROBOTS / "walker.yaml")
    leg1 = scene.robot("leg1").robot
    expect = rotz(math.pi / 2) @ [0.0, 0.15, 0.25] + [0, 0, -0.05]
    np.testing.assert_allclose(fk(leg1, np.zeros(3))[:3, 3], expect, atol=1e-12)
    np.testing.assert_allclose(expect, [-0.15, 0.0, 0.20], atol=1e-12)


def test_matlab_style_radians_equal_degrees() -> None:
    """The docs' keyword-form example: the Cartesian table with the toolbox's pi expressions and 'rad'."""
    from app.robotfile import robot_from_yaml

    text = """
    units: {length: mm, angle: deg}
    convention: modified
    joints:
      - {type: prismatic, theta: pi/2 rad, a: 0, alpha: -pi/2 rad, qlim: [0, 500]}
      - {type: prismatic, theta: pi/2 rad, a: 0, alpha: pi/2 rad, qlim: [0, 400]}
      - {type: prismatic, theta: -pi/2 rad, a: 0, alpha: -pi/2 rad, qlim: [0, 300]}
      - {type: revolute, a: 300, qlim: ["-100*pi/180 rad", 100]}
    """
    a = robot_from_yaml(text)
    b = load_robot(ROBOTS / "cartesian.yaml")
    q = np.random.default_rng(2).uniform(b.qlim[:, 0], b.qlim[:, 1], (100, 4))
    np.testing.assert_allclose(fk(a, q), fk(b, q), atol=1e-12)
    np.testing.assert_allclose(a.qlim, b.qlim, rtol=1e-15)
