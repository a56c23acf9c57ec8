"""Forward kinematics against hand derivations, batch vs single, frames, DH conversions."""

import math

import numpy as np
import pytest

from app.kinematics import Joint, Mimic, Robot, fk, fk_frames, fk_positions, to_modified, to_standard
from app.kinematics.dh import dh_rows, robot_from_dh
from app.kinematics.transforms import rotz, transl, trotx

RNG = np.random.default_rng(11)


def planar2(l1: float = 0.4, l2: float = 0.25, convention: str = "standard") -> Robot:
    if convention == "standard":
        table = dh_rows("standard", [0, 0], [0, 0], [l1, l2], [0, 0])
        return robot_from_dh(table, name="planar")
    # Modified: row i carries the previous link's a; the last link's length becomes the tool.
    table = dh_rows("modified", [0, 0], [0, 0], [0, l1], [0, 0])
    return robot_from_dh(table, name="planar", tool=transl(l2, 0, 0))


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_planar_two_link_hand_derived(convention: str) -> None:
    # Hand derivation: x = l1 cos q1 + l2 cos(q1 + q2), y = l1 sin q1 + l2 sin(q1 + q2), yaw = q1 + q2.
    r = planar2(convention=convention)
    for q1, q2 in [(0.0, 0.0), (0.3, -1.1), (2.5, 0.7)]:
        T = fk(r, [q1, q2])
        np.testing.assert_allclose(
            T[:3, 3],
            [0.4 * math.cos(q1) + 0.25 * math.cos(q1 + q2), 0.4 * math.sin(q1) + 0.25 * math.sin(q1 + q2), 0],
            atol=1e-15,
        )
        np.testing.assert_allclose(T[:3, :3], rotz(q1 + q2), atol=1e-15)


def test_prismatic_and_offset_semantics() -> None:
    # Standard DH row (theta=90°, d=q, a=0.1, alpha=0): A = Rz(90°) Tz(q) Tx(0.1): the tool sits at (0, 0.1, q).
    table = dh_rows("standard", [math.pi / 2], [0], [0.1], [0], kinds=["prismatic"], offsets=[0.05])
    r = robot_from_dh(table, name="slider", base=transl(0, 0, 1.0))
    # the offset is added to the joint variable: d = q + 0.05
    np.testing.assert_allclose(fk(r, [0.2])[:3, 3], [0.0, 0.1, 1.25], atol=1e-15)


def test_revolute_offset_added_to_q() -> None:
    table = dh_rows("standard", [0], [0], [1.0], [0], offsets=[math.pi / 2])
    r = robot_from_dh(table, name="one")
    np.testing.assert_allclose(fk(r, [0.0])[:3, 3], [0, 1, 0], atol=1e-15)


def test_base_and_tool_order() -> None:
    # T = base · A · tool, with a non-commuting base and tool.
    table = dh_rows("standard", [0], [0.2], [0.3], [math.pi / 2])
    base, tool = trotx(0.4) @ transl(0.1, 0, 0), transl(0, 0, 0.05)
    r = robot_from_dh(table, name="bt", base=base, tool=tool)
    q = 0.7
    A = rotz(q)
    A4 = np.eye(4)
    A4[:3, :3] = A
    expected = base @ A4 @ transl(0, 0, 0.2) @ transl(0.3, 0, 0) @ trotx(math.pi / 2) @ tool
    np.testing.assert_allclose(fk(r, [q]), expected, atol=1e-15)


def fanuc() -> Robot:
    d = [0.670, 0, 0, 1.280, 0, 0.215]
    a = [0, 0.312, 1.075, 0.225, 0, 0]
    alpha = np.deg2rad([0, -90, 0, -90, 90, -90])
    return robot_from_dh(
        dh_rows("modified", [0] * 6, d, a, alpha, offsets=[0, -math.pi / 2, 0, 0, 0, 0]),
        name="fanuc",
        tool=transl(0, 0, 0.1),
    )


def puma_like_mixed() -> Robot:
    table = dh_rows(
        "standard",
        [0, 0, 0, 0, 0],
        [0.3, 0, 0.15, 0.43, 0.1],
        [0, 0.43, 0.02, 0, 0],
        np.deg2rad([90, 0, -90, 90, -90]),
        kinds=["revolute", "revolute", "prismatic", "revolute", "revolute"],
        offsets=[0.1, -0.2, 0.05, 0, 0.3],
    )
    return robot_from_dh(table, name="mixed", base=transl(0.1, 0.2, 0.3) @ trotx(0.2), tool=transl(0, 0, 0.07))


def test_fanuc_home_pose_hand_derived() -> None:
    # Hand derivation from the modified table at q = 0 (θ2 = -90° from the offset): α1 = -90° turns z2 onto world +y,
    # θ2 = -90° turns x2 onto world +z, so a2 = 1075 and a3 = 225 (along x2, x3) run up; α3 = -90° turns z4 onto
    # world +x, so d4 = 1280, d6 = 215 and the 100 mm tool run along +x after a1 = 312.
    T = fk(fanuc(), np.zeros(6))
    np.testing.assert_allclose(T[:3, 3], [0.312 + 1.280 + 0.215 + 0.1, 0.0, 0.670 + 1.075 + 0.225], atol=1e-12)


