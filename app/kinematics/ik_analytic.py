"""Closed-form IK: every solution of a target on the geometries ik_geometry.py detects, verified, labelled, ordered.

The compiled kernels do the exact work: _ik_analytic_kernels.solve_all returns each root with its residual from fk;
_ik_closed_kernels (one call per ik_solutions or ik) (1) expands each root to every representative modulo 2π that the
revolute limits allow (a ±360° joint doubles the count), (2) polishes by the numerical solver a representative that
rounding left above tol (a URDF's rounded constants, a near-singular pose), (3) splits the solutions inside the
limits from the roots that break one and (4) orders them by distance from the reference q. Here: the robot's
constants packed for those kernels (kernel_pack), the results' types and their names (labels per configuration code,
the joint a solution breaks, the singular poses met).
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import NamedTuple, cast, overload

import numpy as np
from numpy.typing import NDArray

from . import _ik_analytic_kernels as K
from . import _ik_closed_kernels as C
from .chain import Array, Robot
from .fk import fk, packed
from .ik_geometry import Config, Geometry, detect, planar_chain


@dataclass(frozen=True, eq=False, slots=True)
class Solution:
    """One solution of a target: q (n,) [rad | m], its configuration label ('righty, elbow up, no flip', '' when the
    geometry has none), the verified residual (position_error [m], rotation_error [rad]) and, for a solution outside
    the limits, the reason ('J3 at 172°, limit 160°'; '' inside)."""

    q: Array
    config: str
    position_error: float
    rotation_error: float
    limit: str = ""


class SolutionRows(Sequence[Solution]):
    """Solutions read from rows lo … hi-1 of _ik_closed_kernels.closed_form's output (mode ALL), each built on first
    access: out (rows, n + 7) (q, position error, rotation error, configuration code, distance, then outside the
    limits the joint that breaks one, its value and the limit). The solve is complete and verified before this
    exists; only the Python objects wait, because on a slow machine one costs about as much as a tenth of the solve
    (docs/benchmarks.md); the rows are not even sliced out until read. .q is the (k, n) array of their joint values
    [rad | m] without building any."""

    __slots__ = ("_built", "_hi", "_lo", "_n", "_names", "_robot", "_rows")

    def __init__(
        self, out: Array, lo: int, hi: int, n: int, names: tuple[str, ...], robot: Robot | None = None
    ) -> None:
        self._rows = out
        self._lo = lo
        self._hi = hi
        self._n = n
        self._names = names
        self._robot = robot  # given: the rows break a limit, named in Solution.limit
        self._built: list[Solution | None] | None = None  # made on the first [i]: most callers read .q, or one

    @property
    def q(self) -> Array:
        """(k, n) the solutions' joint values [rad | m]."""
        return self._rows[self._lo : self._hi, : self._n]

    def __len__(self) -> int:
        return self._hi - self._lo

    @overload
    def __getitem__(self, i: int) -> Solution: ...
    @overload
    def __getitem__(self, i: slice) -> tuple[Solution, ...]: ...
    def __getitem__(self, i: int | slice) -> Solution | tuple[Solution, ...]:
        if isinstance(i, slice):
            return tuple(self[j] for j in range(*i.indices(len(self))))
        built = self._built
        if built is None:
            built = self._built = [None] * (self._hi - self._lo)
        s = built[i]  # raises the IndexError a bad index must raise
        if s is None:
            n = self._n
            r = self._lo + (i if i >= 0 else i + len(built))
            pe, re, code, _, j, x, bound = self._rows[r, n:].tolist()
            why = "" if self._robot is None else limit_text(self._robot, int(j), x, bound)
            s = built[i] = _solution(self._rows[r, :n], self._names[int(code)], pe, re, why)
        return s

    def __iter__(self) -> Iterator[Solution]:
        """Every Solution, built in one pass (reading them all is what most callers do). Reading every Solution of a
        Puma target, call aside: 36 -> 27 µs against one [i] each with the dataclass __init__ (2026-12-18, one
        process, alternating, best of 60 rounds × 200 targets)."""
        built = self._built
        if built is not None and None not in built:
            return iter(cast("list[Solution]", built))
        every = self._build_all(built)
        self._built = cast("list[Solution | None]", every)
        return iter(every)

    def _build_all(self, built: list[Solution | None] | None) -> list[Solution]:
        n, names, robot = self._n, self._names, self._robot
        rows = self._rows[self._lo : self._hi]
        out: list[Solution] = []
        for k, (q, (pe, re, code, _, j, x, bound)) in enumerate(zip(rows[:, :n], rows[:, n:].tolist())):
            done = None if built is None else built[k]
            if done is None:
                why = "" if robot is None else limit_text(robot, int(j), x, bound)
                done = _solution(q, names[int(code)], pe, re, why)
            out.append(done)
        return out


