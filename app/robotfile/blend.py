"""Blended corners: a move with `blend: r` runs into the next one without stopping, its corner rounded within r.

The two moves overlap in time over a window of D seconds at the end of the first (A) and the start of the second (B),
and their displacements from the corner add up (velocity superposition):

    position  p(u) = p_A(T_A − D + u) + p_B(u) − c          u in [0, D], c the corner (A's end, B's start)
    rotation  R(u) = R_B(u) · R_cᵀ · R_A(T_A − D + u)

for two Cartesian moves (MoveL / MoveC; the blended poses are solved by IK at every sample, like the moves), and
q(u) = q_A(T_A − D + u) + q_B(u) − q_c in joint space when either move is a MoveJ. At u = 0 this is A, at u = D it is
B, and the velocity is v_A + v_B: A slowing down while B speeds up, so the tool never stops (unless B turns straight
back along A). D is the longest window (at most what A has left, and half of B when B blends on) over which the
blended tool position stays within r of the corner — found by bisection on the tool path, and checked again on the
samples (a window that the samples find too wide is halved). Outside the window the moves run as taught, so the path
leaves the taught corner by at most r. Each blended corner shortens the program by its D.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from app.kinematics import Robot, fk
from app.kinematics.chain import Array
from app.kinematics.transforms import homogeneous

from .motion import MAX_SAMPLES, Motion, PlanError, solve_path
from .program import Program

_GRID = 65  # tool positions per candidate window while bisecting
_BISECT = 40  # halvings of the window (2⁻⁴⁰ of a move's duration)
_TOL = 1e-9  # [m] slack of the radius check (IK residuals are ~1e-12)

Samples = tuple[Array, Array, Array, Array]  # t (k,), q, qd, qdd (k, n)


def blends(motions: list[Motion], i: int) -> bool:
    """True when move i runs into move i + 1 without stopping: a blend radius, no dwell, both moves move."""
    m = motions[i]
    return i + 1 < len(motions) and m.move.blend > 0 and m.move.dwell == 0 and m.T > 0 and motions[i + 1].T > 0


def blended_corners(motions: list[Motion]) -> bool:
    """True when at least one corner of the program is blended."""
    return any(blends(motions, i) for i in range(len(motions)))


def _local(a: float, b: float, rate: float) -> Array:
    """Sample times from a to b [s] at `rate` [Hz] (both ends included; one sample when a == b)."""
    if b - a <= 1e-12:
        return np.array([a])
    return np.linspace(a, b, max(2, math.ceil((b - a) * rate - 1e-9) + 1))


def _gradient(q: Array, t: Array) -> Array:
    return np.gradient(q, t, axis=0) if t.shape[0] >= 2 else np.zeros_like(q)


def _superposed_poses(A: Motion, B: Motion, tA: Array, tB: Array) -> Array:
    """The blended tool poses (k, 4, 4) of two Cartesian moves (module docstring)."""
    PA, PB = A.poses(tA), B.poses(tB)
    assert A.pose_to is not None
    c = A.pose_to
    p = PA[:, :3, 3] + PB[:, :3, 3] - c[:3, 3]
    R = PB[:, :3, :3] @ c[:3, :3].T @ PA[:, :3, :3]
    return homogeneous(R, p)


def _window_reach(robot: Robot, A: Motion, B: Motion, D: float) -> float:
    """The farthest [m] the blended tool gets from the corner over a window of D seconds (an upper bound when the
    blend mixes a MoveJ and a Cartesian move, whose joint values along the Cartesian one need IK)."""
    u = np.linspace(0.0, D, _GRID)
    tA, tB = A.T - D + u, u
    c = A.tcp(robot, np.array([A.T]))[0]
    if A.cartesian and B.cartesian:
        p = _superposed_poses(A, B, tA, tB)[:, :3, 3]
    elif not A.cartesian and not B.cartesian:
        p = fk(robot, A.joint(tA)[0] + B.joint(tB)[0] - B.q0)[:, :3, 3]
    else:  # |p − c| <= |p_A − c| + |p_B − c| holds for the tool positions; the samples are checked afterwards
        dA = np.linalg.norm(A.tcp(robot, tA) - c, axis=1).max()
        dB = np.linalg.norm(B.tcp(robot, tB) - c, axis=1).max()
        return float(dA + dB)
    return float(np.linalg.norm(p - c, axis=1).max())


def window(robot: Robot, A: Motion, B: Motion, d_in: float, b_blends_on: bool) -> float:
    """The blend window D [s] between A and B: the longest that keeps the tool within A's blend radius of the corner,
    at most A's time left after its own start window d_in [s] and at most B's duration (half of it when B blends
    on into the move after it)."""
    r = A.move.blend
    hi = min(A.T - d_in, B.T * (0.5 if b_blends_on else 1.0))
    if hi <= 0:
        return 0.0
    if _window_reach(robot, A, B, hi) <= r:
        return hi
    lo = 0.0
    for _ in range(_BISECT):
        mid = 0.5 * (lo + hi)
        if _window_reach(robot, A, B, mid) <= r:
            lo = mid
        else:
            hi = mid
    return lo


@dataclass(frozen=True, eq=False)
class SolvedPath:
    """A Cartesian move's joint values q (k, n) solved along its tool path at local times t (k,) [s], warm-started
    from q0 (n,): what plan's unblended pass found, reused when the blended pass asks for exactly the same."""

    t: Array
    q0: Array
    q: Array

    def matches(self, t: Array, q0: Array) -> bool:
        """True when solving at times t from q0 is the same computation, bit for bit (so it gives the same q)."""
        return self.t.tobytes() == t.tobytes() and self.q0.tobytes() == q0.tobytes()


