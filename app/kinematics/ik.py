"""Inverse kinematics: damped least squares (Levenberg–Marquardt) on the world-frame pose error, honest about failure.

The error of a configuration q towards a target T_t is the 6-vector e = [p_t − p(q); log(R_t · R(q)ᵀ)] (metres, then
an axis-angle vector in radians, both in world axes), weighted by the six mask weights (world x y z rx ry rz). Each
iteration solves (JᵀWJ + λI) Δq = JᵀWe with the world Jacobian J and adapts λ: smaller after a step that lowered the
cost, larger after one that did not (Levenberg 1944, Marquardt 1963; Nocedal & Wright, Numerical Optimization, 2nd ed.,
sec. 10.3), so the finish is close to Gauss–Newton and quadratic. Joint limits act during the iteration: a coordinate
at a limit whose step points outwards is held and the step solved again, every step is projected into the limits
(revolute joints whose range covers a full turn wrap by 2π, prismatic joints never wrap, continuous joints are free).
On an arm that is not redundant for the mask (no more coordinates than kept rows: isolated solutions), a cold solve's
first attempt, the table's restarts and every second random restart run free of the clamped revolute joints' limits,
and a solution they reach counts when turning its joints by multiples of 2π puts it inside the limits: an attempt held
at the limits stalls at them on a target whose solution lies near several (_ik_kernels._frees_limits).
A cold solve starts from the entry of a fixed per-robot table of starts (home and 31 configurations drawn once from the
middle 70% of each limited joint's range and from a whole turn of a joint that turns fully, _start_table) whose pose
is nearest the target; a start that stalls is followed
by restarts from 8 of the table's entries (near the target's pose and far from the starts tried), then by random
ones inside the limits from a seeded generator (splitmix64 in the kernel, so a batch needs no per-target numpy
state; the same seed gives the same result). A warm solve starts from q0 and restarts the same way.

Success is claimed only after verification: fk is recomputed at the returned q, and the position error (norm of the
masked x y z components) and the rotation error (norm of the masked rx ry rz components) are both <= tol, with every
joint inside its inclusive limits. Revolute results are moved by multiples of 2π to the representative nearest q0
(when the limits allow) so that warm-started paths stay continuous.

The whole solve (iterations, restarts, verification) runs in one compiled call (_ik_kernels.py); a batch runs its
targets on numba's thread count with a dynamic schedule (_threads.run_chunks), each exactly as the single solver
would, and a warm-started path (trajectory.cartesian_path) runs its samples in one compiled call too (_solve_path).

A note on masked rotations: the rz row of the error is the z component of log(R_t · Rᵀ). For the arms that need a
partial mask (SCARA, the Cartesian 4-axis) the tool's z axis stays parallel to world z, so on reachable targets
that component is exactly the yaw difference; on a target whose z axis the arm cannot reach it is a best effort.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _ik_closed_kernels, _ik_kernels, ik_analytic
from ._jit import kernel_array
from ._threads import run_chunks
from .chain import Array, Robot
from .fk import fk, packed
from .ik_analytic import IKSolutions, Solution, SolutionRows
from .ik_geometry import reach_bound
from .jacobian import jacobian_and_pose
from .mask import sampling_range
from .transforms import rotation_log

DEFAULT_MAX_ITER = 100  # iterations per attempt
DEFAULT_RESTARTS = 100  # restarts after the first attempt (start-table entries, then random starts)


@dataclass(frozen=True, eq=False)  # eq on numpy fields is ambiguous: compare the fields
class IKResult:
    """One IK solve.

    q: (n,) the solution, or the best configuration found when success is False [rad | m].
    success: the verified residual is within tol and every joint within its limits.
    position_error [m], rotation_error [rad]: the verified residual at q over the masked rows.
    iterations: LM iterations over all attempts (0 when q0 already met the target or the closed form answered).
    restarts_used: restarts (start-table entries, then random starts). reason: a short sentence when success is False,
    '' otherwise.
    config: the configuration of q when the closed form answered ('righty, elbow up, no flip'; see ik_geometry.Config),
    '' where the geometry has none or the numerical solver answered (method='numerical', a batch row: naming q costs
    ~0.1 ms, more than the solve; configuration(robot, q) gives it). method: 'closed form' or 'numerical'.
    """

    q: Array
    success: bool
    position_error: float
    rotation_error: float
    iterations: int
    restarts_used: int
    reason: str = ""
    config: str = ""
    method: str = "numerical"


_new = object.__new__


def _solved(
    q: Array, pe: float, re: float, iters: int, used: int, config: str = "", method: str = "numerical"
) -> IKResult:
    """A successful IKResult without the dataclass __init__: its nine frozen-field sets cost more than a warm solve's
    whole compiled work (~2.7 µs against ~1 µs, measured 2026-12-17); the fields are IKResult's, the same values."""
    r = _new(IKResult)
    r.__dict__.update(
        q=q,
        success=True,
        position_error=pe,
        rotation_error=re,
        iterations=iters,
        restarts_used=used,
        reason="",
        config=config,
        method=method,
    )
    return r


