"""Forward kinematics: T = base · A_1(q_1) · … · A_n(q_n) · tool, and the link frames.

A single configuration goes through a compiled kernel (~1 µs of work, ~2 µs a call from Python); a batch (N, n)
through numpy in chunks, with every chain constant folded in and its exact zeros skipped (a DH link's constant part is
mostly 0 and ±1), which is 3-5× faster than stacked (N, 4, 4) matmuls. fk and fk_positions use the leaner evaluator
below (_eval_chunk: half-angle tan for float64 sin/cos, signed entries, in-place sums, only the entries the output
needs); fk_frames and workspace.batch_jacobian use the plain 12-entry helpers (_link, _mul_const, _motion).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _kernels
from ._jit import kernel_array
from .chain import Array, Robot
from .compiled import CompiledChain

# Configurations per numpy chunk (float64; a float32 chunk holds twice as many, the same bytes): large enough to
# amortise the per-operation overhead, small enough to stay in cache. 16384 measured best for the batch evaluator on
# this VM (8192: ~15% slower in float64, ~30% in float32; 32768: slower again in float64).
CHUNK = 16384

# A 3 × 4 frame held as 12 entries, each a Python float (a constant) or an (N,) array.
Entry = Any


def packed(robot: Robot) -> tuple[Array, NDArray[np.int64], Array]:
    """The robot's chain as the compiled kernels take it: (P (nj, 28), path (k,), BT (2, 4, 4)), see compiled.py."""
    return robot.compiled.packed


def as_q(robot: Robot, q: ArrayLike) -> NDArray[np.float64]:
    """q as float64 (n,) or (N, n) [rad | m]; ValueError naming the robot and the shapes allowed otherwise."""
    qa = np.asarray(q, dtype=np.float64)
    if qa.shape[-1:] != (robot.n,) or qa.ndim > 2:
        raise ValueError(f"{robot.name}: q must have shape ({robot.n},) or (N, {robot.n}), got {qa.shape}")
    return qa


_F64 = np.dtype(np.float64)


def fk(robot: Robot, q: ArrayLike) -> Array:
    """Tool pose in the world frame [m]: q (n,) -> (4, 4); q (N, n) -> (N, 4, 4). q in [rad | m]."""
    c = robot.compiled
    # The per-call cost every IK step, jog step and readout pays: q already the kernel's one array type (float64,
    # aligned, C-contiguous, writable: flags.carray) and of shape (n,) goes straight to the kernel.
    if type(q) is np.ndarray and q.dtype is _F64 and q.shape == c.q_shape and q.flags.carray:
        out = np.empty((4, 4))
        _kernels.fk_pose(c.tip, q, out)
        return out
    qa = as_q(robot, q)
    if qa.ndim == 1:
        out = np.empty((4, 4))
        _kernels.fk_pose(c.tip, kernel_array(qa), out)
        return out
    return _batch(c, qa, np.float64, positions=False)


def fk_positions(robot: Robot, q: ArrayLike, dtype: type = np.float32) -> NDArray[Any]:
    """Tool positions only [m]: q (N, n) -> (N, 3) in `dtype` (float32 by default, the point-cloud path)."""
    qa = as_q(robot, np.atleast_2d(np.asarray(q)))
    return _batch(robot.compiled, qa, dtype, positions=True)


def fk_frames(robot: Robot, q: ArrayLike) -> Array:
    """[base, frame 1, …, frame nj, tool] [m]: q (n,) -> (nj + 2, 4, 4); q (N, n) -> (N, nj + 2, 4, 4).

    frame i = frame(parent_i) · A_i(q): the toolbox's link frame i (base · A_1 … A_i for a serial chain).
    Standard DH: joint i turns about / slides along z of frame i-1. Modified DH: along z of frame i.
    The last entry is the tool frame, frame(tip) · tool.
    """
    qa = as_q(robot, q)
    c = robot.compiled
    nj = c.pre.shape[0]
    if qa.ndim == 1:
        P, _, BT = packed(robot)
        out = np.empty((nj + 2, 4, 4))
        _kernels.fk_all(P, c.parent, BT, kernel_array(qa), out)
        out[nj + 1] = out[robot.tip + 1] @ c.tool
        return out
    out = np.empty((qa.shape[0], nj + 2, 4, 4))
    for s in range(0, qa.shape[0], CHUNK):
        out[s : s + CHUNK] = _frames_chunk(c, qa[s : s + CHUNK], robot.tip)
    return out