_SET = tuple(Solution.__dict__[f].__set__ for f in ("q", "config", "position_error", "rotation_error", "limit"))


def _solution(q: Array, config: str, position_error: float, rotation_error: float, limit: str) -> Solution:
    """A Solution without the frozen dataclass __init__ (its object.__setattr__ per field), through the slots'
    own descriptors: the same fields, the same frozen object, two thirds of its cost (2026-12-18: 9 built in 17.8
    against 27.6 µs)."""
    s: Solution = object.__new__(Solution)
    sq, sc, sp, sr, sl = _SET
    sq(s, q)
    sc(s, config)
    sp(s, position_error)
    sr(s, rotation_error)
    sl(s, limit)
    return s


@dataclass(frozen=True, eq=False)  # no slots: ik._closed_solutions fills the __dict__ (cheaper than __init__)
class IKSolutions:
    """Every distinct solution of one target, nearest the reference first.

    solutions: inside the limits, each verified by fk at tol; outside_limits: verified roots that break a limit (the
    joint named in .limit); both sequences of Solution (the closed form's are SolutionRows, with .q the (k, n)
    array). method: 'closed form' or 'numerical' (a sample: a redundant arm or a geometry without a closed form has
    no complete list). warnings: singular poses met ('wrist singular: q4 taken from the reference'); singular: their
    kinds, one per warning ('shoulder', 'wrist', 'elbow'). beyond_reach: True only when the closed form proves that
    no configuration reaches the target.
    Iterating, len() and [i] go over .solutions.
    """

    solutions: Sequence[Solution]
    outside_limits: Sequence[Solution] = ()
    warnings: tuple[str, ...] = ()
    method: str = "numerical"
    beyond_reach: bool = False
    singular: tuple[str, ...] = ()

    def __len__(self) -> int:
        return len(self.solutions)

    def __iter__(self) -> Iterator[Solution]:
        return iter(self.solutions)

    def __getitem__(self, i: int) -> Solution:
        return self.solutions[i]


class _Pack(NamedTuple):
    kind: int
    G: Array
    idx: np.ndarray
    vec: Array
    add: Array
    rev: np.ndarray
    geometry: Geometry


@lru_cache(maxsize=256)
def _pack(robot: Robot) -> _Pack | None:
    g = detect(robot)
    if g is None:
        return None
    n = len(g.revolute)
    rev = np.array(g.revolute, dtype=np.bool_)
    idx = np.full(4, -1, dtype=np.int64)
    vec = np.zeros(10)
    vec[9] = _wrist_sign(robot)
    if g.kind == "spherical wrist":
        kind, G = K.SPHERICAL, g.C
        vec[:3], vec[3:6] = g.w4, g.w6
        vec[6] = np.cross([0.0, 0.0, 1.0], g.front) @ g.C[1][:3, 2]  # σ (ik_geometry.Config)
        vec[7:9] = g.front[:2]
    elif g.kind == "parallel":
        kind, G = K.PARALLEL, planar_chain(g)
        vec[6] = G[0][:3, 2] @ g.axis  # the 2R's z in world terms
        r = [k for k in range(n) if g.revolute[k]]
        idx[: len(r)] = r
        prism = [k for k in range(n) if not g.revolute[k]]
        idx[len(r)] = prism[0] if prism else -1
    else:
        kind, G = K.CARTESIAN, g.C
    return _Pack(kind, np.ascontiguousarray(G), idx, vec, np.ascontiguousarray(g.add), rev, g)


def _wrist_sign(robot: Robot) -> float:
    """+1 or -1: a wrist is "no flip" where its bend about axis 5 (ik_geometry.Config) times this is >= 0.

    The toolbox's rule (ikine_a; MATLAB's ikine6s): the wrist's ZYZ Euler angles in joint 4's DH frame, middle angle
    >= 0 for "no flip", and q5 = -(that angle) when the DH α between axes 4 and 5 is positive. So it is the sign of
    -α there: standard DH row 4's α, modified DH row 5's (the same angle). Without a DH table (a URDF) the Puma's
    α = +90° is taken, so a Puma exported to URDF keeps its letters."""
    dh = robot.dh
    if dh is None or len(dh.rows) != 6:
        return -1.0
    alpha = dh.rows[3].alpha if dh.convention == "standard" else dh.rows[4].alpha
    return 1.0 if alpha < 0 else -1.0


def applies(robot: Robot, mask: Array) -> bool:
    """True when the robot has a closed form for this mask (6,) (the rows it determines, no more, no fewer)."""
    p = _pack(robot)
    return p is not None and p.geometry.covers(mask)


