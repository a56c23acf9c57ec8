"""Jacobian against finite differences; manipulability and masks."""

import math

import numpy as np
import pytest

from app.kinematics import Joint, Mimic, Robot, condition_number, derive_mask, fk, jacobian, manipulability
from app.kinematics.dh import dh_rows, robot_from_dh
from app.kinematics.transforms import rotation_log, transl

from .test_fk import fanuc, planar2, puma_like_mixed

RNG = np.random.default_rng(3)


def numeric_jacobian(robot: Robot, q: np.ndarray, eps: float = 1e-6) -> np.ndarray:
    """Central differences: linear rows from positions, angular rows from log(R+ R-ᵀ)."""
    J = np.zeros((6, robot.n))
    for j in range(robot.n):
        dq = np.zeros(robot.n)
        dq[j] = eps
        Tp, Tm = fk(robot, q + dq), fk(robot, q - dq)
        J[:3, j] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * eps)
        J[3:, j] = rotation_log(Tp[:3, :3] @ Tm[:3, :3].T) / (2 * eps)
    return J


def gripper() -> Robot:
    j0 = Joint("shoulder", "revolute", post=transl(0.5, 0, 0))
    j1 = Joint(
        "elbow",
        "revolute",
        axis=np.array([0, 1, 1], dtype=float),
        origin=transl(0, 0, 0.1),
        post=transl(0.3, 0, 0),
        parent=0,
    )
    j2 = Joint(
        "wrist",
        "revolute",
        axis=np.array([1, 0, 0], dtype=float),
        parent=1,
        mimic=Mimic(1, 0.5, 0.1),
        post=transl(0, 0.2, 0),
    )
    return Robot("mimic", (j0, j1, j2))


@pytest.mark.parametrize("make", [fanuc, puma_like_mixed, planar2, gripper])
def test_jacobian_matches_finite_differences(make) -> None:
    r = make()
    for _ in range(5):
        q = RNG.uniform(-2, 2, r.n)
        np.testing.assert_allclose(jacobian(r, q), numeric_jacobian(r, q), atol=1e-8)


def test_tool_frame_jacobian_is_rotated_world() -> None:
    r = fanuc()
    q = RNG.uniform(-2, 2, 6)
    R = fk(r, q)[:3, :3]
    Jw, Jt = jacobian(r, q), jacobian(r, q, frame="tool")
    np.testing.assert_allclose(Jt[:3], R.T @ Jw[:3], atol=1e-14)
    np.testing.assert_allclose(Jt[3:], R.T @ Jw[3:], atol=1e-14)


def test_planar_manipulability_closed_form() -> None:
    # For a planar 2R arm over the x, y rows: w = l1 l2 |sin q2| (Yoshikawa 1985).
    r = planar2()
    mask = [1, 1, 0, 0, 0, 0]
    for q2 in [0.3, 1.2, -2.0]:
        assert manipulability(r, [0.5, q2], mask=mask) == pytest.approx(0.4 * 0.25 * abs(math.sin(q2)), rel=1e-12)
    assert manipulability(r, [0.5, 0.0], mask=mask) == pytest.approx(0.0, abs=1e-15)
    assert condition_number(r, [0.5, 0.0], mask=mask) == math.inf


def test_derived_masks() -> None:
    assert list(derive_mask(planar2())) == [1, 1, 0, 0, 0, 0]  # two joints control two rows: x, y
    assert list(derive_mask(fanuc())) == [1, 1, 1, 1, 1, 1]
    scara = robot_from_dh(
        dh_rows(
            "standard",
            [0, 0, 0, 0],
            [0, 0.086, -0.092, 0],
            [0.4, 0.25, 0, 0],
            [0, 0, math.pi, 0],
            kinds=["revolute", "revolute", "revolute", "prismatic"],
        ),
        name="scara",
    )
    assert list(derive_mask(scara)) == [1, 1, 1, 0, 0, 1]
    # the full 6-row measure of a 4-joint arm is zero everywhere; the task-row one is not
    q = np.array([0.3, 0.8, 0.1, 0.05])
    assert manipulability(scara, q, mask=np.ones(6)) == pytest.approx(0.0, abs=1e-12)
    assert manipulability(scara, q) > 1e-3


def test_translational_variant() -> None:
    r = fanuc()
    q = RNG.uniform(-1, 1, 6)
    J = jacobian(r, q)[:3]
    assert manipulability(r, q, translational=True) == pytest.approx(math.sqrt(np.linalg.det(J @ J.T)), rel=1e-12)


def test_task_measures_equal_the_separate_ones() -> None:
    from app.kinematics.jacobian import task_measures

    for r in (fanuc(), puma_like_mixed(), planar2()):
        for _ in range(5):
            q = RNG.uniform(-2, 2, r.n)
            w, c = task_measures(r, q)
            assert w == pytest.approx(manipulability(r, q), rel=1e-9, abs=1e-15)
            assert c == pytest.approx(condition_number(r, q), rel=1e-9)


def test_singular_values_of_known_and_random_matrices() -> None:
    from app.kinematics.jacobian import singular_values
    from app.kinematics.transforms import rotx, rotz

    # U diag(σ) Vᵀ with orthogonal U, V: the σ come back, largest first, to rounding
    sigma = np.array([3.0, 0.5, 1e-7])
    A = rotz(0.7) @ rotx(-1.2) @ np.diag(sigma) @ rotx(0.4).T
    np.testing.assert_allclose(singular_values(A), np.sort(sigma)[::-1], rtol=1e-9, atol=1e-15)
    # a rank-one 2 × 3 matrix u vᵀ has the single singular value |u| |v|
    u, v = np.array([1.0, 2.0]), np.array([2.0, -1.0, 2.0])
    np.testing.assert_allclose(singular_values(np.outer(u, v)), [np.sqrt(5) * 3, 0.0], atol=1e-12)
    assert singular_values(np.zeros((3, 4))).tolist() == [0.0, 0.0, 0.0]
    # against LAPACK (numpy's gesdd), every shape a task Jacobian takes, with repeated rows and wide scales
    for m, n in [(6, 6), (4, 4), (3, 4), (6, 4), (4, 6), (2, 7), (1, 3), (6, 7)]:
        for _ in range(20):
            M = RNG.normal(size=(m, n)) * 10.0 ** RNG.uniform(-4, 4)
            if m > 1 and RNG.random() < 0.3:
                M[0] = 2 * M[1]
            ref = np.linalg.svd(M, compute_uv=False)
            np.testing.assert_allclose(singular_values(M), ref, rtol=0, atol=1e-13 * ref[0])


def test_condition_is_infinite_at_a_singularity() -> None:
    r = planar2()  # two links: stretched out (q2 = 0), the arm cannot move along itself
    mask = [1, 1, 0, 0, 0, 0]
    assert condition_number(r, np.array([0.4, 0.0]), mask=mask) == float("inf")
    assert np.isfinite(condition_number(r, np.array([0.4, 1.0]), mask=mask))
