"""IK by behaviour: verified round trips, limits, honest failures, masks, continuity, batch == single.

Every success claim is re-checked here with the public fk and the numpy rotation log, independently of the kernels.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

from app.kinematics import Robot, fk
from app.kinematics.ik import BatchIKResult, IKResult, ik, ik_batch, ik_solutions
from app.kinematics.transforms import rotation_log, rotx, roty, transl
from app.robotfile import load_robot

ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"
# robot files (not scenes): the ones with a joint table
ROBOT_FILES = sorted(p.name for p in ROBOTS_DIR.glob("*.yaml") if "joints" in (yaml.safe_load(p.read_text()) or {}))
TOL = 1e-9


def robot(name: str) -> Robot:
    r: Robot = load_robot(ROBOTS_DIR / name)
    return r


def single(r: Robot, T: np.ndarray, **kw: object) -> IKResult:
    res = ik(r, T, **kw)  # type: ignore[arg-type]
    assert isinstance(res, IKResult)
    return res


def residual(r: Robot, q: np.ndarray, T: np.ndarray, mask: np.ndarray | None = None) -> tuple[float, float]:
    """(position error [m], rotation error [rad]) over the masked rows, from the public fk."""
    rows = np.asarray(r.task_mask if mask is None else mask) != 0
    Tq = fk(r, q)
    dp = (T[:3, 3] - Tq[:3, 3])[rows[:3]]
    dr = rotation_log(T[:3, :3] @ Tq[:3, :3].T)[rows[3:]]
    return float(np.linalg.norm(dp)), float(np.linalg.norm(dr))


def random_q(r: Robot, rng: np.random.Generator, k: int) -> np.ndarray:
    lo = np.where(np.isfinite(r.qlim[:, 0]), r.qlim[:, 0], -math.pi)
    hi = np.where(np.isfinite(r.qlim[:, 1]), r.qlim[:, 1], math.pi)
    return rng.uniform(lo, hi, size=(k, r.n))


def test_robot_files_found() -> None:
    assert {"puma560.yaml", "panda.yaml", "stanford.yaml", "fanuc.yaml", "scara.yaml", "cartesian.yaml"} <= set(
        ROBOT_FILES
    )


@pytest.mark.parametrize("name", ROBOT_FILES)
def test_round_trip_cold_and_warm(name: str) -> None:
    r = robot(name)
    rng = np.random.default_rng(1)
    for q_true in random_q(r, rng, 25):
        T = fk(r, q_true)
        for q0 in (None, q_true + 0.05 * np.where(r.is_revolute, 1.0, 0.1) * rng.standard_normal(r.n)):
            res = single(r, T, q0=None if q0 is None else np.clip(q0, r.qlim[:, 0], r.qlim[:, 1]))
            assert res.success, res.reason
            assert res.reason == ""
            pe, re = residual(r, res.q, T)
            assert pe <= TOL and re <= TOL
            assert res.position_error <= TOL and res.rotation_error <= TOL
            assert r.within_limits(res.q)


def test_success_means_verified_and_inside_limits() -> None:
    # The Panda's tight limits (joint 4 in [-3.07, -0.07], joint 6 in [-0.02, 3.75]): every returned q is inside them,
    # failed or not, and a claimed success always has the stated residual.
    r = robot("panda.yaml")
    rng = np.random.default_rng(2)
    targets = fk(r, random_q(r, rng, 40))
    targets[::4, :3, 3] *= 3.0  # a quarter of them out of reach
    b = ik_batch(r, targets)
    for i in range(len(b)):
        assert r.within_limits(b.q[i])
        pe, re = residual(r, b.q[i], targets[i])
        assert b.success[i] == (pe <= TOL and re <= TOL)
    assert not b.success[::4].any() and b.success[1::4].all()


def test_already_solved_returns_at_once() -> None:
    r = robot("puma560.yaml")
    q = np.radians([10, 60, -120, 20, 40, 30])
    res = single(r, fk(r, q), q0=q)
    assert res.success and res.iterations == 0 and res.restarts_used == 0
    np.testing.assert_array_equal(res.q, q)


def test_solved_results_are_whole_frozen_ik_results() -> None:
    # a successful solve builds its IKResult without the dataclass __init__ (ik._solved, the hot path): it must
    # still be a whole, frozen IKResult of both methods, and the caller's arrays are passed to the kernels uncopied
    # but never written (q0 and T as the caller gave them: float64, C-contiguous, writable)
    import dataclasses

    r = robot("puma560.yaml")
    q = np.radians([10, 60, -120, 20, 40, 30])
    T = fk(r, q)
    q0, T0 = q + 0.01, T.copy()
    for method in ("auto", "numerical"):
        res = single(r, T, q0=q0, method=method)
        assert res.success and vars(res).keys() == {f.name for f in dataclasses.fields(IKResult)}
        assert res.method == ("closed form" if method == "auto" else "numerical")
        assert res.reason == "" and (res.config != "") == (method == "auto")
        with pytest.raises(dataclasses.FrozenInstanceError):
            res.success = False  # type: ignore[misc]
        assert dataclasses.replace(res, success=False).q is res.q
        np.testing.assert_array_equal(q0, q + 0.01)
        np.testing.assert_array_equal(T, T0)


def test_beyond_reach_fails_with_a_reason() -> None:
    r = robot("puma560.yaml")
    res = single(r, transl(2.0, 0.0, 0.5), restarts=5)
    assert not res.success
    # the closed form (the Puma has a spherical wrist) proves it: no real root
    assert res.reason.startswith("beyond reach")
    # the Puma reaches about 0.92 m from its shoulder, so the returned pose is > 1 m away; and the reported error is
    # the verified one at the returned q
    assert res.position_error > 1.0
    assert residual(r, res.q, transl(2.0, 0.0, 0.5))[0] == pytest.approx(res.position_error)
    assert r.within_limits(res.q)


def test_full_pose_for_the_scara_fails_honestly() -> None:
    r = robot("scara.yaml")
    q = np.array([0.3, -0.4, 0.5, 0.05])
    T = fk(r, q)
    T[:3, :3] = T[:3, :3] @ rotx(0.3)  # tilted: a SCARA's tool axis is always vertical
    res = single(r, T, mask=np.ones(6), restarts=5)
    assert not res.success
    assert res.reason.startswith("not found after 5 restarts")  # no bound proves a tilt unreachable
    assert res.rotation_error == pytest.approx(0.3, abs=1e-6)
    # with the robot's own mask (x y z yaw) the same target's position and yaw are met
    masked = single(r, T)
    assert masked.success
    assert np.allclose(fk(r, masked.q)[:3, 3], T[:3, 3], atol=TOL)


def test_limit_named_in_the_reason() -> None:
    r = robot("cartesian.yaml")  # reach x in [300, 700] mm
    res = single(r, transl(0.8, 0.2, 0.1), restarts=3)
    assert not res.success
    # the closed form's one root puts Y at 500 mm (x = 300 + Y mm)
    assert res.reason == "every solution breaks a joint limit (Y at 500 mm, limit 400 mm)"
    assert res.q[1] == pytest.approx(0.4)
    # the numerical solver (a full-pose-free mask the closed form does not cover) names the joint it holds
    res = single(r, transl(0.8, 0.2, 0.1), restarts=3, mask=[1, 1, 1, 0, 0, 0])
    assert res.reason.startswith("not found after 3 restarts")
    assert "at its limit" in res.reason and "Y" in res.reason


def test_masked_solves_scara_and_cartesian() -> None:
    rng = np.random.default_rng(3)
    for name in ("scara.yaml", "cartesian.yaml"):
        r = robot(name)
        assert list(r.task_mask) == [1, 1, 1, 0, 0, 1]
        for q_true in random_q(r, rng, 20):
            T = fk(r, q_true)
            res = single(r, T)
            assert res.success, res.reason
            Tq = fk(r, res.q)
            assert np.allclose(Tq[:3, 3], T[:3, 3], atol=TOL)
            # position and yaw met: the tool's x axis points the same way
            assert np.allclose(Tq[:3, 0], T[:3, 0], atol=1e-8)


def test_position_only_leg() -> None:
    r = robot("walker_leg.yaml")
    assert list(r.task_mask) == [1, 1, 1, 0, 0, 0]
    q_true = np.radians([10, 70, -80])
    T = fk(r, q_true)
    T[:3, :3] = roty(1.0)  # any orientation: the mask ignores it
    res = single(r, T)
    assert res.success and res.rotation_error == 0.0
    assert np.allclose(fk(r, res.q)[:3, 3], T[:3, 3], atol=TOL)


def test_seed_cartesian_line_keeps_y_at_its_lower_limit() -> None:
    # DESIGN.md section 2: ctraj from transl(300, 0, 150) to transl(300, 200, 150) mm with the identity rotation.
    # X moves the tool along world +y, Y along +x (tool at x = 300 mm when Y = 0), Z along z, U about z. So the whole
    # line has Y exactly at its lower limit 0 (inclusive), X = y, Z = 150 mm, U = 0 (identity yaw).
    r = robot("cartesian.yaml")
    q = None
    for y in np.linspace(0.0, 0.2, 21):
        res = single(r, transl(0.3, y, 0.15), q0=q)
        assert res.success, res.reason
        assert res.q[1] == pytest.approx(0.0, abs=1e-12) and res.q[1] >= 0.0
        np.testing.assert_allclose(res.q[[0, 2, 3]], [y, 0.15, 0.0], atol=1e-9)
        q = res.q


@pytest.mark.parametrize(("name", "joint"), [("puma560.yaml", 5), ("ur5.yaml", 0), ("ur5.yaml", 5)])
def test_warm_started_path_has_no_jumps(name: str, joint: int) -> None:
    # 100 nearby targets along a joint-space line on which one joint passes through ±180° (allowed: its range covers
    # more than a full turn). Warm-starting each solve from the previous solution must follow the line, not jump by 2π.
    r = robot(name)
    qa = np.radians([20.0, 50.0, -100.0, 30.0, 40.0, 30.0])
    qb = qa + np.radians([10.0, 5.0, -5.0, 10.0, 10.0, 10.0])
    qa[joint], qb[joint] = math.radians(150.0), math.radians(210.0)
    path = np.linspace(qa, qb, 100)
    q = path[0]
    sols = []
    for T in fk(r, path):
        res = single(r, T, q0=q)
        assert res.success, res.reason
        sols.append(res.q)
        q = res.q
    steps = np.abs(np.diff(np.array(sols), axis=0))
    assert steps.max() < 0.05  # the path's own steps are ≤ 0.011 rad
    assert sols[-1][joint] == pytest.approx(math.radians(210.0), abs=1e-6)


def test_revolute_result_nearest_q0_modulo_2pi() -> None:
    r = robot("ur5.yaml")  # ±360°: every angle has two representatives
    q_true = np.radians([30.0, -60.0, 80.0, -40.0, 60.0, 100.0])
    T = fk(r, q_true)
    q0 = q_true.copy()
    q0[5] -= 2 * math.pi - 0.01  # near the other representative of joint 6
    res = single(r, T, q0=q0)
    assert res.success
    assert res.q[5] == pytest.approx(q_true[5] - 2 * math.pi, abs=1e-6)


def test_prismatic_joint_never_wrapped() -> None:
    r = robot("stanford.yaml")
    rng = np.random.default_rng(4)
    for q_true in random_q(r, rng, 10):
        res = single(r, fk(r, q_true), q0=q_true + np.array([0, 0, 0.05, 0, 0, 0]))
        assert res.success
        assert r.qlim[2, 0] <= res.q[2] <= r.qlim[2, 1]


@pytest.mark.parametrize("name", ["puma560.yaml", "scara.yaml", "panda.yaml"])
def test_batch_equals_single(name: str) -> None:
    r = robot(name)
    rng = np.random.default_rng(5)
    Q = random_q(r, rng, 30)
    T = fk(r, Q)
    T[-3:, :3, 3] += 5.0  # some failures too
    Q0 = np.clip(Q + 0.05 * rng.standard_normal(Q.shape), r.qlim[:, 0], r.qlim[:, 1])
    for q0 in (None, Q0):
        b = ik(r, T, q0=q0, restarts=10)
        assert isinstance(b, BatchIKResult) and len(b) == len(T)
        for i in range(len(T)):
            s = single(r, T[i], q0=None if q0 is None else q0[i], restarts=10, method="numerical")
            if not s.success:  # the single call's own answer (the closed form's, on the Puma and the SCARA)
                s = single(r, T[i], q0=None if q0 is None else q0[i], restarts=10)
            np.testing.assert_array_equal(b.q[i], s.q)
            assert b[i].success == s.success and b[i].reason == s.reason
            assert b.iterations[i] == s.iterations and b.restarts_used[i] == s.restarts_used
            assert b.position_error[i] == s.position_error


def test_batch_solves_what_the_numerical_solver_misses_by_the_closed_form() -> None:
    # One LM iteration and no restart: the numerical solver fails most of these reachable targets, the closed form
    # (FANUC: a spherical wrist) solves every one; each row is then the single call's (method 'auto') answer.
    r = robot("fanuc.yaml")
    T = fk(r, random_q(r, np.random.default_rng(7), 40))
    numerical = [single(r, t, max_iter=1, restarts=0, method="numerical") for t in T]
    assert sum(not s.success for s in numerical) >= 20
    b = ik(r, T, max_iter=1, restarts=0)
    assert isinstance(b, BatchIKResult) and b.success.all()
    for i, s in enumerate(numerical):
        expected = s if s.success else single(r, T[i], max_iter=1, restarts=0)
        np.testing.assert_array_equal(b.q[i], expected.q)
        assert b.iterations[i] == expected.iterations and b.reasons[i] == ""
        pe, re = residual(r, b.q[i], T[i])
        assert pe <= TOL and re <= TOL and r.within_limits(b.q[i])


def test_same_seed_same_result_other_seed_still_correct() -> None:
    r = robot("puma560.yaml")
    T = fk(r, np.radians([40.0, 100.0, -150.0, 60.0, -50.0, 200.0]))
    a, b = single(r, T, seed=7), single(r, T, seed=7)
    np.testing.assert_array_equal(a.q, b.q)
    c = single(r, T, seed=8)
    assert c.success and residual(r, c.q, T)[0] <= TOL


def test_tol_below_float64_fails_with_a_reason() -> None:
    r = robot("fanuc.yaml")
    res = single(r, fk(r, np.radians([10.0, 20.0, 30.0, 40.0, 50.0, 60.0])), tol=1e-300, restarts=1)
    assert not res.success
    assert res.reason.startswith("did not converge to tol=1e-300")


def test_ik_solutions_distinct_verified_and_ordered() -> None:
    r = robot("puma560.yaml")
    q_now = np.radians([20.0, 60.0, -120.0, 30.0, 40.0, 50.0])
    T = fk(r, q_now)
    sols = ik_solutions(r, T, q_current=q_now, starts=64)
    assert len(sols) >= 2  # elbow up/down, wrist flip: the Puma has up to 8 within limits
    np.testing.assert_allclose(sols[0].q, q_now, atol=1e-6)
    d = [np.linalg.norm(s.q - q_now) for s in sols]
    assert d == sorted(d)
    for s in sols:
        assert r.within_limits(s.q)
        assert max(residual(r, s.q, T)) <= TOL
    for i in range(len(sols)):
        for j in range(i):
            # values 2π apart inside the limits (the Puma's q6 spans ±266°) are distinct solutions
            assert np.max(np.abs(sols[i].q - sols[j].q)) > 1e-4


def test_ik_solutions_unreachable_is_empty() -> None:
    r = robot("scara.yaml")
    sols = ik_solutions(r, transl(3.0, 0.0, 0.3), starts=8)
    assert len(sols) == 0 and sols.beyond_reach


def test_bad_inputs_are_errors() -> None:
    r = robot("puma560.yaml")
    with pytest.raises(ValueError, match="T_target"):
        ik(r, np.eye(3))
    with pytest.raises(ValueError, match="mask"):
        ik(r, np.eye(4), mask=np.zeros(6))
    with pytest.raises(ValueError, match="q0"):
        ik(r, np.eye(4), q0=np.zeros(5))


def test_batch_on_threads_equals_one_thread_and_single() -> None:
    # ik.py schedules a batch dynamically over numba's thread count; the answer must not depend on it.
    import numba

    r = robot("puma560.yaml")
    rng = np.random.default_rng(8)
    Q = random_q(r, rng, 96)
    T = fk(r, Q)
    T[::17, :3, 3] += 5.0  # a few failures
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = ik(r, T, restarts=3)
        numba.set_num_threads(threads)  # the default: all cores
        many = ik(r, T, restarts=3)
    finally:
        numba.set_num_threads(threads)
    assert isinstance(one, BatchIKResult) and isinstance(many, BatchIKResult)
    np.testing.assert_array_equal(one.q, many.q)
    assert one.reasons == many.reasons
    for i in (0, 17, 50, 95):
        s = single(r, T[i], restarts=3, method="numerical")
        if not s.success:  # beyond reach (17): the single call's closed-form answer and reason
            s = single(r, T[i], restarts=3)
        np.testing.assert_array_equal(many.q[i], s.q)
        assert many.reasons[i] == s.reason


def test_non_finite_inputs_are_errors() -> None:
    r = robot("puma560.yaml")
    T = np.eye(4)
    T[0, 3] = np.nan
    with pytest.raises(ValueError, match="T_target"):
        ik(r, T)
    with pytest.raises(ValueError, match="q0"):
        ik(r, np.eye(4), q0=np.full(6, np.inf))
    with pytest.raises(ValueError, match="mask"):
        ik(r, np.eye(4), mask=[1, 1, 1, np.nan, 0, 0])


def test_settings_cache_keeps_masks_apart() -> None:
    # ik caches the validated settings per robot and mask: a second mask must not reuse the first one's.
    r = robot("puma560.yaml")
    q = np.radians([10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    T = fk(r, q)
    T_moved = T.copy()
    T_moved[:3, :3] = T[:3, :3] @ np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    full = single(r, T_moved, q0=q, restarts=0, max_iter=5)
    pos = single(r, T_moved, q0=q, mask=[1, 1, 1, 0, 0, 0], restarts=0)
    assert pos.success and pos.iterations == 0 and np.array_equal(pos.q, q)  # the position already matches
    # the full mask needs the tool turned 90° about its z: q6 moves (the closed form answers at once)
    assert full.success and full.q[5] == pytest.approx(q[5] + math.pi / 2)