@pytest.mark.parametrize("make", [fanuc, puma_like_mixed])
def test_batch_equals_rows(make) -> None:
    r = make()
    q = RNG.uniform(-2, 2, (50, r.n))
    T_batch = fk(r, q)
    T_rows = np.stack([fk(r, row) for row in q])
    np.testing.assert_allclose(T_batch, T_rows, atol=1e-13)
    F_batch = fk_frames(r, q)
    F_rows = np.stack([fk_frames(r, row) for row in q])
    np.testing.assert_allclose(F_batch, F_rows, atol=1e-13)
    np.testing.assert_allclose(F_batch[:, -1], T_batch, atol=1e-13)
    np.testing.assert_allclose(fk_positions(r, q), T_batch[:, :3, 3], atol=2e-5)  # float32 path
    np.testing.assert_allclose(fk_positions(r, q, dtype=np.float64), T_batch[:, :3, 3], atol=1e-13)


def test_frames_are_toolbox_link_frames() -> None:
    r = puma_like_mixed()
    q = RNG.uniform(-1, 1, r.n)
    F = fk_frames(r, q)
    assert F.shape == (r.n + 2, 4, 4)
    np.testing.assert_allclose(F[0], r.base)
    # frame i = base · A_1 … A_i, built independently here from the DH formula
    T = np.array(r.base)
    assert r.dh is not None
    for i, row in enumerate(r.dh.rows):
        v = q[i] + row.offset
        theta, d = (row.theta, v) if row.kind == "prismatic" else (v, row.d)
        A = np.eye(4)
        A[:3, :3] = rotz(theta)
        T = T @ A @ transl(0, 0, d) @ transl(row.a, 0, 0) @ trotx(row.alpha)
        np.testing.assert_allclose(F[i + 1], T, atol=1e-13)
    np.testing.assert_allclose(F[-1], T @ r.tool, atol=1e-13)


@pytest.mark.parametrize("make", [fanuc, puma_like_mixed])
def test_standard_modified_conversion_keeps_fk(make) -> None:
    r = make()
    other = to_standard(r) if r.dh and r.dh.convention == "modified" else to_modified(r)
    assert other.dh is not None and r.dh is not None and other.dh.convention != r.dh.convention
    q = RNG.uniform(-2, 2, (100, r.n))
    np.testing.assert_allclose(fk(other, q), fk(r, q), atol=1e-13)
    back = to_modified(other) if r.dh.convention == "modified" else to_standard(other)
    np.testing.assert_allclose(fk(back, q), fk(r, q), atol=1e-13)


def test_standard_and_modified_tables_of_same_arm_agree() -> None:
    # The same 2-link arm written by hand both ways (not via the converter).
    q = RNG.uniform(-3, 3, (20, 2))
    np.testing.assert_allclose(fk(planar2(convention="standard"), q), fk(planar2(convention="modified"), q), atol=1e-14)


def test_tree_and_mimic() -> None:
    # A gripper: arm joint, then two fingers sliding along ±y, the second mimicking the first (multiplier -1).
    j0 = Joint("shoulder", "revolute", post=transl(0.5, 0, 0))
    f1 = Joint("left", "prismatic", axis=np.array([0, 1, 0], dtype=float), parent=0, qlim=np.array([0, 0.04]))
    f2 = Joint(
        "right",
        "prismatic",
        axis=np.array([0, 1, 0], dtype=float),
        parent=0,
        qlim=np.array([-0.04, 0]),
        mimic=Mimic(1, -1.0, 0.0),
    )
    r = Robot("gripper", (j0, f1, f2), tip=1)
    assert r.n == 2
    F = fk_frames(r, [math.pi / 2, 0.03])
    np.testing.assert_allclose(F[2][:3, 3], [-0.03, 0.5, 0], atol=1e-15)  # left finger
    np.testing.assert_allclose(F[3][:3, 3], [0.03, 0.5, 0], atol=1e-15)  # right finger, mirrored
    np.testing.assert_allclose(fk(r, [math.pi / 2, 0.03])[:3, 3], [-0.03, 0.5, 0], atol=1e-15)


def test_bad_shapes_rejected() -> None:
    with pytest.raises(ValueError, match=r"shape \(6,\)"):
        fk(fanuc(), np.zeros(5))


def test_batch_half_angle_sin_cos_at_awkward_angles() -> None:
    # The float64 batch takes sin and cos from tan(v/2) (fk.py); check it against the compiled single path (math.sin,
    # math.cos) where that identity is least comfortable: multiples of π/2 (t = ±1, 0, ±∞-ish near π), angles near π,
    # and large multi-turn values of a continuous joint.
    r = fanuc()
    base = np.array([0.0, math.pi / 2, -math.pi / 2, math.pi, -math.pi, math.pi - 1e-12, 3 * math.pi, 1e3, -7e4])
    q = np.stack([np.roll(np.resize(base, r.n), k) for k in range(len(base))])
    T_batch = fk(r, q)
    T_rows = np.stack([fk(r, row) for row in q])
    np.testing.assert_allclose(T_batch, T_rows, atol=1e-13)
    np.testing.assert_allclose(fk_positions(r, q, dtype=np.float64), T_rows[:, :3, 3], atol=1e-13)
