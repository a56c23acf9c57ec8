"""Workspace point clouds: sample joint space, evaluate tool positions in batch, and summarise the cloud.

`workspace` draws joint vectors within the limits (uniformly at random or on a regular grid), runs them through the
positions-only float32 forward kinematics chunk by chunk, and optionally attaches per-point values for colouring:
manipulability over the robot's task rows, the normalised distance to the nearest joint limit, and height.
`workspace_stats` reports the bounding box, the reach from the robot base and a voxel-occupancy volume with its error.

Units: points [m] in the world frame; q [rad | m].
"""

from __future__ import annotations

import math
import re
import threading
import types
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .chain import Robot
from .dynamics import gravload
from .fk import _motion as _fk_motion
from .fk import _mul_const, _start, _values, fk_positions
from .jacobian import task_rows
from .mask import sampling_range

F32 = NDArray[np.float32]
Method = Literal["uniform", "grid"]
ValueName = Literal["manipulability", "limit_distance", "height"]
CancelArg = threading.Event | Callable[[], bool] | None

VALUE_NAMES: tuple[str, ...] = ("manipulability", "limit_distance", "height")

# Samples per chunk: the unit of progress reports and cancellation checks (~5 ms of work for a 6-joint arm), and of
# sampling; the forward kinematics inside works in its own cache-sized chunks (fk.CHUNK).
CHUNK = 65536


class WorkspaceCancelled(Exception):
    """Raised by `workspace` when `cancel` fires. `partial` holds the cloud of the chunks finished before it (a prefix
    of the cloud an uncancelled run would return) and `fraction` how much of the run that is."""

    def __init__(self, partial: WorkspaceCloud, fraction: float) -> None:
        super().__init__(f"workspace cancelled after {partial.points.shape[0]} samples ({100 * fraction:.0f}%)")
        self.partial = partial
        self.fraction = fraction


@dataclass(frozen=True, eq=False)
class WorkspaceCloud:
    """A sampled workspace. points (N, 3) float32 [m], world frame; values name -> (N,) float32 (only those asked
    for): "manipulability" (Yoshikawa's √det(J_t J_tᵀ) over the task rows, mixed m/rad units as in
    jacobian.manipulability), "limit_distance" (0 … 0.5, the nearest joint limit's distance over that joint's range),
    "height" (z [m]); q (N, n) float32 [rad | m] when asked for; origin (3,) [m] the robot base origin (reach is
    measured from it); method, seed as sampled; dropped: samples drawn but left out by `workspace`'s reject (e.g. in
    collision), so len + dropped were drawn. Arrays are read-only."""

    points: F32
    values: Mapping[str, F32]
    origin: NDArray[np.float64]
    method: str
    seed: int
    q: F32 | None = None
    grid_counts: tuple[int, ...] | None = field(default=None)
    dropped: int = 0

    def __len__(self) -> int:
        return int(self.points.shape[0])


@dataclass(frozen=True)
class WorkspaceStats:
    """Summary of a cloud. bbox_min, bbox_max (3,) [m]; reach_max, reach_min [m]: largest and smallest distance of a
    point from `origin` (the robot base origin); volume_m3: voxel occupancy at `resolution_m` (cubic voxels aligned on
    bbox_min, count of voxels holding a point × resolution³); volume_error_m3: its estimated error (see
    workspace_stats); occupied_voxels; points_per_voxel: mean points in an occupied voxel (below ~5 the sample is too
    sparse for this resolution and the volume is understated); n_points."""

    n_points: int
    bbox_min: NDArray[np.float64]
    bbox_max: NDArray[np.float64]
    origin: NDArray[np.float64]
    reach_max: float
    reach_min: float
    resolution_m: float
    volume_m3: float
    volume_error_m3: float
    occupied_voxels: int
    points_per_voxel: float