class _TooWide(Exception):
    """The sampled blend left the radius (only possible for a MoveJ/Cartesian mix, whose window is a bound)."""


def _pure(
    robot: Robot,
    program: Program,
    m: Motion,
    t: Array,
    q_prev: Array,
    rest0: bool,
    rest1: bool,
    known: SolvedPath | None,
) -> Samples:
    """Samples of motion m alone at local times t (k,); rest0/rest1: it starts/ends at rest (qd = 0 there); known: the
    move's path solved already (used when it was solved at the same times from the same q_prev)."""
    if not m.cartesian:
        q, qd, qdd = m.joint(t)
        return t, q, qd, qdd
    if known is not None and known.matches(t, q_prev):
        q = known.q.copy()
    else:
        q = solve_path(robot, program, m, m.poses(t), q_prev, t, "")
    qd = _gradient(q, t)
    qdd = _gradient(qd, t)
    if rest0:
        qd[0] = 0.0
    if rest1:
        qd[-1] = 0.0
    return t, q, qd, qdd


def _blend(robot: Robot, program: Program, A: Motion, B: Motion, D: float, rate: float, q_prev: Array) -> Samples:
    """Samples of the blend window (u (k,) from 0 to D, q, qd, qdd) between A and B; q_prev: A's last sample."""
    u = _local(0.0, D, rate)
    if u.shape[0] < 2:
        u = np.array([0.0, D])
    tA, tB = A.T - D + u, u
    what = f" (blending into move {B.index + 1})"
    if A.cartesian and B.cartesian:
        q = solve_path(robot, program, A, _superposed_poses(A, B, tA, tB), q_prev, u, what)
        qd = _gradient(q, u)
        return u, q, qd, _gradient(qd, u)
    if A.cartesian:
        qA = solve_path(robot, program, A, A.poses(tA), q_prev, u, what)
        qdA = _gradient(qA, u)
        parts_a = (qA, qdA, _gradient(qdA, u))
    else:
        parts_a = A.joint(tA)
    if B.cartesian:
        qB = solve_path(robot, program, B, B.poses(tB), B.q0, u, what)
        qdB = _gradient(qB, u)
        parts_b = (qB, qdB, _gradient(qdB, u))
    else:
        parts_b = B.joint(tB)
    q = parts_a[0] + parts_b[0] - B.q0
    c = A.tcp(robot, np.array([A.T]))[0]
    if np.linalg.norm(fk(robot, q)[:, :3, 3] - c, axis=1).max() > A.move.blend + _TOL:
        raise _TooWide
    return u, q, parts_a[1] + parts_b[1], parts_a[2] + parts_b[2]