@dataclass(frozen=True, eq=False)
class BatchIKResult:
    """N IK solves (ik on a (N, 4, 4) target): per-target arrays, row i equal to ik on target i alone.

    q (N, n) [rad | m], success (N,) bool, position_error (N,) [m], rotation_error (N,) [rad], iterations (N,) int,
    restarts_used (N,) int, reasons: N strings ('' where solved). result[i] gives target i as an IKResult.
    """

    q: Array
    success: NDArray[np.bool_]
    position_error: Array
    rotation_error: Array
    iterations: NDArray[np.int64]
    restarts_used: NDArray[np.int64]
    reasons: tuple[str, ...]

    def __len__(self) -> int:
        return int(self.q.shape[0])

    def __getitem__(self, i: int) -> IKResult:
        return IKResult(
            q=self.q[i].copy(),
            success=bool(self.success[i]),
            position_error=float(self.position_error[i]),
            rotation_error=float(self.rotation_error[i]),
            iterations=int(self.iterations[i]),
            restarts_used=int(self.restarts_used[i]),
            reason=self.reasons[i],
        )

    @property
    def success_rate(self) -> float:
        """Fraction of targets solved."""
        return float(np.mean(self.success)) if len(self) else 1.0


# --- per-robot constants ----------------------------------------------------------------------------------------
@lru_cache(maxsize=256)
def _limits(robot: Robot) -> tuple[Array, Array]:
    """(L (n, 4) for the kernels, the cold start q (n,)): see _ik_kernels for L's layout."""
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    rev = np.asarray(robot.is_revolute)
    cont = np.array([j.continuous for j in robot.active_joints], dtype=bool) | ~(np.isfinite(lo) & np.isfinite(hi))
    mode = np.where(cont, 2.0, np.where(rev & (hi - lo >= 2 * math.pi), 1.0, 0.0))
    L = np.ascontiguousarray(np.column_stack([lo, hi, mode, rev.astype(np.float64)]))
    # Cold start: home, moved into the limits (a home outside them would only waste the first attempt).
    home = np.asarray(robot.home, dtype=np.float64)
    start = np.clip(home, np.where(np.isfinite(lo), lo, home), np.where(np.isfinite(hi), hi, home))
    return L, start


def _weights(robot: Robot, mask: ArrayLike | None) -> Array:
    w = np.asarray(robot.task_mask if mask is None else mask, dtype=np.float64)
    if w.shape != (6,) or not np.all(np.isfinite(w)) or np.any(w < 0) or not np.any(w > 0):
        raise ValueError(f"{robot.name}: mask must be six non-negative weights (x y z rx ry rz), not all 0; got {w}")
    return w


class _Plan(NamedTuple):
    """What every solve of one robot with one mask and one set of settings passes to the kernels, built and validated
    once (a warm solve is a few µs of compiled work, so per-call validation and packing would dominate it)."""

    n: int
    P: Array
    path: NDArray[np.int64]
    BT: Array
    L: Array
    cold: Array  # the cold start q (n,)
    w: Array  # the mask weights (6,)
    S: Array  # the kernels' parameters with the start table (see _ik_kernels); never written by them
    S_cold: Array  # S for a cold solve (the first attempt from the table entry nearest the target)
    S_polish: Array  # S without restarts: a polish from a closed-form root
    G: Array  # P, path, BT, L and S packed for _ik_kernels.solve (_pack_single)
    G_cold: Array  # the same with S_cold
    G_measure: Array  # the same with S without iterations: the verified residual at the start
    closed: bool  # the robot has a closed form for this mask (ik_analytic.applies)
    F: Array  # the closed form's constants for _ik_closed_kernels (ik_analytic.kernel_pack; empty when not closed)
    Ix: NDArray[np.int64]
    rows: int  # the rows _ik_closed_kernels.closed_form needs for every solution
    every: int  # ik_analytic.allowed(robot, None): every configuration
    labels: tuple[str, ...]  # ik_analytic.labels(robot): the label of each configuration code
    no_rows: SolutionRows  # an empty one: ik_solutions' outside_limits when no root breaks a limit (most targets)


def _mask_key(robot: Robot, mask: ArrayLike | None) -> tuple[float, ...] | None:
    """A hashable stand-in for the mask (None: the robot's own); a mask of the wrong shape is reported here."""
    if mask is None:
        return None
    w = np.asarray(mask, dtype=np.float64)
    if w.shape != (6,):
        _weights(robot, w)  # raises the mask error
    return tuple(w.tolist())


