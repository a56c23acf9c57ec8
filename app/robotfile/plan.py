"""Planning a teach program into a sampled trajectory, playback timelines (programs and scene motions), and CSV.

plan(robot, program, q_start) samples each move in turn, starting where the previous one ended:
- MoveJ: jtraj (quintic), trapezoidal or linear in joint space. With `speed` p [%], the duration is set so that the
  slowest joint peaks at p · qd_max: T = max_j |Δq_j| · k / (p · qd_max_j), where k is the profile's peak velocity
  over its mean (quintic 1.875 = dq/dτ at τ = ½ of the toolbox's jtraj, trapezoidal 1.5 for lspb's default
  V = 1.5 Δ / T, linear 1).
- MoveL: a straight tool line (ctraj, trapezoidal path fraction, so k = 1.5) from the tool pose where the move starts
  to the waypoint's tool pose, turned into joint values by cartesian_path; with `speed` p the duration is
  T = 1.5 · max(distance / (p · v_max), angle / (p · w_max)). qd and qdd are finite differences of the solved q.
  A sample the robot cannot reach is a PlanError naming the move (and its line in the program file), the sample and
  why.
- dwell: the robot holds its pose for that long after the move.
Samples are taken at `rate` (default 50 Hz) or, with steps=N, at N samples a move (the seed's "100 steps").

All values are SI (s, rad, m); the CSV writer converts to the robot file's units at the edge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from app.kinematics import Robot, fk, rne
from app.kinematics.chain import Array
from app.kinematics.transforms import matrix_to_rpy

from .blend import SolvedPath, blended_corners, blended_samples
from .motion import (
    DEFAULT_RATE,
    MAX_SAMPLES,
    Motion,
    PlanError,
    make_motion,
    movej_duration,
    movel_duration,
    sample_times,
    solve_path,
)
from .program import Program

LoopMode = Literal["none", "loop", "pingpong"]


@dataclass(frozen=True)
class Segment:
    """Move `index` of the program: motion from t0 to t1 [s], then the dwell until t_end; samples i0 .. i1 (inclusive)
    of the trajectory belong to it."""

    index: int
    kind: str
    to: str
    t0: float
    t1: float
    t_end: float
    i0: int
    i1: int


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A sampled trajectory of one robot. t: (M,) [s] from 0, non-decreasing; q, qd, qdd: (M, n) [rad | m, /s, /s²];
    segments: one per move; markers: (time [s], waypoint name) where each move arrives."""

    t: Array
    q: Array
    qd: Array
    qdd: Array
    segments: tuple[Segment, ...] = ()
    markers: tuple[tuple[float, str], ...] = ()

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    def at(self, t: float) -> Array:
        """q (n,) at time t [s], linearly interpolated between samples, clamped to [0, duration]."""
        return interpolate(self.t, self.q, t)


def interpolate(times: Array, q: Array, t: float) -> Array:
    """q (M, n) sampled at times (M,) -> the value (n,) at t, linear between samples, clamped at the ends."""
    if t <= times[0]:
        return q[0].copy()
    if t >= times[-1]:
        return q[-1].copy()
    k = int(np.searchsorted(times, t, side="right"))
    t0, t1 = times[k - 1], times[k]
    w = 0.0 if t1 <= t0 else (t - t0) / (t1 - t0)
    return np.asarray(q[k - 1] + w * (q[k] - q[k - 1]), dtype=np.float64)