# --- batch evaluation over 12 entries -------------------------------------------------------------------------
def _lin(pairs: list[tuple[Entry, float]], const: Entry = 0.0) -> Entry:
    """Σ entry · k + const, skipping k == 0 and folding constants (no multiply for k == ±1)."""
    acc: Entry = const
    for e, k in pairs:
        if k == 0.0 or (isinstance(e, float) and e == 0.0):
            continue
        term = e if k == 1.0 else (-e if k == -1.0 else e * k)
        if isinstance(acc, float) and acc == 0.0:
            acc = term
        else:
            acc = acc + term
    return acc


def _mul_const(T: list[Entry], M: np.ndarray) -> list[Entry]:
    """T · M for T as 12 entries (row-major 3 × 4) and M a constant (3, 4)."""
    if np.array_equal(M, _EYE34):
        return T
    out: list[Entry] = []
    for r in range(3):
        row = T[4 * r : 4 * r + 4]
        for col in range(4):
            pairs = [(row[k], float(M[k, col])) for k in range(3)]
            out.append(_lin(pairs, row[3] if col == 3 else 0.0))
    return out


def _motion(T: list[Entry], prismatic: bool, v: np.ndarray) -> list[Entry]:
    """T · Tz(v) or T · Rz(v) for v (N,)."""
    out = list(T)
    if prismatic:
        for r in range(3):
            out[4 * r + 3] = _lin([(v * T[4 * r + 2], 1.0)], T[4 * r + 3]) if not _zero(T[4 * r + 2]) else T[4 * r + 3]
        return out
    c, s = np.cos(v), np.sin(v)
    for r in range(3):
        x, y = T[4 * r], T[4 * r + 1]
        out[4 * r] = _lin([(_prod(x, c), 1.0), (_prod(y, s), 1.0)])
        out[4 * r + 1] = _lin([(_prod(y, c), 1.0), (_prod(x, s), -1.0)])
    return out


def _zero(e: Entry) -> bool:
    return isinstance(e, float) and e == 0.0


def _prod(e: Entry, a: np.ndarray) -> Entry:
    if _zero(e):
        return 0.0
    if isinstance(e, float):
        return a if e == 1.0 else (-a if e == -1.0 else a * e)
    return e * a


_EYE34 = np.eye(4)[:3]


def _start(M: np.ndarray, dtype: type) -> list[Entry]:
    return [float(dtype(x)) for x in np.asarray(M)[:3].ravel()]


def _values(c: CompiledChain, q: np.ndarray, i: int, dtype: type) -> np.ndarray:
    v: np.ndarray = q[:, c.src[i]].astype(dtype, copy=False)
    if c.mult[i] != 1.0:
        v = v * dtype(c.mult[i])
    if c.add[i] != 0.0:
        v = v + dtype(c.add[i])
    return v


def _link(c: CompiledChain, T: list[Entry], i: int, q: np.ndarray, dtype: type) -> list[Entry]:
    T = _mul_const(T, c.pre[i].astype(dtype).astype(np.float64))
    T = _motion(T, bool(c.prismatic[i]), _values(c, q, i, dtype))
    return _mul_const(T, c.post[i].astype(dtype).astype(np.float64))


def _chunk(c: CompiledChain, q: np.ndarray, dtype: type, positions: bool) -> list[Entry]:
    T = _start(c.base, dtype)
    for i in c.path:
        T = _link(c, T, int(i), q, dtype)
    tool = c.tool.astype(dtype).astype(np.float64)
    if positions:
        return [_lin([(T[4 * r + k], float(tool[k, 3])) for k in range(3)], T[4 * r + 3]) for r in range(3)]
    return _mul_const(T, tool[:3])


