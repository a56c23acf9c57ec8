"""Trajectory generators against hand-worked values (computed in the comments) and their boundary conditions."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.kinematics.trajectory import ctraj, jtraj, linear, mtraj, slerp, trapezoidal
from app.kinematics.transforms import homogeneous, matrix_to_quat, rotation_log, rotx, rotz, transl


# --- jtraj -----------------------------------------------------------------------------------------------------------
def test_jtraj_rest_to_rest_hand_values() -> None:
    # q0 = 0, q1 = 1, v0 = v1 = 0, T = 1: A = 6, B = -15, C = 10, E = F = 0.
    # τ = 0.5: q = 6/32 - 15/16 + 10/8 = 0.5; qd = 5·6/16 - 4·15/8 + 3·10/4 = 1.875;
    #          qdd = 20·6/8 - 12·15/4 + 6·10/2 = 0.
    q, qd, qdd = jtraj(0.0, 1.0, 3)  # τ = 0, 0.5, 1
    assert q.shape == qd.shape == qdd.shape == (3,)
    np.testing.assert_allclose(q, [0.0, 0.5, 1.0], atol=1e-15)
    np.testing.assert_allclose(qd, [0.0, 1.875, 0.0], atol=1e-15)
    np.testing.assert_allclose(qdd, [0.0, 0.0, 0.0], atol=1e-14)


def test_jtraj_time_vector_scales_derivatives() -> None:
    # Same path over T = 2 s: qd divides by T, qdd by T².
    q, qd, _ = jtraj(0.0, 1.0, np.array([0.0, 1.0, 2.0]))
    np.testing.assert_allclose(q, [0.0, 0.5, 1.0], atol=1e-15)
    np.testing.assert_allclose(qd, [0.0, 1.875 / 2, 0.0], atol=1e-15)
    # τ = 0.25 (t = 0.5 s) acceleration: (20·6·τ³ - 12·15·τ² + 6·10·τ) / 4 = (1.875 - 11.25 + 15) / 4 = 1.40625
    _, _, qdd4 = jtraj(0.0, 1.0, np.array([0.0, 0.5, 2.0]))
    assert qdd4[1] == pytest.approx(1.40625, abs=1e-14)


def test_jtraj_with_end_velocities_hand_values() -> None:
    # q0 = 0, q1 = 1, v0 = 1, v1 = 2, T = 2 (t = 0, 1, 2):
    # A = 6 - 3·3·2 = -12, B = -15 + (8 + 14)·2 = 29, C = 10 - (6 + 8)·2 = -18, E = 2, F = 0.
    # τ = 0.5: q = -12/32 + 29/16 - 18/8 + 2/2 = 0.1875
    #          qd = (5·-12/16 + 4·29/8 + 3·-18/4 + 2) / 2 = -0.375
    #          qdd = (20·-12/8 + 12·29/4 + 6·-18/2) / 4 = 0.75
    # τ = 1:   q = A + B + C + E = 1, qd = (5A + 4B + 3C + E) / 2 = 2 = v1, qdd = (20A + 12B + 6C) / 4 = 0.
    q, qd, qdd = jtraj(0.0, 1.0, np.array([0.0, 1.0, 2.0]), v0=1.0, v1=2.0)
    np.testing.assert_allclose(q, [0.0, 0.1875, 1.0], atol=1e-14)
    np.testing.assert_allclose(qd, [1.0, -0.375, 2.0], atol=1e-14)
    np.testing.assert_allclose(qdd, [0.0, 0.75, 0.0], atol=1e-13)


def test_jtraj_vector_boundary_conditions() -> None:
    q0 = np.array([0.0, 0.0, 0.0, 0.0])
    q1 = np.array([0.3, 0.2, 0.15, math.pi / 4])  # the Cartesian seed's move in m and rad
    t = np.linspace(0.0, 5.0, 100)
    v0 = np.array([0.01, 0.0, -0.02, 0.1])
    v1 = np.array([0.0, 0.05, 0.0, -0.1])
    q, qd, qdd = jtraj(q0, q1, t, v0, v1)
    assert q.shape == (100, 4)
    np.testing.assert_allclose(q[0], q0, atol=1e-15)
    np.testing.assert_allclose(q[-1], q1, atol=1e-14)
    np.testing.assert_allclose(qd[0], v0, atol=1e-14)
    np.testing.assert_allclose(qd[-1], v1, atol=1e-14)
    np.testing.assert_allclose(qdd[0], 0.0, atol=1e-14)
    np.testing.assert_allclose(qdd[-1], 0.0, atol=1e-13)
    # qd is the derivative of q (central differences)
    dt = t[1] - t[0]
    np.testing.assert_allclose((q[2:] - q[:-2]) / (2 * dt), qd[1:-1], atol=2e-4)


def test_jtraj_steps_mean_unit_time() -> None:
    # A step count uses T = 1 regardless of M: the peak speed of a rest-to-rest move is 1.875·Δ.
    q, qd, _ = jtraj([0.0], [2.0], 101)
    assert q.shape == (101, 1)
    assert qd[50, 0] == pytest.approx(1.875 * 2.0, abs=1e-12)


@pytest.mark.parametrize(
    "t, match",
    [
        (1, "at least 2"),
        (np.array([0.0]), "at least 2"),
        (np.array([0.0, 1.0, 1.0]), "strictly increasing"),
        (np.array([0.5, 1.0, 2.0]), "start at 0"),
        (np.zeros((2, 2)), "1-D"),
        (np.array([0.0, np.nan]), "NaN"),
    ],
)
def test_jtraj_bad_time(t: object, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        jtraj(0.0, 1.0, t)  # type: ignore[arg-type]


def test_jtraj_bad_shapes() -> None:
    with pytest.raises(ValueError, match="one shape"):
        jtraj([0.0, 0.0], [1.0, 1.0, 1.0], 10)
    with pytest.raises(ValueError, match="v0"):
        jtraj([0.0, 0.0], [1.0, 1.0], 10, v0=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="finite"):
        jtraj([0.0, np.inf], [1.0, 1.0], 10)


# --- trapezoidal -----------------------------------------------------------------------------------------------------
def test_trapezoidal_default_hand_values() -> None:
    # q0 = 0, q1 = 1, 7 steps: t = 0 … 6, tf = 6, V = 1.5/6 = 0.25, tb = (0 - 1 + 0.25·6)/0.25 = 2, a = V/tb = 0.125.
    # t = 1 (blend): q = a/2 · 1 = 0.0625, qd = 0.125; t = 3 (cruise): q = (1 + 0 - 1.5)/2 + 0.25·3 = 0.5, qd = 0.25;
    # t = 5 (blend): q = 1 - a/2·36 + a·6·5 - a/2·25 = 0.9375, qd = a·(6 - 5) = 0.125.
    q, qd, qdd = trapezoidal(0.0, 1.0, 7)
    np.testing.assert_allclose(q, [0, 0.0625, 0.25, 0.5, 0.75, 0.9375, 1.0], atol=1e-15)
    np.testing.assert_allclose(qd, [0, 0.125, 0.25, 0.25, 0.25, 0.125, 0], atol=1e-15)
    np.testing.assert_allclose(qdd, [0.125, 0.125, 0.125, 0, 0, -0.125, -0.125], atol=1e-15)


def test_trapezoidal_time_vector_and_triangle() -> None:
    # tf = 2 s, V = 2·Δ/tf = 1 (the largest allowed): tb = (0 - 1 + 1·2)/1 = 1 = tf/2, a triangle; q(1) = a/2 = 0.5.
    q, qd, _ = trapezoidal(0.0, 1.0, np.array([0.0, 0.5, 1.0, 1.5, 2.0]), V=1.0)
    np.testing.assert_allclose(q, [0.0, 0.125, 0.5, 0.875, 1.0], atol=1e-15)
    np.testing.assert_allclose(qd, [0.0, 0.5, 1.0, 0.5, 0.0], atol=1e-15)


def test_trapezoidal_negative_move_and_v_sign() -> None:
    # Δ = -1: V is taken by magnitude and follows Δ's sign, so V = 0.25 and V = -0.25 give the same motion.
    a = trapezoidal(1.0, 0.0, 7, V=0.25)
    b = trapezoidal(1.0, 0.0, 7, V=-0.25)
    np.testing.assert_allclose(a[0], b[0])
    np.testing.assert_allclose(a[0], 1.0 - trapezoidal(0.0, 1.0, 7)[0], atol=1e-15)
    assert np.all(a[1] <= 0)


@pytest.mark.parametrize("V, why", [(0.1, "too small"), (1 / 6, "too small"), (0.4, "too large")])
def test_trapezoidal_invalid_v(V: float, why: str) -> None:
    # Δ = 1, tf = 6: |V| must lie in (1/6, 1/3]
    with pytest.raises(ValueError, match=why) as err:
        trapezoidal(0.0, 1.0, 7, V=V)
    assert "(0.166667, 0.333333]" in str(err.value)


def test_trapezoidal_invalid_v_names_joint() -> None:
    with pytest.raises(ValueError, match="joint 1"):
        trapezoidal([0.0, 0.0], [1.0, 3.0], 7, V=0.25)  # joint 1: Δ = 3 needs V in (0.5, 1]


def test_trapezoidal_zero_move_is_constant() -> None:
    q, qd, qdd = trapezoidal(0.7, 0.7, 5, V=3.0)  # V is ignored for a joint that does not move
    np.testing.assert_array_equal(q, np.full(5, 0.7))
    np.testing.assert_array_equal(qd, 0.0)
    np.testing.assert_array_equal(qdd, 0.0)


def test_trapezoidal_per_axis_matches_scalar() -> None:
    q0, q1, V = np.array([0.0, 1.0, 2.0]), np.array([3.0, 1.0, 0.0]), np.array([1.5, 0.0, 1.0])
    t = np.linspace(0.0, 3.0, 13)
    q, qd, qdd = trapezoidal(q0, q1, t, V=V)
    assert q.shape == (13, 3)
    for k in range(3):
        qk, qdk, qddk = trapezoidal(q0[k], q1[k], t, V=V[k])
        np.testing.assert_allclose(q[:, k], qk, atol=1e-15)
        np.testing.assert_allclose(qd[:, k], qdk, atol=1e-15)
        np.testing.assert_allclose(qdd[:, k], qddk, atol=1e-15)
    np.testing.assert_allclose(q[-1], q1, atol=1e-14)
    np.testing.assert_allclose(q[0], q0, atol=1e-15)


def test_mtraj_stacks_axes() -> None:
    q0, q1 = np.array([0.0, 1.0]), np.array([2.0, -1.0])
    q, qd, qdd = mtraj(trapezoidal, q0, q1, 11)
    ref = trapezoidal(q0, q1, 11)
    for a, b in zip((q, qd, qdd), ref, strict=True):
        np.testing.assert_allclose(a, b, atol=1e-15)
    qj = mtraj(jtraj, q0, q1, 11)[0]
    np.testing.assert_allclose(qj, jtraj(q0, q1, 11)[0], atol=1e-15)


def test_linear_is_linspace() -> None:
    q0 = [*np.deg2rad([30.0, 0.0, 60.0]).tolist(), 0.0]
    q1 = [*np.deg2rad([90.0, 45.0, 90.0]).tolist(), 0.16]
    q, qd, qdd = linear(q0, q1, 100)  # the seed's SCARA move
    np.testing.assert_allclose(q, np.linspace(q0, q1, 100), atol=1e-15)
    np.testing.assert_allclose(qd, np.broadcast_to(np.subtract(q1, q0), (100, 4)), atol=1e-15)
    np.testing.assert_array_equal(qdd, 0.0)
    _, qd2, _ = linear(0.0, 1.0, np.array([0.0, 1.0, 4.0]))
    np.testing.assert_allclose(qd2, 0.25)


# --- ctraj -----------------------------------------------------------------------------------------------------------
def _angle(R: np.ndarray) -> float:
    return float(np.linalg.norm(rotation_log(R)))


def test_ctraj_endpoints_and_straight_line() -> None:
    T0 = transl(0.3, 0.0, 0.15)
    T1 = transl(0.3, 0.2, 0.15) @ homogeneous(rotz(0.8))
    Ts = ctraj(T0, T1, 100)
    assert Ts.shape == (100, 4, 4)
    np.testing.assert_array_equal(Ts[0], T0)
    np.testing.assert_array_equal(Ts[-1], T1)
    p = Ts[:, :3, 3]
    u = (p - p[0]) / np.linalg.norm(p[-1] - p[0])
    # every point on the segment: the component off the line direction is 0, progress monotone in [0, 1]
    d = np.array([0.0, 1.0, 0.0])
    np.testing.assert_allclose(u - np.outer(u @ d, d), 0.0, atol=1e-15)
    assert np.all(np.diff(u @ d) >= 0)
    # rotation turns about z in step with the position: angle = 0.8 · s
    s = u @ d
    np.testing.assert_allclose([_angle(T[:3, :3]) for T in Ts], 0.8 * s, atol=1e-12)


def test_ctraj_speed_profile_is_trapezoidal() -> None:
    # 7 steps: s = lspb(0, 1, 7) = [0, 1/16, 1/4, 1/2, 3/4, 15/16, 1] (by hand in test_trapezoidal_default_hand_values)
    Ts = ctraj(np.eye(4), transl(1.0, 0.0, 0.0), 7)
    np.testing.assert_allclose(Ts[:, 0, 3], [0, 1 / 16, 1 / 4, 1 / 2, 3 / 4, 15 / 16, 1], atol=1e-15)
    # Many steps: speeds up for the first third, constant in the middle third, slows down in the last.
    p = ctraj(np.eye(4), transl(1.0, 0.0, 0.0), 301)[:, 0, 3]
    v = np.diff(p)
    assert np.all(np.diff(v[:95]) > 0)
    np.testing.assert_allclose(v[105:195], v[150], rtol=1e-9)
    assert np.all(np.diff(v[205:]) < 0)
    # a time vector gives the same fractions (the profile is over t / t[-1])
    np.testing.assert_allclose(ctraj(np.eye(4), transl(1.0, 0.0, 0.0), np.linspace(0.0, 5.0, 7))[:, 0, 3],
                               Ts[:, 0, 3], atol=1e-15)  # fmt: skip


def test_ctraj_explicit_fractions() -> None:
    s = np.array([0.0, 0.1, 0.5, 1.0])
    Ts = ctraj(transl(0.0, 0.0, 0.0), transl(0.0, 0.0, 2.0), s=s)
    np.testing.assert_allclose(Ts[:, 2, 3], 2.0 * s, atol=1e-15)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        ctraj(np.eye(4), np.eye(4), s=[0.0, 1.5])
    with pytest.raises(ValueError, match="either"):
        ctraj(np.eye(4), np.eye(4), 10, s=[0.0, 1.0])
    with pytest.raises(ValueError, match="either"):
        ctraj(np.eye(4), np.eye(4))


def test_ctraj_slerp_through_180_degrees() -> None:
    # Identity to Rx(π): the quaternions (1, 0, 0, 0) and (0, ±1, 0, 0) are 90° apart on the sphere, so the turn is
    # about x at constant rate: angle(s) = π·s, Rx(±π/2) at s = 0.5.
    s = np.linspace(0.0, 1.0, 11)
    Ts = ctraj(np.eye(4), homogeneous(rotx(math.pi)), s=s)
    np.testing.assert_allclose([_angle(T[:3, :3]) for T in Ts], math.pi * s, atol=1e-12)
    for T in Ts[1:-1]:
        w = rotation_log(T[:3, :3])
        np.testing.assert_allclose(w[1:], 0.0, atol=1e-12)  # stays about x
    np.testing.assert_allclose(Ts[-1][:3, :3], rotx(math.pi), atol=1e-15)


def test_ctraj_shortest_arc_across_pi() -> None:
    # Rz(170°) to Rz(-170°) is a 20° turn through 180°, not 340° back through 0.
    s = np.linspace(0.0, 1.0, 5)
    Ts = ctraj(homogeneous(rotz(math.radians(170))), homogeneous(rotz(math.radians(-170))), s=s)
    yaw = np.degrees(np.arctan2(Ts[:, 1, 0], Ts[:, 0, 0]))
    np.testing.assert_allclose(np.mod(yaw, 360.0), [170, 175, 180, 185, 190], atol=1e-10)


def test_slerp_antipodal_is_constant() -> None:
    qa = matrix_to_quat(rotz(0.3) @ rotx(0.2))
    out = slerp(qa, -qa, np.linspace(0.0, 1.0, 5))
    np.testing.assert_allclose(out, np.broadcast_to(qa, (5, 4)), atol=1e-15)


def test_ctraj_rejects_bad_poses() -> None:
    bad = np.eye(4)
    bad[0, 0] = 2.0
    with pytest.raises(ValueError, match="rigid"):
        ctraj(bad, np.eye(4), 10)
    with pytest.raises(ValueError, match=r"\(4, 4\)"):
        ctraj(np.eye(3), np.eye(4), 10)
    with pytest.raises(ValueError, match="at least 2"):
        ctraj(np.eye(4), np.eye(4), 1)