# --- sampling --------------------------------------------------------------------------------------------------------
# --- plan ------------------------------------------------------------------------------------------------------------
def plan(
    robot: Robot, program: Program, q_start: Array, rate: float = DEFAULT_RATE, steps: int | None = None
) -> Trajectory:
    """Sample the program's moves from q_start (n,) [rad | m]; see the module docstring for timing and profiles.

    rate [Hz] or steps (samples per move, >= 2). Raises PlanError when a move cannot be planned (a MoveL through a
    pose out of reach or past a joint limit)."""
    if not (math.isfinite(rate) and rate > 0):
        raise ValueError(f"rate must be a positive number of samples per second, got {rate}")
    if steps is not None and steps < 2:
        raise ValueError(f"steps must be at least 2, got {steps}")
    q = np.asarray(q_start, dtype=np.float64)
    if q.shape != (robot.n,) or not np.all(np.isfinite(q)):
        raise ValueError(f"q_start must be {robot.n} finite joint values")
    t_parts: list[Array] = []
    q_parts: list[Array] = []
    qd_parts: list[Array] = []
    qdd_parts: list[Array] = []
    segments: list[Segment] = []
    markers: list[tuple[float, str]] = []
    t_now, count = 0.0, 0

    def add(t: Array, qs: Array, qds: Array, qdds: Array) -> None:
        nonlocal count
        # a move's first sample repeats where the previous one ended: only the very first sample is kept
        k0 = 0 if count == 0 else 1
        t_parts.append(t_now + t[k0:])
        q_parts.append(qs[k0:])
        qd_parts.append(qds[k0:])
        qdd_parts.append(qdds[k0:])
        count += t.shape[0] - k0

    motions: list[Motion] = []
    solved: dict[int, SolvedPath] = {}  # the Cartesian moves' IK paths, for the blended pass to reuse
    for i, move in enumerate(program.moves):
        i0, t_begin = max(count - 1, 0), t_now
        motion = make_motion(robot, program, i, q)
        motions.append(motion)
        ts, qs, qds, qdds = _sample_move(robot, program, motion, rate, steps)
        if motion.cartesian and ts.shape[0] > 1:
            solved[i] = SolvedPath(ts, motion.q0, qs)
        if ts.shape[0] > 1:
            add(ts, qs, qds, qdds)
            t_now += float(ts[-1])
            q = qs[-1].copy()
        t1 = t_now
        markers.append((t1, move.to))
        if move.dwell > 0:
            k = min(max(1, math.ceil(move.dwell * rate - 1e-9)), MAX_SAMPLES)
            hold = np.repeat(q[None], k + 1, axis=0)
            add(move.dwell * np.arange(k + 1) / k, hold, np.zeros_like(hold), np.zeros_like(hold))
            t_now += move.dwell
        if count > MAX_SAMPLES:
            raise PlanError(
                f"the program has more than {MAX_SAMPLES} samples", move_index=i, line=move.line, file=program.source
            )
        segments.append(Segment(i, move.kind, move.to, t_begin, t1, t_now, i0, max(count - 1, 0)))
    if count == 0:  # nothing moves: the start pose alone
        add(np.zeros(1), q[None].copy(), np.zeros((1, robot.n)), np.zeros((1, robot.n)))
    if blended_corners(motions):
        # the unblended pass above found where each move ends (IK for the Cartesian ones) and refused any pose out
        # of reach; the blended plan resamples the program with its corners rounded, reusing the IK of a move that
        # it samples exactly as that pass did (a move that blends with neither neighbour)
        t, q, qd, qdd, spans = blended_samples(robot, program, motions, rate, steps, solved)
        segments = []
        for i, (motion, (t0, t1, t_end)) in enumerate(zip(motions, spans, strict=True)):
            i0 = int(np.searchsorted(t, t0 - 1e-9))
            i1 = max(i0, int(np.searchsorted(t, t_end + 1e-9)) - 1)
            segments.append(Segment(i, motion.move.kind, motion.move.to, t0, t1, t_end, i0, i1))
        markers = [(t1, m.move.to) for m, (_t0, t1, _te) in zip(motions, spans, strict=True)]
        return Trajectory(t, q, qd, qdd, tuple(segments), tuple(markers))
    return Trajectory(
        t=np.concatenate(t_parts),
        q=np.concatenate(q_parts),
        qd=np.concatenate(qd_parts),
        qdd=np.concatenate(qdd_parts),
        segments=tuple(segments),
        markers=tuple(markers),
    )


def _sample_move(
    robot: Robot, program: Program, motion: Motion, rate: float, steps: int | None
) -> tuple[Array, Array, Array, Array]:
    """(t (k,), q, qd, qdd (k, n)) of one move from its start, t from 0; k = 1 when there is nothing to do."""
    n, q0, T = robot.n, motion.q0, motion.T
    if T <= 0:
        return np.zeros(1), q0[None].copy(), np.zeros((1, n)), np.zeros((1, n))
    t = sample_times(T, rate, steps)
    if not motion.cartesian:
        q, qd, qdd = motion.joint(t)
        return t, q, qd, qdd
    q = solve_path(robot, program, motion, motion.poses(t), q0, t, "")
    qd = np.gradient(q, t, axis=0)
    qdd = np.gradient(qd, t, axis=0)
    qd[0] = qd[-1] = 0.0  # the trapezoidal path fraction starts and ends at rest
    return t, q, qd, qdd