def roots(robot: Robot, T: Array, ref: Array, w: Array) -> tuple[Array, int]:
    """The kernel's roots of T (4, 4): (rows (k, n + 3): q, position error [m], rotation error [rad], configuration
    code; flags)."""
    p = _pack(robot)
    assert p is not None
    P, path, BT = packed(robot)
    out = np.empty((K.MAX_ROOTS, robot.n + 3))
    # Fresh writable C arrays: numba types a read-only array (a robot's frozen task_mask or home) as another type,
    # and a second signature of this kernel is a second full compile.
    w, T, ref = (np.array(a, dtype=np.float64) for a in (w, T, ref))
    k, flags = K.solve_all(p.kind, p.G, p.idx, p.vec, p.add, p.rev, P, path, BT, w, T, ref, True, out)
    return out[:k], int(flags)


def code_label(robot: Robot, code: float) -> str:
    """The label of a kernel configuration code on the robot's geometry ('' when it has none)."""
    return labels(robot)[int(code)]


@lru_cache(maxsize=256)
def labels(robot: Robot) -> tuple[str, ...]:
    """The label of each kernel configuration code 0 … CODES-1."""
    p = _pack(robot)
    if p is None or (p.kind == K.CARTESIAN and robot.n != 6):
        return ("",) * C.CODES
    if p.kind == K.PARALLEL:
        return tuple("righty" if c & K.CODE_WRIST else "lefty" for c in range(C.CODES))
    if p.kind == K.CARTESIAN:
        return tuple("no flip" if c & K.CODE_WRIST else "flip" for c in range(C.CODES))
    return tuple(_config(c).label for c in range(C.CODES))


@lru_cache(maxsize=1024)
def allowed(robot: Robot, config: str | None) -> int:
    """The codes whose label is config (None: every code) as a bit set, bit c for code c: the kernels' `allowed`."""
    return sum(1 << c for c, s in enumerate(labels(robot)) if config is None or s == config)


def kernel_pack(robot: Robot, S: Array, S_polish: Array, L: Array) -> tuple[Array, NDArray[np.int64], int]:
    """(F, Ix, rows): the robot's closed form with the solve parameters S, S_polish (NS + 6,) and the limit table
    L (n, 4) of _ik_kernels, packed as _ik_closed_kernels takes them, and the rows its `solutions` needs."""
    p = _pack(robot)
    assert p is not None
    P, path, BT = packed(robot)
    assert P.shape[1:] == (28,) and BT.shape == (2, 4, 4) and p.vec.shape == (10,)
    n = robot.n
    F = np.concatenate([S, S_polish, p.vec, p.add, L.ravel(), p.G.ravel(), P.ravel(), BT.ravel()])
    head = [n, p.kind, len(p.G), len(P), len(path)]
    Ix = np.concatenate([head, p.idx, p.rev.astype(np.int64), path]).astype(np.int64)
    reps = 1
    for lo, hi, mode, rev in L:
        if rev == 1.0 and mode != 2.0:  # a revolute joint with finite limits: its values modulo 2π inside them
            reps = min(reps * (math.floor((hi - lo) / (2 * math.pi) + 1e-9) + 1), C.MAX_EXPANDED)
    return F, Ix, K.MAX_ROOTS * reps + K.MAX_ROOTS


def _config(c: int) -> Config:
    sign = [1 if c & bit else -1 for bit in (K.CODE_SHOULDER, K.CODE_ELBOW, K.CODE_WRIST, K.CODE_BEND)]
    return Config(*sign)


def _code(robot: Robot, q: Array) -> int | None:
    """The configuration code of q (n,): the code of the root of fk(q) that is q (modulo 2π)."""
    p = _pack(robot)
    if p is None:
        return None
    rows, _ = roots(robot, fk(robot, q), q, robot.task_mask if p.geometry.covers(robot.task_mask) else p.geometry.rows)
    n = robot.n
    if not len(rows):
        return None
    d = rows[:, :n] - q
    d = np.where(p.rev, (d + math.pi) % (2 * math.pi) - math.pi, d)
    return int(rows[int(np.argmin(np.max(np.abs(d), axis=1))), n + 2])


def label(robot: Robot, q: Array) -> str:
    """The configuration label of q (n,) [rad | m] on the robot's closed-form geometry ('' when it has none):
    'righty, elbow up, no flip' (spherical wrist, see ik_geometry.Config), 'righty' / 'lefty' (planar 2R and SCARA:
    (link 1 × link 2) · the positive world axis the joints turn about >= 0 is righty, a right arm's elbow seen from
    that side, e.g. a floor SCARA from above), 'no flip' / 'flip' (a Cartesian arm's 3-axis wrist)."""
    c = _code(robot, np.asarray(q, dtype=np.float64))
    return "" if c is None else code_label(robot, c)


