"""Compiled single-configuration kernels (numba): forward kinematics, link frames, geometric Jacobian.

One configuration through numpy's array machinery costs ~100 µs (a few hundred tiny calls); these kernels do the same
work in ~1 µs, which is what IK on every drag event needs. The batch paths stay in numpy (fk.py). They take the chain
packed as compiled.CompiledChain.packed gives it: P (nj, 28), path (k,), BT (2, 4, 4) (layout in compiled.py); fk_pose,
the single fk, takes it as one flat array (CompiledChain.tip): each array argument costs numba's dispatch time.
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import njit


@njit(cache=True, inline="always")
def _mul_const(T, P, i, at):  # pragma: no cover - compiled
    """T (3, 4) <- T · M where M is the 3 × 4 block stored at P[i, at:at+12]."""
    for r in range(3):
        t0, t1, t2, t3 = T[r, 0], T[r, 1], T[r, 2], T[r, 3]
        for c in range(4):
            v = t0 * P[i, at + c] + t1 * P[i, at + 4 + c] + t2 * P[i, at + 8 + c]
            if c == 3:
                v += t3
            T[r, c] = v


@njit(cache=True, inline="always")
def _mul_full(T, M):  # pragma: no cover - compiled
    """T (3, 4) <- T · M for a (4, 4) rigid M."""
    for r in range(3):
        t0, t1, t2, t3 = T[r, 0], T[r, 1], T[r, 2], T[r, 3]
        for c in range(4):
            v = t0 * M[0, c] + t1 * M[1, c] + t2 * M[2, c]
            if c == 3:
                v += t3
            T[r, c] = v


@njit(cache=True, inline="always")
def _motion(T, P, i, q):  # pragma: no cover - compiled
    """T <- T · Rz(v) or T · Tz(v), v the joint value of joint i."""
    v = P[i, 26] * q[int(P[i, 25])] + P[i, 27]
    if P[i, 24] > 0.5:
        for r in range(3):
            T[r, 3] += v * T[r, 2]
    else:
        c = math.cos(v)
        s = math.sin(v)
        for r in range(3):
            x, y = T[r, 0], T[r, 1]
            T[r, 0] = c * x + s * y
            T[r, 1] = c * y - s * x


@njit(cache=True, inline="always")
def link_step(T, P, i, q):  # pragma: no cover - compiled
    """T (3, 4) <- T · A_i(q): joint i's constant part before its motion, the motion, the part after (P's layout in
    compiled.py). Public for the kernels of other floors that evaluate chains of their own (app/collision)."""
    _mul_const(T, P, i, 0)
    _motion(T, P, i, q)
    _mul_const(T, P, i, 12)


@njit(cache=True, inline="always")
def _fk_into(P, path, BT, q, T):  # pragma: no cover - compiled
    """T (3, 4) <- base · Π A_i(q) along path · tool (allocation-free, for kernels that evaluate it in a loop)."""
    for r in range(3):
        for c in range(4):
            T[r, c] = BT[0, r, c]
    for k in range(path.shape[0]):
        link_step(T, P, path[k], q)
    _mul_full(T, BT[1])


@njit(cache=True)
def fk_pose(F, q, out):  # pragma: no cover - compiled
    """out (4, 4) <- base · Π A_i(q) along the path · tool, the chain packed in F (compiled.CompiledChain.tip)."""
    k = int(F[0])
    nj = int(F[1])
    o = 2 + k  # base (3 × 4) at o, tool at o + 12, P from o + 24
    P = F[o + 24 : o + 24 + 28 * nj].reshape((nj, 28))
    for r in range(3):
        for c in range(4):
            out[r, c] = F[o + 4 * r + c]
    for m in range(k):
        link_step(out, P, int(F[2 + m]), q)
    # T · tool, the same operations as _mul_full (the tool's top rows are F[o + 12 : o + 24])
    for r in range(3):
        t0, t1, t2, t3 = out[r, 0], out[r, 1], out[r, 2], out[r, 3]
        for c in range(4):
            v = t0 * F[o + 12 + c] + t1 * F[o + 16 + c] + t2 * F[o + 20 + c]
            if c == 3:
                v += t3
            out[r, c] = v
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@njit(cache=True)
def fk_all(P, parent, BT, q, out):  # pragma: no cover - compiled
    """out[0 : nj + 1] (4, 4) <- base, frame_1 … frame_nj, each frame after its parent's; out[nj + 1] (the tool
    frame) is left to the caller."""
    nj = P.shape[0]
    T = np.empty((3, 4))
    for r in range(4):
        for c in range(4):
            out[0, r, c] = BT[0, r, c]
    for i in range(nj):
        p = parent[i] + 1  # index in out of the parent frame
        for r in range(3):
            for c in range(4):
                T[r, c] = out[p, r, c]
        link_step(T, P, i, q)
        for r in range(3):
            for c in range(4):
                out[i + 1, r, c] = T[r, c]
        out[i + 1, 3, 0] = 0.0
        out[i + 1, 3, 1] = 0.0
        out[i + 1, 3, 2] = 0.0
        out[i + 1, 3, 3] = 1.0


@njit(cache=True, inline="always")
def _jacobian_into(P, path, BT, q, T, axes, orig, J):  # pragma: no cover - compiled
    """T (3, 4) <- fk; J (6, n) <- geometric Jacobian at the tool point in world axes; axes, orig (k, 3) are scratch.

    The allocation-free body of jacobian_world; the IK kernels record axes and origins on a merged chain of their own
    (_ik_kernels._pose) and share _jacobian_cols.
    """
    k = path.shape[0]
    for r in range(3):
        for c in range(4):
            T[r, c] = BT[0, r, c]
    for m in range(k):
        i = path[m]
        _mul_const(T, P, i, 0)
        for r in range(3):
            axes[m, r] = T[r, 2]
            orig[m, r] = T[r, 3]
        _motion(T, P, i, q)
        _mul_const(T, P, i, 12)
    _mul_full(T, BT[1])
    _jacobian_cols(P, path, T, axes, orig, J)


@njit(cache=True, inline="always")
def _jacobian_cols(P, path, T, axes, orig, J):  # pragma: no cover - compiled
    """J (6, n) <- the geometric Jacobian at the tool point of T (3, 4) in world axes, from each path joint's world
    axis and origin before its motion, axes, orig (k, 3) (as _jacobian_into records them)."""
    J[:, :] = 0.0
    px, py, pz = T[0, 3], T[1, 3], T[2, 3]
    for m in range(path.shape[0]):
        i = path[m]
        j = int(P[i, 25])
        w = P[i, 26]
        zx, zy, zz = axes[m, 0], axes[m, 1], axes[m, 2]
        if P[i, 24] > 0.5:
            J[0, j] += w * zx
            J[1, j] += w * zy
            J[2, j] += w * zz
        else:
            dx, dy, dz = px - orig[m, 0], py - orig[m, 1], pz - orig[m, 2]
            J[0, j] += w * (zy * dz - zz * dy)
            J[1, j] += w * (zz * dx - zx * dz)
            J[2, j] += w * (zx * dy - zy * dx)
            J[3, j] += w * zx
            J[4, j] += w * zy
            J[5, j] += w * zz


@njit(cache=True)
def jacobian_world(P, path, BT, q, T_out, J):  # pragma: no cover - compiled
    """J (6, n) <- geometric Jacobian at the tool point in world axes (rows vx vy vz wx wy wz); T_out (4, 4) <- fk.

    Column j sums over the path joints driven by coordinate j (mimic joints add mult × their own column).
    """
    k = path.shape[0]
    axes = np.empty((k, 3))
    orig = np.empty((k, 3))
    T = np.empty((3, 4))
    _jacobian_into(P, path, BT, q, T, axes, orig, J)
    for r in range(3):
        for c in range(4):
            T_out[r, c] = T[r, c]
    T_out[3, 0] = 0.0
    T_out[3, 1] = 0.0
    T_out[3, 2] = 0.0
    T_out[3, 3] = 1.0


@njit(cache=True)
def singular_values(A, out):  # pragma: no cover - compiled
    """out (min(m, n),) <- the singular values of A (m, n), largest first.

    One-sided Jacobi (Hestenes): plane rotations make the rows of A (its columns when m > n) mutually orthogonal;
    their norms are then the singular values, each to high relative accuracy (Demmel & Veselić, SIAM J. Matrix Anal.
    Appl. 13 (1992) 1204). A task Jacobian has at most 6 rows, so a handful of sweeps of at most 15 rotations each.
    """
    U = A.T.copy() if A.shape[0] > A.shape[1] else A.copy()
    k, n = U.shape
    for _ in range(64):
        rotated = False
        for i in range(k - 1):
            for j in range(i + 1, k):
                a = 0.0
                b = 0.0
                c = 0.0
                for col in range(n):
                    a += U[i, col] * U[i, col]
                    b += U[j, col] * U[j, col]
                    c += U[i, col] * U[j, col]
                if abs(c) <= 1e-15 * math.sqrt(a * b):
                    continue  # already orthogonal (or one of them is zero)
                rotated = True
                zeta = (b - a) / (2.0 * c)
                t = (1.0 if zeta >= 0 else -1.0) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                cs = 1.0 / math.sqrt(1.0 + t * t)
                sn = cs * t
                for col in range(n):
                    ui = U[i, col]
                    uj = U[j, col]
                    U[i, col] = cs * ui - sn * uj
                    U[j, col] = sn * ui + cs * uj
        if not rotated:
            break
    for i in range(k):
        s = 0.0
        for col in range(n):
            s += U[i, col] * U[i, col]
        out[i] = math.sqrt(s)
    # largest first, by insertion (k <= 6): numba compiles array.sort and a reversed slice copy in ~10 s
    for i in range(1, k):
        v = out[i]
        j = i - 1
        while j >= 0 and out[j] < v:
            out[j + 1] = out[j]
            j -= 1
        out[j + 1] = v