# --- playback timelines ----------------------------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class Timeline:
    """What playback plays: times t (M,) [s] from 0 and, for each robot of the scene, its q (M, n_i) [rad | m] or None
    (that robot does not move). mode: "none" plays once, "loop" restarts, "pingpong" runs forward then back (one
    period is then twice the duration, so the motion never snaps back)."""

    t: Array
    q: tuple[Array | None, ...]
    mode: LoopMode = "none"

    @property
    def duration(self) -> float:
        return float(self.t[-1])

    @property
    def period(self) -> float:
        """[s] of one pass of the playhead: the duration, twice it for pingpong."""
        return 2.0 * self.duration if self.mode == "pingpong" else self.duration

    def phase(self, position: float) -> float:
        """Time into the samples for a playhead position [s] in [0, period]: pingpong runs back after the middle."""
        if self.mode == "pingpong" and position > self.duration:
            return max(0.0, 2.0 * self.duration - position)
        return min(max(position, 0.0), self.duration)

    def at(self, position: float, current: Sequence[Array]) -> list[Array]:
        """Every robot's q at a playhead position; robots without samples keep `current`."""
        s = self.phase(position)
        return [
            np.array(c, dtype=np.float64) if q is None else interpolate(self.t, q, s)
            for q, c in zip(self.q, current, strict=True)
        ]


def program_timeline(traj: Trajectory, robot_index: int, n_robots: int) -> Timeline:
    """A program's trajectory played on robot `robot_index` of a scene of n_robots."""
    qs: list[Array | None] = [None] * n_robots
    qs[robot_index] = traj.q
    return Timeline(traj.t, tuple(qs), "none")


def motion_timeline(times: Array, q_by_robot: Sequence[Array | None], mode: LoopMode) -> Timeline:
    """A scene motion (Scene.motions) as a timeline; a single frame is held for a moment so it has a duration."""
    t = np.asarray(times, dtype=np.float64)
    qs = tuple(None if q is None else np.asarray(q, dtype=np.float64) for q in q_by_robot)
    if t.shape[0] == 1:
        t = np.array([0.0, 0.1])
        qs = tuple(None if q is None else np.repeat(q, 2, axis=0) for q in qs)
    return Timeline(t, qs, mode)


# --- CSV -------------------------------------------------------------------------------------------------------------
def _unit(u: str) -> str:
    return "deg" if u == "deg" else u


def trajectory_csv(robot: Robot, traj: Trajectory) -> str:
    """The trajectory as CSV in the robot file's units: t [s], q, qd, qdd per joint, tool x y z and roll pitch yaw;
    for a robot with dynamics then tau per joint [N·m | N] (rne with friction, default gravity, no payload)."""
    L, A = robot.units.length, robot.units.angle
    ju = [_unit(A) if r else L for r in robot.is_revolute]
    names = [nm or f"q{j + 1}" for j, nm in enumerate(robot.joint_names)]
    header = ["t_s"]
    header += [f"q_{nm}_{u}" for nm, u in zip(names, ju, strict=True)]
    header += [f"qd_{nm}_{u}_per_s" for nm, u in zip(names, ju, strict=True)]
    header += [f"qdd_{nm}_{u}_per_s2" for nm, u in zip(names, ju, strict=True)]
    header += [f"x_{L}", f"y_{L}", f"z_{L}", f"roll_{A}", f"pitch_{A}", f"yaw_{A}"]
    extra = []
    if robot.has_dynamics:
        header += [f"tau_{nm}_{'Nm' if r else 'N'}" for nm, r in zip(names, robot.is_revolute, strict=True)]
        extra.append(rne(robot, traj.q, traj.qd, traj.qdd))
    T = fk(robot, traj.q)
    T = T[None] if T.ndim == 2 else T
    xyz = T[:, :3, 3] / robot.units.length_scale
    rpy = matrix_to_rpy(T) / robot.units.angle_scale
    cols = np.column_stack(
        [
            traj.t,
            robot.to_file_units(traj.q),
            robot.to_file_units(traj.qd),
            robot.to_file_units(traj.qdd),
            xyz,
            rpy,
            *extra,
        ]
    )
    lines = [",".join(header)]
    cols = cols + 0.0  # no '-0' in the text
    lines += [",".join(f"{v:.9g}" for v in row) for row in cols]
    return "\n".join(lines) + "\n"


__all__ = [
    "DEFAULT_RATE",
    "PlanError",
    "Segment",
    "Timeline",
    "Trajectory",
    "interpolate",
    "motion_timeline",
    "movej_duration",
    "movel_duration",
    "plan",
    "program_timeline",
    "trajectory_csv",
]