# --- sampling --------------------------------------------------------------------------------------------------------
def sample_bounds(robot: Robot) -> NDArray[np.float64]:
    """(n, 2) [rad | m] the range each coordinate is sampled over: its limits, ±π for a revolute joint without finite
    limits (continuous). A prismatic joint must have finite limits."""
    lim = np.array(robot.qlim, dtype=np.float64)
    for k in range(robot.n):
        if not robot.is_revolute[k] and not np.all(np.isfinite(lim[k])):
            raise ValueError(
                f"{robot.name}: prismatic joint {robot.joint_names[k]!r} needs finite limits to sample its workspace"
            )
    lim = sampling_range(lim)
    if np.any(lim[:, 1] < lim[:, 0]):
        k = int(np.flatnonzero(lim[:, 1] < lim[:, 0])[0])
        raise ValueError(f"{robot.name}: joint {robot.joint_names[k]!r} has qlim {lim[k].tolist()} with max < min")
    return lim


def grid_counts(lim: NDArray[np.float64], n_samples: int) -> tuple[int, ...]:
    """Points per axis of a regular grid with at most n_samples points (and as close to it as equal counts allow):
    counts differ by at most one, the proximal joints get the extra points; a joint with a zero range gets 1."""
    n = lim.shape[0]
    movable = [k for k in range(n) if lim[k, 1] > lim[k, 0]]
    counts = [1] * n
    if not movable:
        return tuple(counts)
    base = max(1, math.floor(n_samples ** (1.0 / len(movable)) + 1e-9))
    while base > 1 and base ** len(movable) > n_samples:
        base -= 1
    for k in movable:
        counts[k] = base
    total = base ** len(movable)
    for k in movable:  # one more point on the first axes while the total stays within n_samples
        if total // counts[k] * (counts[k] + 1) <= n_samples:
            total = total // counts[k] * (counts[k] + 1)
            counts[k] += 1
    return tuple(counts)


def _grid_axes(robot: Robot, lim: NDArray[np.float64], counts: tuple[int, ...]) -> list[NDArray[np.float32]]:
    axes: list[NDArray[np.float32]] = []
    for k, m in enumerate(counts):
        lo, hi = lim[k]
        if m == 1:
            ax = np.array([(lo + hi) / 2.0])
        elif robot.is_revolute[k] and hi - lo >= 2 * math.pi - 1e-9:
            ax = np.linspace(lo, hi, m, endpoint=False)  # a full turn: -π and π are the same angle
        else:
            ax = np.linspace(lo, hi, m)
        axes.append(ax.astype(np.float32))
    return axes


def _cancelled(cancel: CancelArg) -> bool:
    if cancel is None:
        return False
    if isinstance(cancel, threading.Event):
        return cancel.is_set()
    return bool(cancel())


# --- per-point values -------------------------------------------------------------------------------------------------
def batch_jacobian(robot: Robot, q: ArrayLike) -> NDArray[np.float64]:
    """Geometric Jacobians in world axes, vectorised: q (N, n) [rad | m] -> (N, 6, n), rows vx vy vz wx wy wz; equal to
    jacobian.jacobian row by row (Siciliano et al., eq. 3.30), without its per-configuration loop.

    The chain is walked once over the whole batch with fk's constant-folded 12-entry frames: at joint i the frame
    parent · pre_i has the joint axis as its z column and a point on the axis as its translation.
    """
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    if qa.ndim != 2 or qa.shape[1] != robot.n:
        raise ValueError(f"{robot.name}: q must have shape (N, {robot.n}), got {qa.shape}")
    c = robot.compiled
    N = qa.shape[0]
    T = _start(c.base, np.float64)
    axes: list[tuple[int, list[Any], list[Any]]] = []  # (joint, axis z, point o), entries constants or (N,) arrays
    for i in c.path:
        i = int(i)
        T = _mul_const(T, c.pre[i])
        axes.append((i, [T[2], T[6], T[10]], [T[3], T[7], T[11]]))
        T = _fk_motion(T, bool(c.prismatic[i]), _values(c, qa, i, np.float64))
        T = _mul_const(T, c.post[i])
    t = c.tool[:3, 3]
    p = [T[4 * r] * t[0] + T[4 * r + 1] * t[1] + T[4 * r + 2] * t[2] + T[4 * r + 3] for r in range(3)]
    # (6, n, N) so every write is contiguous; returned as an (N, 6, n) view
    J = np.zeros((6, robot.n, N))
    for i, z, o in axes:
        k, w = int(c.src[i]), float(c.mult[i])
        if c.prismatic[i]:
            for r in range(3):
                J[r, k] += w * z[r]
            continue
        d = [p[r] - o[r] for r in range(3)]
        J[0, k] += w * (z[1] * d[2] - z[2] * d[1])
        J[1, k] += w * (z[2] * d[0] - z[0] * d[2])
        J[2, k] += w * (z[0] * d[1] - z[1] * d[0])
        for r in range(3):
            J[3 + r, k] += w * z[r]
    return J.transpose(2, 0, 1)