def _fill(dst: np.ndarray, entries: list[Entry]) -> None:
    """Write entries into dst (..., k) where k = len(entries); constants broadcast."""
    for j, e in enumerate(entries):
        dst[:, j] = e


def _batch(c: CompiledChain, q: np.ndarray, dtype: type, positions: bool) -> NDArray[Any]:
    N = q.shape[0]
    plan = _plan(c, np.dtype(dtype), positions)
    step = CHUNK * 8 // np.dtype(dtype).itemsize
    # Each chunk is written entry by entry into a (k, j) buffer whose columns are contiguous, then copied into the
    # output in one pass: 12 strided passes straight into a large (N, 4, 4) array cost more than the arithmetic.
    k = 3 if positions else 12
    buf = np.empty((k, min(N, step)), dtype=dtype)
    if positions:
        out: np.ndarray = np.empty((N, 3), dtype=dtype)
        flat = out
    else:
        out = np.zeros((N, 4, 4), dtype=dtype)
        flat = out.reshape(N, 16)
        out[:, 3, 3] = 1.0
    for s in range(0, N, step):
        qs = q[s : s + step]
        dst = buf[:, : qs.shape[0]].T
        _eval_chunk(plan, qs, dst, dtype)
        flat[s : s + qs.shape[0], :k] = dst
    return out


# --- the fast batch evaluator ------------------------------------------------------------------------------------
# fk and fk_positions walk the same 12-entry frames as above, with three savings measured on this 2-core VM
# (docs/benchmarks.md): (1) float64 sin and cos come from one tan of the half angle, t = tan(v/2), cos v = 2/(1+t²) − 1,
# sin v = t · 2/(1+t²): numpy's float64 sin and cos are scalar libm calls (~11 ns an element each here) while its tan
# is vectorised (~1.3 ns), and the identities cost four cheap operations (absolute error ~1e-16, checked against
# np.sin/np.cos in tests/kinematics/test_fk.py); (2) an entry is an array with a sign, so the ±1 permutations that
# DH frames are made of cost nothing, and sums are accumulated in place into temporaries that nobody else holds;
# (3) entries that the output does not depend on are never computed (positions need the translation column only, so
# e.g. the last joint's rotation is skipped).
# An entry here is a float constant or a _Term.


class _Term(NamedTuple):
    """sign · a, where a (N,) is owned (a temporary nothing else refers to: may be overwritten) or borrowed."""

    a: np.ndarray
    sign: float
    owned: bool


E2 = Any  # float | _Term


class _Step(NamedTuple):
    kind: str  # "const": T · M; "rot": T · Rz(v); "slide": T · Tz(v), v = mult · q[src] + add
    M: np.ndarray | None  # (3, 4) for "const"
    src: int
    mult: float
    add: float
    need: tuple[bool, ...]  # which of the 12 output entries anything downstream uses


_Plan = tuple[list[float], list[_Step], tuple[float, ...]]


def _deps(kind: str, M: np.ndarray | None, j: int) -> list[int]:
    """Input entries (row-major 3 × 4) that output entry j of a step depends on."""
    r, col = divmod(j, 4)
    if kind == "const":
        assert M is not None
        deps = [4 * r + k for k in range(3) if M[k, col] != 0.0]
        return [*deps, 4 * r + 3] if col == 3 else deps
    if kind == "rot" and col < 2:
        return [4 * r, 4 * r + 1]
    if kind == "slide" and col == 3:
        return [4 * r + 2, 4 * r + 3]
    return [j]


