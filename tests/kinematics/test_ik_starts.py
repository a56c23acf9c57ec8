"""The numerical solver's cold start (issue #21, the restarts tail): the per-robot start table, the first attempt from
its entry nearest the target, restarts from the table; behaviour only (iteration and restart counts, never times)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from app.kinematics import Robot, _ik_kernels, fk
from app.kinematics.fk import packed
from app.kinematics.ik import START_TABLE, IKResult, _limits, _start_table, ik
from app.kinematics.transforms import rotation_log
from app.robotfile import load_robot, robot_from_yaml

ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"
NUMERICAL_6 = ("stanford.yaml", "ur5.yaml")  # the 6-joint arms without a closed form
TOL = 1e-9


def robot(name: str) -> Robot:
    r: Robot = load_robot(ROBOTS_DIR / name)
    return r


def table(r: Robot) -> tuple[np.ndarray, np.ndarray]:
    flat = _start_table(r)
    n = r.n
    k = len(flat) // (n + 12)
    return flat[: k * n].reshape(k, n), flat[k * n :].reshape(k, 3, 4)


def random_targets(r: Robot, seed: int, k: int) -> np.ndarray:
    lo = np.where(np.isfinite(r.qlim[:, 0]), r.qlim[:, 0], -math.pi)
    hi = np.where(np.isfinite(r.qlim[:, 1]), r.qlim[:, 1], math.pi)
    q = np.random.default_rng(seed).uniform(lo, hi, size=(k, r.n))
    T: np.ndarray = fk(r, q)
    return T


@pytest.mark.parametrize("name", ["stanford.yaml", "ur5.yaml", "panda.yaml", "walker_leg.yaml", "puma560.yaml"])
def test_start_table_is_home_then_starts_inside_the_limits(name: str) -> None:
    r = robot(name)
    Q, T = table(r)
    assert Q.shape == (START_TABLE, r.n)
    np.testing.assert_array_equal(Q[0], _limits(r)[1])  # home, moved into the limits
    assert all(r.within_limits(q) for q in Q)
    np.testing.assert_allclose(T, fk(r, Q)[:, :3, :], atol=1e-12)  # the poses are the starts' fk
    np.testing.assert_array_equal(_start_table.__wrapped__(r), _start_table(r))  # a fixed seed: the same table
    # drawn from the middle 70% of each range a joint is clamped to, from one turn about the middle of a range that
    # covers a turn or more (home aside)
    lo, hi = r.qlim[:, 0], r.qlim[:, 1]
    finite = np.isfinite(lo) & np.isfinite(hi)
    mid, half = (lo + hi) / 2, (hi - lo) / 2
    turns = np.asarray(r.is_revolute) & (hi - lo >= 2 * math.pi)
    part = np.where(turns, math.pi, 0.7 * half)
    assert np.all(np.abs(Q[1:, finite] - mid[finite]) <= part[finite] + 1e-12)
    assert np.all(np.abs(Q[1:, ~finite]) <= math.pi + 1e-12)


@pytest.mark.parametrize("k", [0, 5, 17, START_TABLE - 1])
def test_cold_solve_starts_from_the_table_entry_nearest_the_target(k: int) -> None:
    # A target at the pose of entry k: that entry has zero error, so the cold solve answers with it at once.
    r = robot("stanford.yaml")
    Q, _ = table(r)
    res = ik(r, fk(r, Q[k]))
    assert isinstance(res, IKResult)
    assert res.success and res.iterations == 0 and res.restarts_used == 0
    np.testing.assert_array_equal(res.q, Q[k])


@pytest.mark.parametrize(
    ("name", "mask"),
    [("stanford.yaml", None), ("panda.yaml", None), ("scara.yaml", [1.0, 1.0, 1.0, 0.0, 0.0, 1.0])],
)
def test_cold_start_is_the_entry_of_lowest_masked_cost(name: str, mask: list[float] | None) -> None:
    # The kernel bounds each entry's cost before computing its rotation log and skips the hopeless ones; the entry
    # it starts from must still be the argmin of the full cost, here computed independently with numpy. With no
    # iterations and no restarts the answer is that start itself (modulo 2π on revolute joints).
    r = robot(name)
    Q, P = table(r)
    w = np.asarray(r.task_mask if mask is None else mask, dtype=float)
    for T in random_targets(r, 5, 150):
        dp = T[:3, 3] - P[:, :, 3]
        dr = rotation_log(T[:3, :3][None] @ np.swapaxes(P[:, :, :3], 1, 2))
        k = int(np.argmin((w[:3] * dp**2).sum(axis=1) + (w[3:] * dr**2).sum(axis=1)))
        res = ik(r, T, mask=mask, max_iter=0, restarts=0, method="numerical")
        assert isinstance(res, IKResult)
        np.testing.assert_allclose(np.cos(res.q - Q[k]), 1.0, atol=1e-12)
        np.testing.assert_allclose(np.sin(res.q - Q[k]), 0.0, atol=1e-6)


@pytest.mark.parametrize(
    ("name", "first_ok", "p99_iterations"),
    # measured on these 400 targets (2026-12-17): first attempt 86.8%, 82.5%, 79.0%; p99 64, 63, 188 iterations;
    # main before the start table (home, then uniform random restarts): 71.3%, 86.5%, 76.8%; p99 159, 81, 175
    # (on 2,000 targets the p99 is lower on all three, 192 / 102 / 201 -> 83 / 86 / 153: docs/benchmarks.md)
    # with the sliding stall window (2026-12-17): first attempt 86.0%, 81.0%, 78.0%; p99 63, 66, 174 iterations
    # without the geodesic-acceleration probe, restarts from entries near the pose and far from the starts tried
    # (2026-12-17, evening): first attempt 85.8%, 77.8%, 75.5%; p99 98, 71, 227 (the 4th-5th largest of 400: on
    # 10,000 targets, seeds 0 and 1, the p99 fell, Stanford 81 / 87 -> 71 / 74, UR5 73 / 72 -> 68 / 65, Panda
    # 145 / 148 -> 140 / 116, and an iteration costs less: docs/benchmarks.md)
    # with the short stall window on a cold solve's table restarts (the first attempt keeps the long one): first
    # attempt 85.8%, 77.8%, 75.5%; p99 85, 61, 173 (10,000 targets, seeds 0 / 1: 61 / 67, 62 / 63, 124 / 119)
    # with the table drawn from the middle 70% of each clamped range (2026-12-18; UR5's joints turn fully, its table
    # is unchanged): first attempt 78.0%, 77.8%, 68.5% (starts nearer the limits stall more often on the first
    # attempt); p99 78, 61, 145 (10,000 targets, seeds 0 / 1: 53 / 54, 62 / 63, 110 / 114)
    [("stanford.yaml", 0.76, 100), ("ur5.yaml", 0.76, 75), ("panda.yaml", 0.66, 200)],
)
def test_cold_tail_random_reachable_targets(name: str, first_ok: float, p99_iterations: float) -> None:
    # 400 seeded random reachable targets, cold: every one verified, most on the first attempt, a bounded tail.
    check_cold_tail(robot(name), first_ok, p99_iterations)


def test_cold_tail_of_an_arm_whose_joints_turn_once(tmp_path: Path) -> None:
    # The toolbox's own UR5 (roboticstoolbox.models.DH.UR5) limits every joint to ±180°: one whole turn, so the start
    # table must cover the whole turn, not the middle half's ±90° (half the arm's poses). The same 400 targets,
    # numbers measured 2026-12-18: first attempt 78.8% -> 81.3%, LM-iteration p99 108 -> 57 (robots/ur5.yaml's
    # ±360°: 61).
    text = (ROBOTS_DIR / "ur5.yaml").read_text(encoding="utf-8")
    assert text.count("qlim: [-360, 360]") == 6
    path = tmp_path / "ur5_180.yaml"
    path.write_text(text.replace("qlim: [-360, 360]", "qlim: [-180, 180]"), encoding="utf-8")
    r: Robot = load_robot(path)
    Q, _ = table(r)
    assert np.all(np.abs(Q) <= math.pi)
    assert np.all(np.abs(Q[1:]).max(axis=0) > 0.75 * math.pi)  # beyond the middle half on every joint
    check_cold_tail(r, 0.80, 75)


def test_cold_tail_of_the_puma_through_the_numerical_solver() -> None:
    # The Puma 560's limits (q2, q3 270°, q5 200°) put many targets' solutions near several limits at once; attempts
    # free of the revolute limits whose solutions are turned into them (2026-12-18): on these 400 targets first
    # attempt 80.0% -> 79.0%, p99 79 -> 104 iterations (the 4th largest of 400; on 10,000 targets, seeds 0 / 1,
    # 110 / 116 -> 85 / 91, 99.99% -> 100% solved); a free attempt nearing a solution outside the limits given up:
    # p99 76 (10,000 targets: 76 / 80); _MU_UP 10 and _OUT_MARGIN 0.05: first attempt 79.0% -> 80.0%, p99 76 (10,000
    # targets: 68 / 66); the wrist flipped where a free attempt nears a solution outside the limits (_wrist_flip):
    # first attempt 87.25%, p99 59 (10,000 targets: 55 / 56)
    check_cold_tail(robot("puma560.yaml"), 0.76, 110, "numerical")


def test_a_target_near_several_limits_is_found_free_of_them() -> None:
    # Seed 1's target 8222 of 10,000 (2026-12-18): q1, q3, q5 within 1-6% of their limits; every attempt held at the
    # limits stalled at one (0.034 m off after 100 restarts). A free attempt's solution, turned into the limits,
    # answers it; verified here with fk and the limits.
    r = robot("puma560.yaml")
    t = random_targets(r, 1, 10000)[8222]
    res = ik(r, t, method="numerical")
    assert isinstance(res, IKResult)
    assert res.success and res.restarts_used < 100
    assert np.abs(fk(r, res.q)[:3, 3] - t[:3, 3]).max() <= 1e-9
    assert np.abs(rotation_log(fk(r, res.q)[:3, :3] @ t[:3, :3].T)).max() <= 1e-9
    assert r.within_limits(res.q)


@pytest.mark.parametrize(("name", "spherical"), [("puma560.yaml", True), ("stanford.yaml", True), ("ur5.yaml", False)])
def test_the_wrist_flip_is_the_same_pose_only_on_a_spherical_wrist(name: str, spherical: bool) -> None:
    # _wrist_flip's (v4 + π, −v5, v6 + π): the wrist's other solution where the last three axes meet (the Puma's and
    # the Stanford arm's, Craig 3rd ed. §4.7), another pose on the UR5 (its wrist axes do not meet); checked with fk.
    r = robot(name)
    P, path, _ = packed(r)
    lo = np.where(np.isfinite(r.qlim[:, 0]), r.qlim[:, 0], -math.pi)
    hi = np.where(np.isfinite(r.qlim[:, 1]), r.qlim[:, 1], math.pi)
    for q in np.random.default_rng(4).uniform(lo, hi, size=(20, r.n)):
        qf = np.empty(r.n)
        assert _ik_kernels._wrist_flip(P, path, q, qf)
        np.testing.assert_array_equal(qf[:3], q[:3])
        moved = np.abs(fk(r, qf) - fk(r, q)).max()
        assert moved <= 1e-12 if spherical else moved > 1e-3


def test_a_solve_without_restarts_stays_inside_the_limits() -> None:
    # A target beyond q2's upper limit (225°), from a start next to it: with no restart to follow, the one attempt is
    # held at the limits and ends at the nearest pose inside them, q2 at its limit (a free attempt would reach the
    # pose outside them).
    r = robot("puma560.yaml")
    q = np.radians([10.0, 230.0, -100.0, 20.0, 30.0, 40.0])
    q0 = np.radians([10.0, 220.0, -100.0, 20.0, 30.0, 40.0])
    res = ik(r, fk(r, q), q0=q0, restarts=0, method="numerical")
    assert isinstance(res, IKResult)
    assert not res.success and r.within_limits(res.q)
    assert res.q[1] == pytest.approx(math.radians(225.0))


def check_cold_tail(r: Robot, first_ok: float, p99_iterations: float, method: str = "auto") -> None:
    T = random_targets(r, 11, 400)
    res = [ik(r, t, method=method) for t in T]
    assert all(isinstance(x, IKResult) and x.success for x in res)
    iters = np.array([x.iterations for x in res])
    restarts = np.array([x.restarts_used for x in res])
    assert np.mean(restarts == 0) >= first_ok
    assert np.percentile(iters, 99) <= p99_iterations
    again = [ik(r, t, method=method) for t in T[:20]]  # deterministic
    for a, b in zip(res, again):
        assert isinstance(b, IKResult)
        np.testing.assert_array_equal(a.q, b.q)
        assert a.iterations == b.iterations


def test_warm_solve_ignores_the_table_on_its_first_attempt() -> None:
    # q0 already meets the target: 0 iterations from q0 itself, whatever the table holds.
    r = robot("ur5.yaml")
    q = np.radians([10.0, -70.0, 80.0, -100.0, -80.0, 30.0])
    res = ik(r, fk(r, q), q0=q)
    assert isinstance(res, IKResult)
    assert res.success and res.iterations == 0
    np.testing.assert_array_equal(res.q, q)


def test_failure_still_counts_every_restart() -> None:
    # An unreachable target: the table's entries and then random starts are all tried, and the reason says how many.
    r = robot("stanford.yaml")
    T = fk(r, table(r)[0][3])
    T[:3, 3] += 5.0
    res = ik(r, T, restarts=40)
    assert isinstance(res, IKResult)
    assert not res.success and res.restarts_used == 40
    assert "beyond reach" in res.reason or "not found after 40 restarts" in res.reason


def test_a_crawling_near_miss_is_continued_without_the_stall_rule() -> None:
    # Two of 10,000 random FANUC targets (seed 1) on which every attempt of the numerical solver was given up by the
    # stall rule, the best 6e-8 m and 1e-6 m away (2026-12-18): the best point is continued without the rule once
    # more, and both are solved; the answers verified here with fk.
    r = robot("fanuc.yaml")
    T = random_targets(r, 1, 10000)[[8252, 9668]]
    for t in T:
        res = ik(r, t, method="numerical")
        assert isinstance(res, IKResult)
        assert res.success and res.restarts_used == 100
        err = fk(r, res.q) - t
        assert np.abs(err[:3, 3]).max() <= 1e-9
        assert np.abs(rotation_log(fk(r, res.q)[:3, :3] @ t[:3, :3].T)).max() <= 1e-9
        assert r.within_limits(res.q)


# The Puma 560 with robotics-toolbox-python's own limits (models/DH/Puma560.py: standard DH, the published Puma 560
# table; q2 ±110°, q3 ±135°, q4 and q6 ±266°), which include the folded elbow.
TOOLBOX_PUMA = """
name: toolbox Puma 560
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: q1, type: revolute, d: 0, a: 0, alpha: 90, qlim: [-160, 160]}
  - {name: q2, type: revolute, d: 0, a: 0.4318, alpha: 0, qlim: [-110, 110]}
  - {name: q3, type: revolute, d: 0.15005, a: 0.0203, alpha: -90, qlim: [-135, 135]}
  - {name: q4, type: revolute, d: 0.4318, a: 0, alpha: 90, qlim: [-266, 266]}
  - {name: q5, type: revolute, d: 0, a: 0, alpha: -90, qlim: [-100, 100]}
  - {name: q6, type: revolute, d: 0, a: 0, alpha: 0, qlim: [-266, 266]}