def blended_samples(
    robot: Robot,
    program: Program,
    motions: list[Motion],
    rate: float,
    steps: int | None,
    solved: dict[int, SolvedPath] | None = None,
) -> tuple[Array, Array, Array, Array, list[tuple[float, float, float]]]:
    """Sample a program whose corners blend: (t (M,) [s], q, qd, qdd (M, n), per move (t0, t1, t_end) [s]: when it
    starts, when its own motion ends, when its dwell ends). Consecutive moves overlap over their blend windows.

    motions: the program's moves from plan's unblended pass (so each starts where the previous one ended). rate [Hz],
    or steps: samples a move (each move is sampled at (steps − 1) / its duration). solved: that pass's IK paths by
    move index; a move sampled here at the same times from the same start reuses its path instead of solving it
    again. Raises PlanError."""
    solved = solved or {}
    n = robot.n
    t_parts: list[Array] = []
    q_parts: list[Array] = []
    qd_parts: list[Array] = []
    qdd_parts: list[Array] = []
    spans: list[tuple[float, float, float]] = []
    count = 0

    def add(t0: float, part: Samples) -> None:
        nonlocal count
        t, q, qd, qdd = part
        k0 = 0 if count == 0 else 1  # a part's first sample repeats where the previous one ended
        t_parts.append(t0 + t[k0:])
        q_parts.append(q[k0:])
        qd_parts.append(qd[k0:])
        qdd_parts.append(qdd[k0:])
        count += t.shape[0] - k0
        if count > MAX_SAMPLES:
            raise ValueError(f"the program has more than {MAX_SAMPLES} samples (lower the rate or shorten it)")

    def rate_of(m: Motion) -> float:
        return (steps - 1) / m.T if steps is not None and m.T > 0 else rate

    t_start, d_in = 0.0, 0.0
    q_prev = np.array(motions[0].q0)
    for i, m in enumerate(motions):
        if m.T > 0:
            d_out = window(robot, m, motions[i + 1], d_in, blends(motions, i + 1)) if blends(motions, i) else 0.0
            while True:
                t_pure = _local(d_in, m.T - d_out, rate_of(m))
                pure = _pure(robot, program, m, t_pure, q_prev, d_in == 0, d_out == 0, solved.get(i))
                if d_out <= 0:
                    blend = None
                    break
                try:
                    B = motions[i + 1]
                    blend = _blend(robot, program, m, B, d_out, max(rate_of(m), rate_of(B)), pure[1][-1])
                    break
                except _TooWide:
                    d_out = 0.5 * d_out if d_out > 1e-3 * m.T else 0.0
            add(t_start, pure)
            if blend is not None:
                add(t_start + m.T - d_out, blend)
                q_prev = blend[1][-1]
            else:
                q_prev = pure[1][-1]
        else:
            d_out = 0.0
            add(t_start, (np.zeros(1), q_prev[None].copy(), np.zeros((1, n)), np.zeros((1, n))))
        spans.append((t_start, t_start + m.T, t_start + m.T + m.move.dwell))
        if m.move.dwell > 0:
            k = min(max(1, math.ceil(m.move.dwell * rate - 1e-9)), MAX_SAMPLES)
            hold = np.repeat(q_prev[None], k + 1, axis=0)
            add(t_start + m.T, (m.move.dwell * np.arange(k + 1) / k, hold, np.zeros_like(hold), np.zeros_like(hold)))
        t_start += m.T + m.move.dwell - d_out
        d_in = d_out
    t = np.concatenate(t_parts)
    return t, np.concatenate(q_parts), np.concatenate(qd_parts), np.concatenate(qdd_parts), spans


__all__ = ["PlanError", "SolvedPath", "blended_corners", "blended_samples", "blends", "window"]