def batch_manipulability(robot: Robot, q: ArrayLike, mask: ArrayLike | None = None) -> NDArray[np.float64]:
    """Yoshikawa's √det(J_t J_tᵀ) over the task rows (mask default robot.task_mask), vectorised: q (N, n) -> (N,);
    equal to jacobian.manipulability row by row."""
    J = batch_jacobian(robot, q)
    rows = task_rows(mask if mask is not None else robot.task_mask)
    Jt = np.ascontiguousarray(J[:, rows, :])
    if Jt.shape[1] == 0:
        return np.zeros(J.shape[0])
    if Jt.shape[1] == Jt.shape[2]:
        return np.abs(np.linalg.det(Jt))  # square: √det(J Jᵀ) = |det J|, one factorisation instead of a product
    det = np.linalg.det(Jt @ np.swapaxes(Jt, 1, 2))
    return np.sqrt(np.maximum(det, 0.0))


def gravity_joint(robot: Robot, name: str) -> int | None:
    """The joint index (0-based) of a value name "gravity_j<k>" (k 1-based) the robot can compute, else None."""
    m = re.fullmatch(r"gravity_j([1-9][0-9]*)", name)
    if m is None or not robot.has_dynamics or int(m[1]) > robot.n:
        return None
    return int(m[1]) - 1


def limit_distance(q: ArrayLike, lim: ArrayLike) -> NDArray[np.float64]:
    """Normalised distance to the nearest joint limit: q (N, n), lim (n, 2) -> (N,) in [0, 0.5]:
    min over joints with finite limits of min(q − lo, hi − q) / (hi − lo); 0.5 when no joint has a finite range."""
    qa = np.atleast_2d(np.asarray(q, dtype=np.float64))
    la = np.asarray(lim, dtype=np.float64)
    keep = np.all(np.isfinite(la), axis=1) & (la[:, 1] > la[:, 0])
    if not np.any(keep):
        return np.full(qa.shape[0], 0.5)
    lo, hi = la[keep, 0], la[keep, 1]
    d = np.minimum(qa[:, keep] - lo, hi - qa[:, keep]) / (hi - lo)
    return np.clip(d.min(axis=1), 0.0, 0.5)