def configuration(robot: Robot, q: object) -> Config:
    """The configuration (shoulder, elbow, wrist signs) of q (6,) [rad] on a 6R spherical-wrist arm.

    The exact sign definitions are in ik_geometry.Config's docstring; Config.label is 'righty, elbow up, no flip',
    Config.fanuc the FANUC letters 'N U T'. Raises ValueError for a robot of another geometry (ik_geometry.detect).
    """
    p = _pack(robot)
    if p is None or p.kind != K.SPHERICAL:
        raise ValueError(f"{robot.name}: configuration() needs a 6R arm with a spherical wrist (axes 4-6 meeting)")
    qa = np.asarray(q, dtype=np.float64)
    if qa.shape != (6,) or not np.all(np.isfinite(qa)):
        raise ValueError(f"{robot.name}: q must be 6 finite joint values [rad], got {qa!r}")
    c = _code(robot, qa)
    assert c is not None  # q's own pose always has q among its roots
    return _config(c)


def limit_break(robot: Robot, q: Array) -> tuple[int, float, float] | None:
    """(j, value, limit) [rad | m] for the first joint j of q (n,) no 2π representative of which is inside its
    limits (value: the representative nearest the range; limit: the bound it passes), or None."""
    for j, joint in enumerate(robot.active_joints):
        lo, hi = robot.qlim[j]
        x = float(q[j])
        if joint.is_revolute and math.isfinite(lo) and math.isfinite(hi):
            # the representative nearest the range
            x = x + 2 * math.pi * round(((lo + hi) / 2 - x) / (2 * math.pi))
        if not lo <= x <= hi:
            return j, x, float(hi if x > hi else lo)
    return None


def limit_reason(robot: Robot, q: Array) -> str:
    """'J3 at 172°, limit 160°' for limit_break(robot, q), in the file's units ('' when q fits its limits)."""
    b = limit_break(robot, q)
    return "" if b is None else limit_text(robot, *b)


def limit_text(robot: Robot, j: int, x: float, bound: float) -> str:
    """'J3 at 172°, limit 160°': joint j at x [rad | m] passes its limit bound [rad | m], in the file's units."""
    joint = robot.active_joints[j]
    scale = robot.q_scale[j]
    unit = robot.units.angle if joint.is_revolute else robot.units.length
    unit = "°" if unit == "deg" else f" {unit}"
    name = joint.name or f"q{j + 1}"
    return f"{name} at {x / scale:.4g}{unit}, limit {bound / scale:.4g}{unit}"


_FLAG_TEXT = (
    (K.FLAG_SHOULDER, "shoulder", "shoulder singular (the wrist centre on axis 1): q1 taken from the reference"),
    (
        K.FLAG_SHOULDER_EDGE,
        "shoulder",
        "shoulder singular (the wrist centre as near axis 1 as the shoulder offset allows): lefty and righty meet",
    ),
    (K.FLAG_WRIST, "wrist", "wrist singular (axis 6 along axis 4): q4 taken from the reference, q4 + q6 fixed"),
    (K.FLAG_ELBOW, "elbow", "elbow singular (the arm stretched or folded): elbow up and elbow down meet"),
)
_SINGULAR = K.FLAG_SHOULDER | K.FLAG_SHOULDER_EDGE | K.FLAG_WRIST | K.FLAG_ELBOW


@lru_cache(maxsize=64)
def flag_warnings(flags: int) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """(kinds ('shoulder', 'wrist', 'elbow'), their warnings) of the singular poses in the kernel's flags."""
    if not flags & _SINGULAR:  # the usual case, at once
        return (), ()
    met = [(kind, text) for bit, kind, text in _FLAG_TEXT if flags & bit]
    return tuple(k for k, _ in met), tuple(t for _, t in met)


def distinct(rows: list[Array], revolute: np.ndarray) -> list[int]:
    """Indices of the rows (each (n,)) that differ from every earlier one by more than C.SAME (modulo 2π on the
    revolute joints)."""
    keep: list[int] = []
    for i, q in enumerate(rows):
        if all(not _same(q, rows[j], revolute) for j in keep):
            keep.append(i)
    return keep


def _same(a: Array, b: Array, revolute: np.ndarray) -> bool:
    d = a - b
    d = np.where(revolute, (d + math.pi) % (2 * math.pi) - math.pi, d)
    return bool(np.max(np.abs(d)) <= C.SAME)