"""


def test_targets_at_the_folded_elbow_are_solved_numerically() -> None:
    # Seven of 10,000 random targets of the toolbox's Puma (seed 1, q uniform in its limits; q to 1e-9°) that the
    # numerical solver missed before 2026-12-18 (ending 2e-9 to 2e-5 m away after 100 restarts): q3 within 2° of the
    # fold at ≈ 92.7°, where the wrist centre passes ~0.5 mm from joint 2's axis and an attempt crawls along q2. The
    # near miss's continuation (geodesic acceleration, a lower damping floor, then from a second end point) solves
    # them; the answers verified here with fk and the limits.
    r = robot_from_yaml(TOOLBOX_PUMA)
    q_deg = np.array(
        [
            [78.693074461, -101.382025976, 92.626772176, 117.698003623, -91.337840734, 104.742575425],
            [-158.584118473, 98.507656915, 92.660705235, -225.074965402, -67.184483175, 47.300063526],
            [-81.477111735, 96.52679538, 92.632762885, 76.747416213, 61.279563903, -9.088616533],
            [-9.769955015, -50.712231236, 93.631705444, -197.672080484, -6.152580828, 36.978179104],
            [-83.20753869, 82.721114739, 92.638824718, -161.04296478, 57.852161992, 46.240427944],
            [-12.338270231, 9.380032653, 92.652337195, -163.144898508, -17.475038341, 159.437318938],
            [11.008853779, 13.759979961, 90.800875992, -206.137195843, 22.083443695, -194.000965053],
        ]
    )
    for t in fk(r, np.radians(q_deg)):
        res = ik(r, t, method="numerical")
        assert isinstance(res, IKResult)
        assert res.success
        T = fk(r, res.q)
        assert np.abs(T[:3, 3] - t[:3, 3]).max() <= 1e-9
        assert np.abs(rotation_log(T[:3, :3] @ t[:3, :3].T)).max() <= 1e-9
        assert r.within_limits(res.q)
