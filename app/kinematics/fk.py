"""Forward kinematics: T = base · A_1(q_1) · … · A_n(q_n) · tool, and the link frames.

A single configuration goes through a compiled kernel (~1 µs); a batch (N, n) through numpy in chunks, with every
chain constant folded in and its exact zeros skipped (a DH link's constant part is mostly 0 and ±1), which is 3-5×
faster than stacked (N, 4, 4) matmuls.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _kernels
from .chain import Array, CompiledChain, Robot

# Configurations per numpy chunk: large enough to amortise the per-operation overhead, small enough to stay in cache.
CHUNK = 8192

# A 3 × 4 frame held as 12 entries, each a Python float (a constant) or an (N,) array.
Entry = Any


def _packed(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return _pack_cached(robot.compiled)


@lru_cache(maxsize=256)
def _pack_cached(c: CompiledChain) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return _kernels.pack(c)


def _as_q(robot: Robot, q: ArrayLike) -> NDArray[np.float64]:
    qa = np.asarray(q, dtype=np.float64)
    if qa.shape[-1:] != (robot.n,) or qa.ndim > 2:
        raise ValueError(f"{robot.name}: q must have shape ({robot.n},) or (N, {robot.n}), got {qa.shape}")
    return qa


def fk(robot: Robot, q: ArrayLike) -> Array:
    """Tool pose in the world frame [m]: q (n,) -> (4, 4); q (N, n) -> (N, 4, 4). q in [rad | m]."""
    qa = _as_q(robot, q)
    if qa.ndim == 1:
        P, path, BT = _packed(robot)
        out = np.empty((4, 4))
        _kernels.fk_tip(P, path, BT, np.ascontiguousarray(qa), out)
        return out
    return _batch(robot.compiled, qa, np.float64, positions=False)


def fk_positions(robot: Robot, q: ArrayLike, dtype: type = np.float32) -> NDArray[Any]:
    """Tool positions only [m]: q (N, n) -> (N, 3) in `dtype` (float32 by default, the point-cloud path)."""
    qa = _as_q(robot, np.atleast_2d(np.asarray(q)))
    return _batch(robot.compiled, qa, dtype, positions=True)


def fk_frames(robot: Robot, q: ArrayLike) -> Array:
    """[base, frame 1, …, frame nj, tool] [m]: q (n,) -> (nj + 2, 4, 4); q (N, n) -> (N, nj + 2, 4, 4).

    frame i = frame(parent_i) · A_i(q): the toolbox's link frame i (base · A_1 … A_i for a serial chain).
    Standard DH: joint i turns about / slides along z of frame i-1. Modified DH: along z of frame i.
    The last entry is the tool frame, frame(tip) · tool.
    """
    qa = _as_q(robot, q)
    c = robot.compiled
    nj = c.pre.shape[0]
    if qa.ndim == 1:
        P, _, BT = _packed(robot)
        out = np.empty((nj + 2, 4, 4))
        _kernels.fk_all(P, c.parent, BT, np.ascontiguousarray(qa), out)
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
    v = q[:, c.src[i]].astype(dtype, copy=False)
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
        return [
            _lin([(T[4 * r + k], float(tool[k, 3])) for k in range(3)], T[4 * r + 3]) for r in range(3)
        ]
    return _mul_const(T, tool[:3])


def _fill(dst: np.ndarray, entries: list[Entry]) -> None:
    """Write entries into dst (..., k) where k = len(entries); constants broadcast."""
    for j, e in enumerate(entries):
        dst[:, j] = e


def _batch(c: CompiledChain, q: np.ndarray, dtype: type, positions: bool) -> NDArray[Any]:
    N = q.shape[0]
    if positions:
        out = np.empty((N, 3), dtype=dtype)
        for s in range(0, N, CHUNK):
            _fill(out[s : s + CHUNK], _chunk(c, q[s : s + CHUNK], dtype, True))
        return out
    out = np.zeros((N, 4, 4), dtype=dtype)
    flat = out.reshape(N, 16)
    for s in range(0, N, CHUNK):
        _fill(flat[s : s + CHUNK, :12], _chunk(c, q[s : s + CHUNK], dtype, False))
    out[:, 3, 3] = 1.0
    return out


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
