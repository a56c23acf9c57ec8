"""Robot drafts (the builder's editable robot description): round trips, structural edits that keep home and poses
aligned, type switches that keep the arm at q = 0, validation through the robot-file loader, file-name sanitising."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.kinematics import Robot, convert, fk
from app.kinematics.chain import Units
from app.robotfile import load_robot
from app.robotfile.draft import (
    add_joint,
    draft_from_robot,
    empty_draft,
    joint_value,
    move_joint,
    remove_joint,
    robot_file_name,
    robot_from_draft,
    set_joint_value,
    set_transform,
)
from app.robotfile.errors import RobotFileError

ROBOTS = Path(__file__).resolve().parents[2] / "robots"
DH_ROBOTS = [
    "scara.yaml",
    "fanuc.yaml",
    "cartesian.yaml",
    "puma560.yaml",
    "stanford.yaml",
    "ur5.yaml",
    "panda.yaml",
    "walker_leg.yaml",
]


def random_q(robot: Robot, n: int = 30, seed: int = 1) -> np.ndarray:
    lim = np.where(np.isfinite(robot.qlim), robot.qlim, np.array([-np.pi, np.pi]))
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(n, robot.n))


def same_fk(a: Robot, b: Robot) -> None:
    q = random_q(a)
    np.testing.assert_allclose(fk(a, q), fk(b, q), atol=1e-9)


@pytest.mark.parametrize("name", DH_ROBOTS)
def test_draft_round_trip_and_conversion(name: str) -> None:
    robot = load_robot(ROBOTS / name)
    back = robot_from_draft(draft_from_robot(robot))
    same_fk(back, robot)
    np.testing.assert_array_equal(back.qlim, robot.qlim)
    assert back.home is not None and robot.home is not None
    np.testing.assert_allclose(back.home, robot.home, atol=1e-15)
    assert [p for p, _ in back.poses] == [p for p, _ in robot.poses]
    for conv in ("standard", "modified"):
        converted = robot_from_draft(draft_from_robot(convert(robot, conv)))
        assert converted.dh is not None and converted.dh.convention == conv
        same_fk(converted, robot)
    for units in (Units("m", "rad"), Units("cm", "deg")):
        other = robot_from_draft(draft_from_robot(robot, units))
        assert other.units == units
        same_fk(other, robot)


def test_draft_values_are_clean_file_numbers() -> None:
    d = draft_from_robot(load_robot(ROBOTS / "scara.yaml"))
    assert d["joints"][1] == {
        "name": "J2",
        "type": "revolute",
        "theta": 0.0,
        "d": 86.0,
        "a": 250.0,
        "alpha": 0.0,
        "offset": 90.0,
        "qlim": [-180.0, 180.0],
    }
    assert d["base"] == {"xyz": [0.0, 0.0, 305.0], "rpy": [0.0, 0.0, 0.0]}
    assert d["poses"]["seed_end"] == [90.0, 45.0, 90.0, 160.0]


def test_structural_edits_keep_home_and_poses_aligned() -> None:
    d = draft_from_robot(load_robot(ROBOTS / "scara.yaml"))
    d2 = add_joint(d, 0)
    assert [j["name"] for j in d2["joints"]] == ["J1", "J5", "J2", "J3", "J4"]
    assert d2["home"] == [0, 0, 0, 0, 0] and d2["poses"]["seed_end"] == [90, 0, 45, 90, 160]
    assert d["joints"][1]["name"] == "J2"  # the argument is untouched
    robot_from_draft(d2)
    d3 = move_joint(d2, 1, 1)
    assert [j["name"] for j in d3["joints"]] == ["J1", "J2", "J5", "J3", "J4"]
    assert d3["poses"]["seed_end"] == [90, 45, 0, 90, 160]
    d4 = remove_joint(d3, 2)
    assert d4["joints"] == d["joints"] and d4["poses"] == d["poses"] and d4["home"] == d["home"]
    with pytest.raises(IndexError):
        move_joint(d, 0, -1)
    with pytest.raises(IndexError):
        remove_joint(empty_draft(), 0)


@pytest.mark.parametrize("start", ["revolute", "prismatic"])
def test_type_switch_keeps_the_pose_at_zero(start: str) -> None:
    robot = load_robot(ROBOTS / "scara.yaml")
    d = draft_from_robot(robot)
    i = 1 if start == "revolute" else 3
    d = set_joint_value(d, i, "offset", 30.0)
    before = robot_from_draft(d)
    other = "prismatic" if start == "revolute" else "revolute"
    after = robot_from_draft(set_joint_value(d, i, "type", other))
    assert after.dh is not None and after.dh.rows[i].kind == other
    q0 = np.zeros(robot.n)
    np.testing.assert_allclose(fk(after, q0), fk(before, q0), atol=1e-12)


def test_invalid_values_get_the_robot_file_errors() -> None:
    d = draft_from_robot(load_robot(ROBOTS / "scara.yaml"))
    with pytest.raises(RobotFileError) as e:
        robot_from_draft(set_joint_value(d, 0, "theta", 5.0))
    assert e.value.code == "revolute_theta" and e.value.path == "joints[0].theta"
    with pytest.raises(RobotFileError) as e:
        robot_from_draft(set_joint_value(d, 3, "qlim_low", 200.0))
    assert e.value.code == "qlim_order" and e.value.params == {"low": "200", "high": "180"}
    with pytest.raises(RobotFileError) as e:
        robot_from_draft(set_joint_value(d, 1, "name", "J1"))
    assert e.value.code == "duplicate_name"


def test_limits_move_home_and_poses_inside() -> None:
    d = draft_from_robot(load_robot(ROBOTS / "scara.yaml"))
    d2 = set_joint_value(d, 3, "qlim_high", 100.0)
    assert d2["poses"]["seed_end"][3] == 100.0
    robot_from_draft(d2)
    assert joint_value(d2, 3, "qlim_high") == 100.0 and joint_value(d2, 3, "home") == 0.0


def test_transform_and_empty_robot() -> None:
    d = set_transform(empty_draft(Units("mm", "deg")), "tool", (0, 0, 100), (0, 90, 0))
    robot = robot_from_draft(d)
    T = fk(robot, np.zeros(1))
    np.testing.assert_allclose(T[:3, 3], [0, 0, 0.1], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3], [[0, 0, 1], [0, 1, 0], [-1, 0, 0]], atol=1e-12)


@pytest.mark.parametrize(
    ("given", "expected"),
    [
        ("arm", "arm.yaml"),
        ("My arm!.yaml", "My_arm.yaml"),
        ("../../etc/passwd", "etc_passwd.yaml"),
        (".hidden", "hidden.yaml"),
        ("", "robot.yaml"),
        ("机器人", "robot.yaml"),
        ("a.YML", "a.yaml"),
        ("x" * 100, "x" * 64 + ".yaml"),
    ],
)
def test_robot_file_name(given: str, expected: str) -> None:
    assert robot_file_name(given) == expected