# --- the cloud --------------------------------------------------------------------------------------------------------
def workspace(
    robot: Robot,
    n_samples: int,
    seed: int = 0,
    method: Method = "uniform",
    values: Iterable[str] = (),
    chunk: int = CHUNK,
    progress: Callable[[float], object] | None = None,
    cancel: CancelArg = None,
    include_q: bool = False,
    on_chunk: Callable[[int, F32, Mapping[str, F32]], object] | None = None,
    reject: Callable[[F32], NDArray[np.bool_]] | None = None,
) -> WorkspaceCloud:
    """Sample the workspace of `robot`: tool positions (N, 3) float32 [m] in the world frame.

    n_samples: number of joint vectors. method "uniform": independent uniform draws within sample_bounds (limits, ±π
    for continuous joints) from numpy's default_rng(seed) — the cloud depends only on the seed, not on `chunk`.
    method "grid": a regular grid over the same box with at most n_samples points (grid_counts; a full-turn revolute
    axis omits its duplicate end point), for smooth shells; seed is unused.
    values: any of "manipulability", "limit_distance", "height", and for a robot with dynamics "gravity_j<k>" (the
    gravity torque of joint k, 1-based, [N·m | N]: gravload at the sample). include_q: keep the sampled q (N, n)
    float32.
    reject: called with each step's sampled q (M, n) float32 [rad | m], returns (M,) bool, True for the samples to
    leave out (app.collision's contact_mask drops the configurations in contact); the cloud keeps the others in
    order and counts the rest in `dropped`.
    chunk: samples per step; after each step progress(fraction in (0, 1]) and on_chunk(start index in the cloud,
    points, values) are called (for streaming to a viewer). cancel: a threading.Event or a callable returning True,
    checked before each chunk; when it fires WorkspaceCancelled is raised with the finished chunks as `.partial`.

    Positions use fk_positions' float32 path (~1e-7 relative error); manipulability is evaluated in float64 from the
    same float32 q.
    """
    if isinstance(n_samples, bool) or not isinstance(n_samples, (int, np.integer)) or n_samples < 1:
        raise ValueError(f"workspace: n_samples must be a positive int, got {n_samples!r}")
    if isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1:
        raise ValueError(f"workspace: chunk must be a positive int, got {chunk!r}")
    if method not in ("uniform", "grid"):
        raise ValueError(f"workspace: method must be 'uniform' or 'grid', got {method!r}")
    wanted = tuple(dict.fromkeys(values))
    gravity = {v: gravity_joint(robot, v) for v in wanted if v not in VALUE_NAMES}
    for v, j in gravity.items():
        if j is None:
            names = ", ".join(VALUE_NAMES) + (f", gravity_j1 … gravity_j{robot.n}" if robot.has_dynamics else "")
            raise ValueError(f"workspace: unknown value {v!r}; choose from {names}")

    lim = sample_bounds(robot)
    n = robot.n
    lo32 = lim[:, 0].astype(np.float32)
    span32 = (lim[:, 1] - lim[:, 0]).astype(np.float32)
    rng = np.random.default_rng(seed)
    counts: tuple[int, ...] | None = None
    axes: list[NDArray[np.float32]] = []
    if method == "grid":
        counts = grid_counts(lim, int(n_samples))
        axes = _grid_axes(robot, lim, counts)
        N = int(np.prod(counts))
    else:
        N = int(n_samples)

    points = np.empty((N, 3), dtype=np.float32)
    vals = {v: np.empty(N, dtype=np.float32) for v in wanted}
    qs = np.empty((N, n), dtype=np.float32) if include_q else None
    origin = np.array(robot.base[:3, 3], dtype=np.float64)

    sampled = kept = 0  # samples drawn so far, and those of them in the cloud (reject left the others out)

    def result(upto: int) -> WorkspaceCloud:
        def ro(a: np.ndarray) -> Any:
            a = a[:upto]
            a.setflags(write=False)
            return a

        return WorkspaceCloud(
            points=ro(points),
            values=types.MappingProxyType({k: ro(a) for k, a in vals.items()}),
            origin=origin,
            method=method,
            seed=int(seed),
            q=None if qs is None else ro(qs),
            grid_counts=counts,
            dropped=sampled - upto,
        )

    for s in range(0, N, int(chunk)):
        if _cancelled(cancel):
            raise WorkspaceCancelled(result(kept), s / N)
        e = min(N, s + int(chunk))
        if method == "grid":
            idx = np.unravel_index(np.arange(s, e), counts)  # type: ignore[arg-type]
            q = np.empty((e - s, n), dtype=np.float32)
            for k in range(n):
                q[:, k] = axes[k][idx[k]]
        else:
            q = rng.random((e - s, n), dtype=np.float32)
            q *= span32
            q += lo32
        sampled = e
        if reject is not None:
            out = np.asarray(reject(q), dtype=bool)
            if out.shape != (e - s,):
                raise ValueError(f"workspace: reject must return ({e - s},) bool, got shape {out.shape}")
            q = q[~out]
        a, b = kept, kept + q.shape[0]
        kept = b
        p = fk_positions(robot, q)
        points[a:b] = p
        if qs is not None:
            qs[a:b] = q
        if "height" in vals:
            vals["height"][a:b] = p[:, 2]
        if "limit_distance" in vals:
            vals["limit_distance"][a:b] = limit_distance(q, robot.qlim)
        if "manipulability" in vals:
            vals["manipulability"][a:b] = batch_manipulability(robot, q)
        if gravity:
            tau = gravload(robot, q.astype(np.float64))
            for v, j in gravity.items():
                vals[v][a:b] = tau[:, j]
        if on_chunk is not None:
            on_chunk(a, points[a:b], {k: arr[a:b] for k, arr in vals.items()})
        if progress is not None:
            progress(e / N)
    return result(kept)