@lru_cache(maxsize=1024)
def _plan_cached(
    robot: Robot, mask_key: tuple[float, ...] | None, tol: float, max_iter: int, restarts: int, seed: int
) -> _Plan:
    return _make_plan(robot, mask_key, tol, max_iter, restarts, seed)


def _make_plan(
    robot: Robot, mask_key: tuple[float, ...] | None, tol: float, max_iter: int, restarts: int, seed: int
) -> _Plan:
    w = _weights(robot, mask_key)
    if not tol > 0:
        raise ValueError(f"tol must be > 0, got {tol}")
    if max_iter < 0 or restarts < 0:
        raise ValueError(f"max_iter and restarts must be >= 0, got {max_iter}, {restarts}")
    head = np.empty(_ik_kernels.NS + 6)
    # the seed enters splitmix64 as its 64-bit state; keep it a non-negative integer below 2^53 (exact in float64)
    head[0:4] = (tol, max_iter, restarts, int(seed) % (1 << 53))
    head[4:10] = w
    L, cold = _limits(robot)
    P, path, BT = packed(robot)
    table = _start_table(robot)
    S = np.concatenate([head, [len(table) // (robot.n + 12), 0.0], table])
    S_cold = S.copy()
    S_cold[_ik_kernels.NS + 7] = 1.0
    S_polish = head.copy()  # no restarts: no table
    S_polish[2] = 0.0
    S_measure = S_polish.copy()
    S_measure[1] = 0.0
    G, G_cold, G_measure = (_pack_single(P, path, BT, L, x) for x in (S, S_cold, S_measure))
    closed = ik_analytic.applies(robot, w)
    none = (np.empty(0), np.empty(0, np.int64), 0)
    F, Ix, rows = ik_analytic.kernel_pack(robot, head, S_polish, L) if closed else none
    every, labels = ik_analytic.allowed(robot, None), ik_analytic.labels(robot)
    no_rows = SolutionRows(np.empty((0, robot.n + 7)), 0, 0, robot.n, labels, robot)
    closed_form = (closed, F, Ix, rows, every, labels, no_rows)
    return _Plan(robot.n, P, path, BT, L, cold, w, S, S_cold, S_polish, G, G_cold, G_measure, *closed_form)


def _pack_single(P: Array, path: NDArray[np.int64], BT: Array, L: Array, S: Array) -> Array:
    """G for _ik_kernels.solve, flat float64: n, nj, k, len(S), then path (k, as floats), P (nj × 28), BT (2 × 4 × 4),
    L (n × 4), S, each row-major (one array argument: numba's dispatch costs ~0.4 µs per array)."""
    head = np.array([L.shape[0], P.shape[0], path.shape[0], S.shape[0]], dtype=np.float64)
    return np.concatenate([head, path.astype(np.float64), P.ravel(), BT.ravel(), L.ravel(), S])


START_TABLE = 32  # entries of a robot's start table (home and 31 drawn ones)
_TABLE_PART = 0.7  # the fraction of a clamped joint's range the table draws from, about its middle


@lru_cache(maxsize=256)
def _start_table(robot: Robot) -> Array:
    """The robot's start table for the kernels, flat (K·(n + 12),): K starts [rad | m] (home moved into the limits,
    then START_TABLE − 1 configurations drawn with a fixed seed), then their tool poses (the top 3 × 4 of fk each).

    A joint the limits clamp is drawn from the middle 70% of its range: a start far from the limits stalls less often
    than a uniform random one (measured: 64% of LM attempts succeed from middle-half starts on the Stanford arm against
    46% from uniform ones), but a target near a limit (the Puma's q2, q3 near theirs: 70% of its hardest 1% of targets)
    then had no entry near it and waited for the random restarts. Measured 2026-12-18 (ik_batch, 10,000 targets, seeds
    0 / 1, LM-iteration p99): the middle half gave the Puma 132 / 160, Stanford 61 / 67, Panda 124 / 119; the middle
    70% 110 / 116, 53 / 54, 110 / 114 (the mean within ±1 iteration, all solved; the table drawn with seeds 1 and 2
    instead: 103-128 against 129-155, 48-58 against 59-79, 91-107 against 100-119). 80% or more: worse means (the
    uniform range: Stanford 82 / 85). 48 entries helped the Panda more (93 / 89) but each restart's ordering costs more
    (UR5 p99 time +15%, its iterations unchanged). UR5 and FANUC (every joint turns fully) have the same table.
    A revolute joint whose range covers a full turn (the solver wraps it, limit mode 1) or that is
    continuous has no limit to stay away from: it is drawn from one whole turn about its range's middle (±π for a
    continuous one), which the middle half of a ±180° range would cut to ±90°, half the arm's poses. Measured
    2026-12-18 (3,000 targets, cold numerical solves, LM-iteration p95 / p99): the toolbox's UR5 (±180° on every
    joint) 44 / 99 with the middle half, 34 / 70 with the whole turn (robots/ur5.yaml's ±360°: 34 / 66 either way),
    its Sawyer 35 / 83 -> 30 / 59, robots/fanuc.yaml 26 / 61 -> 24 / 39; Stanford and Panda (no such joint) unchanged.
    The entry whose pose is nearest a target is a better first start than home alone."""
    L, home = _limits(robot)
    lim = sampling_range(robot.qlim)
    mid = lim.mean(axis=1)
    # the fraction of the range drawn from: _TABLE_PART, or one turn of a joint that turns fully (its range >= 2π)
    part = np.where(L[:, 2] == 0.0, _TABLE_PART, 2 * math.pi / (lim[:, 1] - lim[:, 0]))
    rng = np.random.default_rng(0)
    Q = mid + part * (rng.uniform(lim[:, 0], lim[:, 1], size=(START_TABLE, robot.n)) - mid)
    Q[0] = home
    T = fk(robot, Q)
    return np.concatenate([Q.ravel(), T[:, :3, :].ravel()])


@lru_cache(maxsize=256)
def _default_plan(robot: Robot) -> _Plan:
    """ik_solutions' plan at its default settings, cached by the robot alone: ~0.4 µs a call less than _plan's six-key
    lookup (measured 2026-12-17), a few percent of the whole closed-form call."""
    return _plan(robot, None, 1e-9, DEFAULT_MAX_ITER, 0, 0)


def _plan(robot: Robot, mask: ArrayLike | None, tol: float, max_iter: int, restarts: int, seed: int) -> _Plan:
    """The validated, packed parameters of a solve (cached per robot, mask and settings)."""
    key = _mask_key(robot, mask)
    try:
        return _plan_cached(robot, key, tol, max_iter, restarts, seed)
    except TypeError:  # an unhashable setting (a 0-d array as tol, say): build it without the cache
        return _make_plan(robot, key, tol, max_iter, restarts, seed)


def _as_target(T_target: ArrayLike) -> Array:
    T = np.ascontiguousarray(T_target, dtype=np.float64)
    if T.shape[-2:] != (4, 4) or T.ndim not in (2, 3):
        raise ValueError(f"T_target must have shape (4, 4) or (N, 4, 4), got {T.shape}")
    if not np.all(np.isfinite(T)):
        raise ValueError("T_target has non-finite entries")
    return T


# --- the solver ----------------------------------------------------------------------------------------------------
def ik(
    robot: Robot,
    T_target: ArrayLike,
    q0: ArrayLike | None = None,
    mask: ArrayLike | None = None,
    tol: float = 1e-9,
    max_iter: int = DEFAULT_MAX_ITER,
    restarts: int = DEFAULT_RESTARTS,
    seed: int = 0,
    config: str | None = None,
    method: str = "auto",
) -> IKResult | BatchIKResult:
    """Joint values reaching the tool pose T_target.

    On a closed-form geometry (ik_geometry: spherical-wrist 6R, planar / SCARA, Cartesian) with a mask that asks for
    the rows it determines, the answer is the closed-form solution nearest q0 (or of the given config), polished and
    verified by the numerical kernel; elsewhere Levenberg–Marquardt with restarts (module docstring).

    T_target: (4, 4) world pose of the tool [m] -> IKResult; (N, 4, 4) -> BatchIKResult (see ik_batch).
    q0: (n,) start and reference [rad | m]: a warm start, and revolute results are returned nearest to it modulo 2π.
        None is a cold start (from the start-table entry nearest the target, module docstring), results nearest home.
    mask: six weights (world x y z rx ry rz); default robot.task_mask (the file's ik_mask or the derived rows).
    tol: bound on both the position error [m] and the rotation error [rad] of the verified result.
    max_iter: LM iterations per attempt; restarts: restarts after a failed first attempt (the start table, then random
    starts inside the limits);
    seed: the restarts' generator seed (the same inputs give the same result).
    config: a configuration label to ask for ('righty, elbow up, no flip'; IKResult.config, ik_solutions' labels);
        needs a closed-form geometry.
    method: 'auto' (the closed form where there is one), 'numerical' (Levenberg–Marquardt only; what a batch does).
    Failures say why: 'beyond reach' only when a bound proves it (the closed form has no real solution, or the
    target lies beyond the arm's total length), 'every solution breaks a joint limit (...)', else 'not found after
    N restarts'.
    """
    # The single solve is the drag / jog / path hot path: a warm solve is ~2 µs of compiled work, so the Python here
    # is kept to a few cheap checks (settings come validated from a cache; finiteness is checked in the kernel), and
    # arrays that are already the kernels' one type are not copied (kernel_array).
    T = kernel_array(T_target)
    if T.shape != (4, 4):
        if T.ndim == 3 and T.shape[1:] == (4, 4):
            return ik_batch(robot, T, q0, mask, tol, max_iter, restarts, seed)
        _as_target(T)  # raises the shape error
    if method != "auto" and method != "numerical":
        raise ValueError(f"method must be 'auto' or 'numerical', got {method!r}")
    p = _plan(robot, mask, tol, max_iter, restarts, seed)
    n = p.n
    qa = p.cold if q0 is None else kernel_array(q0)
    if qa.shape != (n,):
        raise ValueError(f"{robot.name}: q0 must be {n} finite joint values, got {qa!r}")
    bad = 0
    if config is not None or (p.closed and method == "auto"):
        if not p.closed:
            raise ValueError(f"{robot.name}: config= needs a closed-form geometry and the mask it solves")
        row = np.empty((1, n + 7))
        mode = _ik_closed_kernels.NEAREST if q0 is None else _ik_closed_kernels.NEAREST_WARM
        allowed = p.every if config is None else ik_analytic.allowed(robot, config)
        bad = _ik_closed_kernels.closed_form(p.F, p.Ix, allowed, T, qa, mode, row)[0]
        if bad == 0:
            v = row[0, n:].tolist()  # position error, rotation error, iterations, restarts, success, code
            label = p.labels[int(v[_ik_kernels.NI])]
            return _solved(row[0, :n], v[0], v[1], int(v[2]), 0, label, "closed form")
        if bad == _ik_closed_kernels.NOT_FOUND:
            bad = 0
            closed = _closed_failure(robot, T, qa, p, config)
            if closed is not None:
                return closed
    out = np.empty(n + _ik_kernels.NI)
    if not bad:
        bad = _ik_kernels.solve(p.G_cold if q0 is None else p.G, T, qa, out)
    if bad:
        if bad == _ik_kernels.BAD_TARGET:
            raise ValueError("T_target has non-finite entries")
        raise ValueError(f"{robot.name}: q0 must be {n} finite joint values, got {qa!r}")
    return _result(robot, T, out, p.w, tol)


def ik_batch(
    robot: Robot,
    T_target: ArrayLike,
    q0: ArrayLike | None = None,
    mask: ArrayLike | None = None,
    tol: float = 1e-9,
    max_iter: int = DEFAULT_MAX_ITER,
    restarts: int = DEFAULT_RESTARTS,
    seed: int = 0,
) -> BatchIKResult:
    """ik over N targets in parallel: T_target (N, 4, 4) [m]; q0 None, (n,) shared or (N, n) per target [rad | m].

    Row i of the result equals ik(robot, T_target[i], q0[i], ..., method='numerical') exactly (same algorithm, same
    seed per target) wherever that solves it: a batch is the numerical solver's throughput path, on every geometry.
    On a closed-form geometry a row the numerical solver fails is ik(..., method='auto')'s answer instead (the closed
    form nearest q0, or the closed form's reason), so a batch never fails a target a single call solves: on 10,000
    random reachable targets (2026-12-18, seed 1) the numerical solver alone left 2 on the FANUC and 1 on the Puma,
    all three solved by the closed form.
    """
    T = _as_target(T_target)
    if T.ndim == 2:
        T = T[None]
    N = T.shape[0]
    p = _plan(robot, mask, tol, max_iter, restarts, seed)
    n = p.n
    if q0 is None:
        Q = np.broadcast_to(p.cold, (N, n))
    else:
        Q = np.asarray(q0, dtype=np.float64)
        if Q.shape not in ((n,), (N, n)) or not np.all(np.isfinite(Q)):
            raise ValueError(f"{robot.name}: q0 must have shape ({n},) or ({N}, {n}), finite, got {Q.shape}")
        Q = np.broadcast_to(Q, (N, n))
    starts = np.ascontiguousarray(np.concatenate([Q, Q], axis=1))
    out = np.empty((N, n + _ik_kernels.NI))
    _run_batch(p, T, starts, out, p.S_cold if q0 is None else p.S)
    success = out[:, n + 4] > 0.5
    q = np.ascontiguousarray(out[:, :n])
    reasons = [""] * N
    for i in np.flatnonzero(~success):
        if p.closed:  # the single call's answer, its reason too where the closed form fails as well
            one = ik(robot, T[i], None if q0 is None else Q[i], mask, tol, max_iter, restarts, seed)
            if not isinstance(one, IKResult):  # a (4, 4) target gives one IKResult
                raise TypeError(type(one))
            q[i] = one.q
            out[i, n : n + 4] = one.position_error, one.rotation_error, one.iterations, one.restarts_used
            success[i] = one.success
            reasons[i] = one.reason
            continue
        reasons[i] = _reason(
            robot, q[i], T[i], p.w, tol, out[i, n], out[i, n + 1], int(out[i, n + 2]), int(out[i, n + 3])
        )
    return BatchIKResult(
        q=q,
        success=success,
        position_error=out[:, n].copy(),
        rotation_error=out[:, n + 1].copy(),
        iterations=out[:, n + 2].astype(np.int64),
        restarts_used=out[:, n + 3].astype(np.int64),
        reasons=tuple(reasons),
    )


_MIN_PER_THREAD = 32  # targets: below this many a thread, starting one is not worth it


def _run_batch(p: _Plan, T: Array, starts: Array, out: Array, S: Array) -> None:
    """out[i] <- the solve of target T[i] from starts[i] with parameters S (p.S or p.S_cold; see
    _ik_kernels.solve_range), on numba's thread count with a dynamic schedule (_threads.run_chunks)."""
    args = (p.P, p.path, p.BT, p.L, T, S, starts, out)
    run_chunks(lambda lo, hi: _ik_kernels.solve_range(*args, lo, hi), T.shape[0], _MIN_PER_THREAD, "pendant-ik-batch")


def _solve_path(
    robot: Robot, T: Array, q_prev: Array, mask: ArrayLike | None, tol: float, limit: Array, k0: int, out: Array
) -> int:
    """Samples k0, k0 + 1, … of a path T (M, 4, 4) solved warm-started in one compiled call (cartesian_path's fast
    path), each exactly as ik(robot, T[k], q0=previous answer, mask=mask, tol=tol, restarts=0) would: out (M, n)
    receives the answers and q_prev (n,) ends as the last accepted one. Returns the first sample not solved, or whose
    answer moves a joint by more than limit (n,) from the previous sample (k > 0), or M."""
    p = _plan(robot, mask, tol, DEFAULT_MAX_ITER, 0, 0)
    info = np.empty((T.shape[0], _ik_kernels.NI))
    return int(_ik_kernels.solve_path(p.P, p.path, p.BT, p.L, T, p.S, q_prev, limit, k0, out, info))


def _result(robot: Robot, T: Array, out: Array, w: Array, tol: float) -> IKResult:
    n = out.shape[0] - _ik_kernels.NI
    pe, re, iters, used, ok = out[n:].tolist()
    q = out[:n]  # out is this call's own buffer: no copy needed
    if ok > 0.5:
        return _solved(q, pe, re, int(iters), int(used))
    why = _reason(robot, q, T, w, tol, pe, re, int(iters), int(used))
    return IKResult(q, False, pe, re, int(iters), int(used), why)


def _reason(robot: Robot, q: Array, T: Array, w: Array, tol: float, pe: float, re: float, iters: int, used: int) -> str:
    """Why a numerical solve failed, in one sentence: 'beyond reach' when the reach bound proves it, else the
    distance left and the joints held at a limit."""
    bound = reach_bound(robot)
    if bound is not None:
        o, radius = bound
        d = float(np.linalg.norm((T[:3, 3] - o)[w[:3] > 0]))
        if d > radius * (1.0 + 1e-9) + tol:
            return (
                f"beyond reach: the target is {d:.4g} m from the first joint, "
                f"farther than the arm's whole length {radius:.4g} m"
            )
    if not robot.within_limits(q):
        return "no configuration inside the joint limits was found"
    far = []
    if pe > tol:
        far.append(f"{pe:.3g} m")
    if re > tol:
        far.append(f"{re:.3g} rad ({math.degrees(re):.3g}°)")
    if max(pe, re) < 1e-6:
        msg = f"did not converge to tol={tol:g} in {iters} iterations: residual {' and '.join(far)}"
    else:
        msg = f"not found after {used} restarts ({iters} iterations): the nearest pose found is {' and '.join(far)}"
        msg += " away"
    held = _joints_held(robot, q, T, w)
    if held:
        names = ", ".join(held)
        msg += f" (joint {names} at its limit)" if len(held) == 1 else f" (joints {names} at their limits)"
    return msg


def _joints_held(robot: Robot, q: Array, T: Array, w: Array) -> list[str]:
    """Names of the joints sitting at a limit that the error would pull beyond it."""
    J, T_q = jacobian_and_pose(robot, q)
    e = np.concatenate([T[:3, 3] - T_q[:3, 3], rotation_log(T[:3, :3] @ T_q[:3, :3].T)])
    g = J.T @ (w * e)
    L, _ = _limits(robot)
    names = robot.joint_names
    held = []
    for j in range(robot.n):
        if L[j, 2] != 0.0:
            continue
        at_lo = q[j] <= L[j, 0] and g[j] < 0
        at_hi = q[j] >= L[j, 1] and g[j] > 0
        if at_lo or at_hi:
            held.append(names[j] or f"q{j + 1}")
    return held


# --- closed form ---------------------------------------------------------------------------------------------------
def _closed_failure(robot: Robot, T: Array, ref: Array, p: _Plan, config: str | None) -> IKResult | None:
    """Why no closed-form root near ref (of the given config) verified (_ik_closed_kernels.closed_form said so): a
    proven failure, or None to let the numerical solver try (a singular pose left a joint free, or rounding)."""
    rows, flags = ik_analytic.roots(robot, T, ref, p.w)
    n = p.n
    tol = float(p.S[0])
    Q = np.empty((len(rows), n))
    ok = np.empty(len(rows), dtype=np.bool_)
    ik_analytic.K.nearest_inside(rows, p.L, np.array(ref, dtype=np.float64), Q, ok)  # writable: one signature
    codes = rows[:, n + 2]
    pick = ok & ((ik_analytic.allowed(robot, config) >> codes.astype(np.int64)) & 1 == 1)
    inside = list(Q[pick][np.argsort(np.linalg.norm(Q[pick] - ref, axis=1), kind="stable")])
    outside = [rows[i, :n] for i in range(len(rows)) if not ok[i] and rows[i, n] <= tol and rows[i, n + 1] <= tol]
    free = flags & (ik_analytic.K.FLAG_SHOULDER | ik_analytic.K.FLAG_WRIST | ik_analytic.K.FLAG_NEAR)
    q_best = inside[0] if inside else (outside[0] if outside else ref)
    if config is not None and len(rows) and not inside:
        found = sorted({ik_analytic.code_label(robot, c) for c in codes})
        return _fail(robot, T, q_best, p, f"no solution in configuration {config!r} (found: {', '.join(found)})")
    if outside and not inside and not free:
        why = ik_analytic.limit_reason(robot, outside[0])
        return _fail(robot, T, q_best, p, f"every solution breaks a joint limit ({why})")
    if not len(rows) and flags & ik_analytic.K.FLAG_BEYOND and not free:
        return _fail(robot, T, q_best, p, "beyond reach: the closed form has no real solution for this target")
    return None


def _fail(robot: Robot, T: Array, q: Array, p: _Plan, reason: str) -> IKResult:
    """A failed closed-form result at q (moved into the limits), with its verified residual."""
    qq = np.clip(q, np.where(np.isfinite(p.L[:, 0]), p.L[:, 0], q), np.where(np.isfinite(p.L[:, 1]), p.L[:, 1], q))
    out = np.empty(p.n + _ik_kernels.NI)
    _ik_kernels.solve(p.G_measure, T, np.ascontiguousarray(qq), out)
    label = ik_analytic.label(robot, qq) if robot.within_limits(qq) else ""
    return IKResult(qq, False, out[p.n], out[p.n + 1], 0, 0, reason, config=label, method="closed form")


# --- every solution ------------------------------------------------------------------------------------------------
def ik_solutions(
    robot: Robot,
    T_target: ArrayLike,
    q_current: ArrayLike | None = None,
    mask: ArrayLike | None = None,
    tol: float = 1e-9,
    max_solutions: int | None = None,
    starts: int = 64,
    max_iter: int = DEFAULT_MAX_ITER,
    seed: int = 0,
) -> IKSolutions:
    """Every distinct solution of T_target (4, 4) [m], nearest q_current first (see ik_analytic.IKSolutions).

    On a closed-form geometry (ik_geometry) the list is complete: every root of the closed form, verified by fk at
    tol (polished by the numerical solver where rounding left it above), each revolute joint at every value modulo
    2π its limits allow (a ±360° joint gives two), labelled with its configuration; roots that break a limit are
    listed apart in .outside_limits with the joint named. Elsewhere the numerical solver runs from `starts` seeded
    starts and the distinct verified answers are a sample (a redundant arm has infinitely many).
    q_current: (n,) [rad | m] the reference (None: home); solutions are ordered by |q − q_current| (the 2-norm of
    the SI values) and, in the numerical case, revolute values are returned nearest it modulo 2π.
    max_solutions: keep at most this many (None: all). Solutions equal within 1e-7 on every joint count once.
    """
    # Finiteness is checked by the closed-form kernel (numpy's reductions would cost more than its whole solve).
    T = kernel_array(T_target)
    if T.shape != (4, 4):
        _as_target(T)  # raises the shape error
        raise ValueError("ik_solutions takes one (4, 4) target")
    defaults = mask is None and tol == 1e-9 and max_iter == DEFAULT_MAX_ITER and seed == 0
    p = _default_plan(robot) if defaults else _plan(robot, mask, tol, max_iter, 0, seed)
    n = p.n
    ref = p.cold if q_current is None else kernel_array(q_current)
    if ref.shape != (n,):
        raise _bad_ref(robot, ref)
    cap = max_solutions if max_solutions is not None else 1 << 30
    if p.closed:
        return _all_closed_form(robot, T, ref, p, cap)
    _as_target(T)
    if not np.all(np.isfinite(ref)):
        raise _bad_ref(robot, ref)
    return _sampled(robot, T, ref, p, starts, seed, cap)


def _bad_ref(robot: Robot, ref: Array) -> ValueError:
    return ValueError(f"{robot.name}: q_current must be {robot.n} finite joint values, got {ref!r}")


def _all_closed_form(robot: Robot, T: Array, ref: Array, p: _Plan, cap: int) -> IKSolutions:
    """Every solution from one compiled call (_ik_closed_kernels.closed_form, mode ALL): here only named and wrapped."""
    n = p.n
    out = np.empty((p.rows, n + 7))
    # p.every is not read in this mode; it is the same type as ik passes
    k_in, k_out, flags = _ik_closed_kernels.closed_form(p.F, p.Ix, p.every, T, ref, _ik_closed_kernels.ALL, out)
    if k_in < 0:
        raise ValueError("T_target has non-finite entries") if k_in == -_ik_kernels.BAD_TARGET else _bad_ref(robot, ref)
    # the Python objects here cost about a third of the call (docs/benchmarks.md): the rows are not sliced, an empty
    # outside_limits is the plan's
    inside = SolutionRows(out, 0, min(k_in, cap), n, p.labels)
    outside = SolutionRows(out, k_in, k_in + k_out, n, p.labels, robot) if k_out else p.no_rows
    if not flags:  # the usual target: nothing met, no warnings to look up
        return _closed_solutions(inside, outside, _USUAL)
    beyond = not k_in and not k_out and bool(flags & ik_analytic.K.FLAG_BEYOND)
    kinds, warnings = ik_analytic.flag_warnings(flags)
    rest = {"warnings": warnings, "method": "closed form", "beyond_reach": beyond, "singular": kinds}
    return _closed_solutions(inside, outside, rest)


_USUAL: dict[str, object] = {"warnings": (), "method": "closed form", "beyond_reach": False, "singular": ()}


def _closed_solutions(inside: SolutionRows, outside: SolutionRows, rest: dict[str, object]) -> IKSolutions:
    """A closed-form IKSolutions without the dataclass __init__ (as _solved does for IKResult): its six frozen-field
    sets cost ~1.2 µs more a call (measured 2026-12-17), a tenth of the Python around the kernel. rest: the fields
    other than the two sequences (warnings, method, beyond_reach, singular), set by one dict update (~0.15 µs less
    than four item sets, 2026-12-18)."""
    r = _new(IKSolutions)
    d = r.__dict__
    d.update(rest)
    d["solutions"] = inside
    d["outside_limits"] = outside
    return r


def _sampled(robot: Robot, T: Array, ref: Array, p: _Plan, starts: int, seed: int, cap: int) -> IKSolutions:
    """The numerical sample: `starts` seeded starts (the first from ref), distinct verified answers."""
    n, L = p.n, p.L
    rng = np.random.default_rng(seed)
    lo = np.where(L[:, 2] == 2.0, -math.pi, L[:, 0])
    hi = np.where(L[:, 2] == 2.0, math.pi, L[:, 1])
    k = max(int(starts), 1)
    Q = np.empty((k, 2 * n))
    Q[:, :n] = rng.uniform(lo, hi, size=(k, n))
    Q[0, :n] = ref
    Q[:, n:] = ref
    out = np.empty((k, n + _ik_kernels.NI))
    _run_batch(p, np.ascontiguousarray(np.repeat(T[None], k, axis=0)), Q, out, p.S)
    found = out[out[:, n + 4] > 0.5]
    order = np.argsort(np.linalg.norm(found[:, :n] - ref, axis=1), kind="stable")
    rows = [found[i] for i in order]
    keep = ik_analytic.distinct([r[:n] for r in rows], np.asarray(robot.is_revolute))
    sols = tuple(
        Solution(rows[i][:n].copy(), ik_analytic.label(robot, rows[i][:n]), float(rows[i][n]), float(rows[i][n + 1]))
        for i in keep[:cap]
    )
    return IKSolutions(sols)
