"""Cartesian jog steps: exact steps in each frame, masks, singularity refusal."""

import math
from pathlib import Path

import numpy as np
import pytest

from app.kinematics import fk
from app.kinematics.jog import Frame, cartesian_step, jog_target, manipulability_ratio, movable
from app.kinematics.transforms import rotation_log
from app.robotfile import load_robot

ROBOTS = Path(__file__).resolve().parents[2] / "robots"


@pytest.fixture(scope="module")
def fanuc():
    return load_robot(ROBOTS / "fanuc.yaml")


@pytest.fixture(scope="module")
def scara():
    return load_robot(ROBOTS / "scara.yaml")


@pytest.mark.parametrize("frame", ["world", "base", "tool"])
@pytest.mark.parametrize("axis", ["x", "y", "z"])
def test_linear_step_is_exact(fanuc, frame: Frame, axis: str) -> None:
    q = fanuc.home
    res = cartesian_step(fanuc, q, frame, axis, 0.01)
    assert res.success, res.reason
    T0, T1 = fk(fanuc, q), fk(fanuc, res.q)
    R = {"world": np.eye(3), "base": fanuc.base[:3, :3], "tool": T0[:3, :3]}[frame]
    k = "xyz".index(axis)
    np.testing.assert_allclose(T1[:3, 3] - T0[:3, 3], 0.01 * R[:, k], atol=1e-9)
    np.testing.assert_allclose(T1[:3, :3], T0[:3, :3], atol=1e-9)


@pytest.mark.parametrize("axis", ["rx", "ry", "rz"])
def test_angular_step_turns_about_tool_point(fanuc, axis: str) -> None:
    q = fanuc.home
    res = cartesian_step(fanuc, q, "tool", axis, math.radians(1.0))
    assert res.success, res.reason
    T0, T1 = fk(fanuc, q), fk(fanuc, res.q)
    np.testing.assert_allclose(T1[:3, 3], T0[:3, 3], atol=1e-9)  # the tool point stays
    w = rotation_log(T0[:3, :3].T @ T1[:3, :3])  # the turn seen in tool axes
    expected = np.zeros(3)
    expected["xyz".index(axis[1])] = math.radians(1.0)
    np.testing.assert_allclose(w, expected, atol=1e-9)


def test_scara_mask_disables_tilts(scara) -> None:
    q = scara.home
    assert movable(scara, q, "world", "x") and movable(scara, q, "tool", "rz")
    assert not movable(scara, q, "world", "rx") and not movable(scara, q, "tool", "ry")
    res = cartesian_step(scara, q, "world", "rx", 0.01)
    assert not res.success and res.code == "not_movable"
    np.testing.assert_array_equal(res.q, q)


def test_scara_refuses_step_into_stretched_singularity(scara) -> None:
    # With J2's 90° offset the arm is stretched along +x at q = (0, -90°, 0, d): manipulability 0 (DESIGN.md).
    # Jogging +x from a bent elbow approaches it; the jog must stop before it, never step into it.
    q = np.array([0.0, math.radians(-60.0), 0.0, 0.05])
    for _ in range(400):
        res = cartesian_step(scara, q, "world", "x", 0.001)
        if not res.success:
            break
        assert manipulability_ratio(scara, res.q) >= 0.01 or manipulability_ratio(scara, res.q) >= manipulability_ratio(
            scara, q
        )
        q = res.q
    assert not res.success and res.code in ("singular", "unreachable")
    assert manipulability_ratio(scara, q) > 0.0
    assert abs(math.degrees(q[1]) + 90.0) > 0.5  # it stopped short of the stretched pose


def test_jog_target_world_rotation_keeps_position(fanuc) -> None:
    T = jog_target(fanuc, fanuc.home, "world", "rz", 0.3)
    np.testing.assert_allclose(T[:3, 3], fk(fanuc, fanuc.home)[:3, 3])


@pytest.mark.parametrize("frame", ["world", "base", "tool"])
def test_movable_axes_equals_movable(scara, fanuc, frame: Frame) -> None:
    from app.kinematics.jog import AXES, movable_axes

    for robot in (scara, fanuc):
        q = robot.home
        assert movable_axes(robot, q, frame) == tuple(movable(robot, q, frame, a) for a in AXES)