@lru_cache(maxsize=256)
def _plan(c: CompiledChain, dtype: np.dtype, positions: bool) -> _Plan:
    """(base entries, the steps with what each must compute, the tool's translation for the positions output)."""

    def cast(M: np.ndarray) -> np.ndarray:  # constants rounded to dtype, as the numbers the dtype path computes with
        return np.asarray(M)[:3].astype(dtype).astype(np.float64)

    raw: list[tuple[str, np.ndarray | None, int]] = []
    for i in c.path:
        i = int(i)
        if not np.array_equal(c.pre[i], _EYE34):
            raw.append(("const", cast(c.pre[i]), i))
        raw.append(("slide" if c.prismatic[i] else "rot", None, i))
        if not np.array_equal(c.post[i], _EYE34):
            raw.append(("const", cast(c.post[i]), i))
    tool = cast(c.tool)
    if positions:  # p_r = Σ_k T[r, k] · tool[k, 3] + T[r, 3]
        need = {4 * r + k for r in range(3) for k in range(3) if tool[k, 3] != 0.0} | {3, 7, 11}
    else:
        if not np.array_equal(tool, _EYE34):
            raw.append(("const", tool, -1))
        need = set(range(12))
    steps: list[_Step] = []
    for kind, M, i in reversed(raw):
        src, mult, add = (int(c.src[i]), float(c.mult[i]), float(c.add[i])) if i >= 0 else (0, 1.0, 0.0)
        steps.append(_Step(kind, M, src, mult, add, tuple(j in need for j in range(12))))
        need = {d for j in need for d in _deps(kind, M, j)}
    steps.reverse()
    base = [float(dtype.type(x)) if j in need else 0.0 for j, x in enumerate(np.asarray(c.base)[:3].ravel())]
    return base, steps, tuple(float(x) for x in tool[:, 3])


def _combo(terms: list[tuple[E2, float]], const: float = 0.0) -> E2:
    """Σ k · entry + const as one entry: constants folded, ±1 factors kept as signs, sums built in place."""
    arrs: list[tuple[np.ndarray, float, bool]] = []
    for e, k in terms:
        if k == 0.0:
            continue
        if isinstance(e, _Term):
            arrs.append((e.a, k * e.sign, e.owned))
        elif e != 0.0:
            const += k * e
    if not arrs:
        return const
    if len(arrs) == 1 and const == 0.0 and abs(arrs[0][1]) == 1.0:
        return _Term(*arrs[0])
    sign = -1.0 if all(k < 0.0 for _, k, _ in arrs) else 1.0
    # accumulate into an owned temporary when there is one (with factor 1 best), so no new array is needed
    arrs.sort(key=lambda t: (not t[2], t[1] * sign != 1.0))
    acc: np.ndarray | None = None
    pending: tuple[np.ndarray, float] | None = None  # a borrowed first term, combined with the next one
    for a, k, owned in arrs:
        k *= sign
        if acc is None and pending is None:
            if owned:
                acc = a
                if k != 1.0:
                    acc *= k
            else:
                pending = (a, k)
            continue
        if acc is None:
            assert pending is not None
            a0, k0 = pending
            if k0 != 1.0:
                acc = a0 * k0
            elif k == 1.0:
                acc = a0 + a
                continue
            elif k == -1.0:
                acc = a0 - a
                continue
            else:
                acc = a * k
                acc += a0
                continue
        if k == 1.0:
            acc += a
        elif k == -1.0:
            acc -= a
        else:
            acc += a * k
    if acc is None:
        assert pending is not None
        a0, k0 = pending
        acc = a0 * k0 if k0 != 1.0 else a0 + const * sign
        if k0 != 1.0 and const != 0.0:
            acc += const * sign
    elif const != 0.0:
        acc += const * sign
    return _Term(acc, sign, True)


def _times(e: E2, v: np.ndarray) -> E2:
    """e · v for an entry e and an array v."""
    if isinstance(e, _Term):
        return _Term(e.a * v, e.sign, True)
    if e == 0.0:
        return 0.0
    return _Term(v, e, False) if abs(e) == 1.0 else _Term(v * e, 1.0, True)


def _borrowed(e: E2) -> E2:
    return e._replace(owned=False) if isinstance(e, _Term) and e.owned else e


def _sincos(qT: np.ndarray, st: _Step, f64: bool) -> tuple[np.ndarray, np.ndarray]:
    if not f64:
        v = _joint_value(qT, st)
        return np.cos(v), np.sin(v)
    # half angle: (mult · q + add) / 2 computed as q · (mult / 2) + add / 2, exactly the same number
    h = qT[st.src] * (0.5 * st.mult)
    if st.add != 0.0:
        h += 0.5 * st.add
    t = np.tan(h, out=h)
    w = t * t
    w += 1.0
    np.divide(2.0, w, out=w)  # 2 / (1 + t²)
    np.multiply(t, w, out=t)  # sin v = 2t / (1 + t²)
    w -= 1.0  # cos v = 2 / (1 + t²) − 1
    return w, t