# --- statistics -------------------------------------------------------------------------------------------------------
def _occupied(points: NDArray[np.float64], lo: NDArray[np.float64], h: float) -> int:
    """Number of distinct cubic voxels of side h (grid aligned on lo) holding at least one point."""
    idx = np.floor((points - lo) / h).astype(np.int64)
    idx = np.maximum(idx, 0)
    dims = idx.max(axis=0) + 1
    flat = (idx[:, 0] * dims[1] + idx[:, 1]) * dims[2] + idx[:, 2]
    return int(np.unique(flat).shape[0])


def workspace_stats(
    cloud: WorkspaceCloud | ArrayLike, resolution: float | None = None, origin: ArrayLike | None = None
) -> WorkspaceStats:
    """Bounding box, reach and volume of a cloud (a WorkspaceCloud or points (N, 3) [m]).

    origin (3,) [m]: where reach is measured from; default the cloud's robot base origin (0 for bare points).
    resolution [m]: voxel edge; default max(bbox extent / 50, (bbox volume · 8 / N)^(1/3)), coarse enough that a
    cloud filling its box puts ~8 points in each voxel.

    Which volume and why: a convex hull overstates a non-convex workspace (the hole of an annulus, the space behind a
    shoulder count as reachable), so we report voxel occupancy, which follows concave and hollow shapes. Voxel
    occupancy of a finite sample has two known biases: boundary voxels count whole (overstates, ~ surface area × h/2,
    first order in h) and interior voxels no sample fell into are missing (understates; a thin shell or a lower-
    dimensional workspace, e.g. a planar arm, has a "volume" ~ area × h that shrinks with h — it is not a volume).
    The error reported is the sum of |V(h) − V(2h)| (the first-order boundary term: V(h) ≈ V + c·h) and
    V(h)·exp(−points_per_voxel) (the expected share of empty interior voxels for Poisson-distributed samples).
    """
    if isinstance(cloud, WorkspaceCloud):
        pts = np.asarray(cloud.points, dtype=np.float64)
        org = cloud.origin if origin is None else np.asarray(origin, dtype=np.float64)
    else:
        pts = np.asarray(cloud, dtype=np.float64)
        org = np.zeros(3) if origin is None else np.asarray(origin, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 3 or pts.shape[0] == 0:
        raise ValueError(f"workspace_stats: points must have shape (N, 3) with N >= 1, got {pts.shape}")
    if not np.all(np.isfinite(pts)):
        raise ValueError("workspace_stats: points contain NaN or inf")
    org = np.asarray(org, dtype=np.float64).reshape(3)
    N = pts.shape[0]
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    ext = hi - lo
    if resolution is None:
        h = max(float(ext.max()) / 50.0, float(np.prod(np.maximum(ext, 1e-12)) * 8.0 / N) ** (1.0 / 3.0))
        if not h > 0:
            h = 1e-3
    else:
        h = float(resolution)
        if not (h > 0 and math.isfinite(h)):
            raise ValueError(f"workspace_stats: resolution must be a positive length [m], got {resolution!r}")
    r = np.linalg.norm(pts - org, axis=1)
    occ = _occupied(pts, lo, h)
    occ2 = _occupied(pts, lo, 2 * h)
    V = occ * h**3
    V2 = occ2 * (2 * h) ** 3
    ppv = N / occ
    err = abs(V - V2) + V * math.exp(-ppv)
    return WorkspaceStats(
        n_points=N,
        bbox_min=lo,
        bbox_max=hi,
        origin=org,
        reach_max=float(r.max()),
        reach_min=float(r.min()),
        resolution_m=h,
        volume_m3=float(V),
        volume_error_m3=float(err),
        occupied_voxels=occ,
        points_per_voxel=float(ppv),
    )