def _joint_value(qT: np.ndarray, st: _Step) -> np.ndarray:
    v = qT[st.src]
    dt = v.dtype.type
    if st.mult != 1.0:
        v = v * dt(st.mult)
    if st.add != 0.0:
        v = v + dt(st.add)
    return v


def _eval_chunk(plan: _Plan, q: np.ndarray, dst: np.ndarray, dtype: type) -> None:
    """dst (k, 12) <- the 12 frame entries of base · Π A_i · tool, or (k, 3) <- the tool positions, for q (k, n)."""
    base, steps, tool_t = plan
    f64 = np.dtype(dtype) == np.float64
    qT = q.T.astype(dtype, order="C")  # (n, k): each coordinate contiguous
    T: list[E2] = list(base)
    for st in steps:
        need = st.need
        out = list(T)
        if st.kind == "const":
            M = st.M
            assert M is not None
            for r in range(3):
                row = T[4 * r : 4 * r + 4]
                # an owned entry that two outputs read must not be accumulated into
                for k in range(4):
                    cols = [col for col in range(4) if need[4 * r + col] and (M[k, col] != 0.0 if k < 3 else col == 3)]
                    if len(cols) > 1:
                        row[k] = _borrowed(row[k])
                for col in range(4):
                    terms = [(row[k], float(M[k, col])) for k in range(3)]
                    if col == 3:
                        terms.append((row[3], 1.0))
                    out[4 * r + col] = _combo(terms) if need[4 * r + col] else 0.0
        elif st.kind == "rot":
            if not any(need[4 * r + col] for r in range(3) for col in (0, 1)):
                continue
            c, s = _sincos(qT, st, f64)
            for r in range(3):
                x, y = T[4 * r], T[4 * r + 1]
                if need[4 * r]:
                    out[4 * r] = _combo([(_times(x, c), 1.0), (_times(y, s), 1.0)])
                if need[4 * r + 1]:
                    out[4 * r + 1] = _combo([(_times(y, c), 1.0), (_times(x, s), -1.0)])
                if not need[4 * r]:
                    out[4 * r] = 0.0
                if not need[4 * r + 1]:
                    out[4 * r + 1] = 0.0
        else:
            v = _joint_value(qT, st)
            for r in range(3):
                if need[4 * r + 3]:
                    out[4 * r + 3] = _combo([(T[4 * r + 3], 1.0), (_times(T[4 * r + 2], v), 1.0)])
        T = out
    if dst.shape[1] == 3:
        for r in range(3):
            _put(dst, r, _combo([(T[4 * r + k], tool_t[k]) for k in range(3)] + [(T[4 * r + 3], 1.0)]))
        return
    for j in range(12):
        _put(dst, j, T[j])


def _put(dst: np.ndarray, j: int, e: E2) -> None:
    if not isinstance(e, _Term):
        dst[:, j] = e
    elif e.sign == 1.0:
        dst[:, j] = e.a
    else:
        np.negative(e.a, out=dst[:, j])


def _frames_chunk(c: CompiledChain, q: np.ndarray, tip: int) -> np.ndarray:
    nj = c.pre.shape[0]
    out = np.zeros((q.shape[0], nj + 2, 4, 4))
    out[:, :, 3, 3] = 1.0
    frames: list[list[Entry]] = []
    base = _start(c.base, np.float64)
    out[:, 0] = c.base
    tmp = np.empty((q.shape[0], 12))
    for i in range(nj):
        parent = base if c.parent[i] < 0 else frames[c.parent[i]]
        T = _link(c, parent, i, q, np.float64)
        frames.append(T)
        _fill(tmp, T)
        out[:, i + 1, :3, :] = tmp.reshape(-1, 3, 4)
    out[:, nj + 1] = out[:, tip + 1] @ c.tool
    return out
