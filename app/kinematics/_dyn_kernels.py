"""Compiled dynamics kernels (numba): recursive Newton–Euler, joint-space inertia, Coriolis matrix, forward dynamics.

The chain is packed into one float array `D` (nj, 31), every body in its joint frame J_i: the frame in which joint i
turns about (slides along) z through the origin, attached to the moving side (J_i = frame(parent) · pre_i · M(v_i)).
    D[i, 0:9]   C_R  (3 × 3, row-major) and D[i, 9:12] C_t: J_i relative to J_parent at v = 0 (post_parent · pre_i;
                for a root joint pre_i in the base frame)
    D[i, 12]    1.0 if prismatic    D[i, 13] coordinate src   D[i, 14] mult   D[i, 15] add   D[i, 16] parent
    D[i, 17]    mass m   D[i, 18:21] centre of mass c in J_i   D[i, 21:27] inertia about c in J_i (xx yy zz xy yz xz)
    D[i, 27]    G²·Jm    D[i, 28] G²·B    D[i, 29] |G|·Tc+   D[i, 30] |G|·Tc−
with v_i = mult · q[src] + add; gravity g (3,) is given in the base frame.

The recursion is Luh, Walker & Paul's (J. Dyn. Sys. Meas. Control 102, 1980), written for a tree in the joint frames:
outward, each body's angular velocity ω, angular acceleration ω̇ and the linear acceleration a of its frame origin
(starting from a = −g, so gravity comes for free); inward, the force f and moment n (about the frame origin) each body
needs, summed over its children. The joint torque is n·z (revolute) or f·z (prismatic), plus the drive's
G²·Jm·q̈ + G²·B·q̇ + |G|·Tc±, the toolbox's rne (its Link.friction, subtracted).
"""

from __future__ import annotations

import math

import numpy as np

from ._ik_kernels import _backsolve, _factor
from ._jit import njit

NCOL = 31


@njit(cache=True, inline="always")
def _rne_into(D, g, q, qd, qdd, fric, S, tau):  # pragma: no cover - compiled
    """tau (n,) <- inverse dynamics at (q, qd, qdd) under gravity g (base frame); S (nj, 27) is scratch.

    S[i]: R (0:9, J_i in J_parent, row-major), p (9:12), ω (12:15), ω̇ (15:18), f (18:21), n (21:24), a (24:27),
    all in J_i; f and n start as body i's own and gather its children's on the way in.
    """
    nj = D.shape[0]
    for k in range(tau.shape[0]):
        tau[k] = 0.0
    for i in range(nj):
        src = int(D[i, 13])
        mult = D[i, 14]
        v = mult * q[src] + D[i, 15]
        vd = mult * qd[src]
        vdd = mult * qdd[src]
        # R = C_R · Rz(v) (revolute) or C_R; p = C_t (+ C_R · ez · v for a slide)
        if D[i, 12] > 0.5:
            for r in range(3):
                S[i, 3 * r] = D[i, 3 * r]
                S[i, 3 * r + 1] = D[i, 3 * r + 1]
                S[i, 3 * r + 2] = D[i, 3 * r + 2]
                S[i, 9 + r] = D[i, 9 + r] + D[i, 3 * r + 2] * v
        else:
            c = math.cos(v)
            s = math.sin(v)
            for r in range(3):
                x = D[i, 3 * r]
                y = D[i, 3 * r + 1]
                S[i, 3 * r] = c * x + s * y
                S[i, 3 * r + 1] = c * y - s * x
                S[i, 3 * r + 2] = D[i, 3 * r + 2]
                S[i, 9 + r] = D[i, 9 + r]
        par = int(D[i, 16])
        if par < 0:
            wx = wy = wz = 0.0
            ex = ey = ez = 0.0
            ax, ay, az = -g[0], -g[1], -g[2]
        else:
            wx, wy, wz = S[par, 12], S[par, 13], S[par, 14]
            ex, ey, ez = S[par, 15], S[par, 16], S[par, 17]
            ax, ay, az = S[par, 24], S[par, 25], S[par, 26]
        px, py, pz = S[i, 9], S[i, 10], S[i, 11]
        # acceleration of J_i's origin, in the parent frame: a_p + ω̇_p × p + ω_p × (ω_p × p)
        ux = wy * pz - wz * py
        uy = wz * px - wx * pz
        uz = wx * py - wy * px
        ax += ey * pz - ez * py + wy * uz - wz * uy
        ay += ez * px - ex * pz + wz * ux - wx * uz
        az += ex * py - ey * px + wx * uy - wy * ux
        # into J_i: Rᵀ · (...)
        w0 = S[i, 0] * wx + S[i, 3] * wy + S[i, 6] * wz
        w1 = S[i, 1] * wx + S[i, 4] * wy + S[i, 7] * wz
        w2 = S[i, 2] * wx + S[i, 5] * wy + S[i, 8] * wz
        e0 = S[i, 0] * ex + S[i, 3] * ey + S[i, 6] * ez
        e1 = S[i, 1] * ex + S[i, 4] * ey + S[i, 7] * ez
        e2 = S[i, 2] * ex + S[i, 5] * ey + S[i, 8] * ez
        a0 = S[i, 0] * ax + S[i, 3] * ay + S[i, 6] * az
        a1 = S[i, 1] * ax + S[i, 4] * ay + S[i, 7] * az
        a2 = S[i, 2] * ax + S[i, 5] * ay + S[i, 8] * az
        if D[i, 12] > 0.5:
            # a slide: + 2 ω × ez·q̇ + ez·q̈ (Coriolis and the joint's own acceleration)
            a0 += 2.0 * w1 * vd
            a1 -= 2.0 * w0 * vd
            a2 += vdd
        else:
            # a turn: ω̇ += (Rᵀω_p) × ez·q̇ + ez·q̈, ω += ez·q̇
            e0 += w1 * vd
            e1 -= w0 * vd
            e2 += vdd
            w2 += vd
        S[i, 12], S[i, 13], S[i, 14] = w0, w1, w2
        S[i, 15], S[i, 16], S[i, 17] = e0, e1, e2
        S[i, 24], S[i, 25], S[i, 26] = a0, a1, a2
        # the body: F = m (a + ω̇ × c + ω × (ω × c)), N = I ω̇ + ω × I ω, moment about J_i: N + c × F
        m = D[i, 17]
        cx, cy, cz = D[i, 18], D[i, 19], D[i, 20]
        ux = w1 * cz - w2 * cy
        uy = w2 * cx - w0 * cz
        uz = w0 * cy - w1 * cx
        fx = m * (a0 + e1 * cz - e2 * cy + w1 * uz - w2 * uy)
        fy = m * (a1 + e2 * cx - e0 * cz + w2 * ux - w0 * uz)
        fz = m * (a2 + e0 * cy - e1 * cx + w0 * uy - w1 * ux)
        Ixx, Iyy, Izz, Ixy, Iyz, Ixz = D[i, 21], D[i, 22], D[i, 23], D[i, 24], D[i, 25], D[i, 26]
        l0 = Ixx * w0 + Ixy * w1 + Ixz * w2
        l1 = Ixy * w0 + Iyy * w1 + Iyz * w2
        l2 = Ixz * w0 + Iyz * w1 + Izz * w2
        S[i, 18] = fx
        S[i, 19] = fy
        S[i, 20] = fz
        S[i, 21] = Ixx * e0 + Ixy * e1 + Ixz * e2 + w1 * l2 - w2 * l1 + cy * fz - cz * fy
        S[i, 22] = Ixy * e0 + Iyy * e1 + Iyz * e2 + w2 * l0 - w0 * l2 + cz * fx - cx * fz
        S[i, 23] = Ixz * e0 + Iyz * e1 + Izz * e2 + w0 * l1 - w1 * l0 + cx * fy - cy * fx
    for i in range(nj - 1, -1, -1):
        src = int(D[i, 13])
        mult = D[i, 14]
        vd = mult * qd[src]
        t = S[i, 20] if D[i, 12] > 0.5 else S[i, 23]
        t += D[i, 27] * mult * qdd[src]
        if fric:
            t += D[i, 28] * vd
            if vd > 0.0:
                t += D[i, 29]
            elif vd < 0.0:
                t += D[i, 30]
        tau[src] += mult * t
        par = int(D[i, 16])
        if par >= 0:
            fx, fy, fz = S[i, 18], S[i, 19], S[i, 20]
            nx, ny, nz = S[i, 21], S[i, 22], S[i, 23]
            # R · f, R · n + p × (R · f), into the parent's sums
            gx = S[i, 0] * fx + S[i, 1] * fy + S[i, 2] * fz
            gy = S[i, 3] * fx + S[i, 4] * fy + S[i, 5] * fz
            gz = S[i, 6] * fx + S[i, 7] * fy + S[i, 8] * fz
            px, py, pz = S[i, 9], S[i, 10], S[i, 11]
            S[par, 18] += gx
            S[par, 19] += gy
            S[par, 20] += gz
            S[par, 21] += S[i, 0] * nx + S[i, 1] * ny + S[i, 2] * nz + py * gz - pz * gy
            S[par, 22] += S[i, 3] * nx + S[i, 4] * ny + S[i, 5] * nz + pz * gx - px * gz
            S[par, 23] += S[i, 6] * nx + S[i, 7] * ny + S[i, 8] * nz + px * gy - py * gx


@njit(cache=True)
def rne(D, g, q, qd, qdd, fric, tau):  # pragma: no cover - compiled
    """tau (n,) <- inverse dynamics of one configuration (see the module docstring)."""
    S = np.empty((D.shape[0], 27))
    _rne_into(D, g, q, qd, qdd, fric, S, tau)


@njit(cache=True, nogil=True)
def rne_range(D, g, q, qd, qdd, fric, tau, lo, hi):  # pragma: no cover - compiled
    """tau[k] <- inverse dynamics of rows lo <= k < hi of q, qd, qdd (N, n); releases the GIL (_threads.run_chunks)."""
    S = np.empty((D.shape[0], 27))
    for k in range(lo, hi):
        _rne_into(D, g, q[k], qd[k], qdd[k], fric, S, tau[k])


@njit(cache=True, inline="always")
def _inertia_into(D, q, S, zero, e, col, M):  # pragma: no cover - compiled
    """M (n, n) <- the joint-space inertia at q: column j is rne(q, 0, e_j) without gravity or friction."""
    n = M.shape[0]
    for j in range(n):
        e[j] = 1.0
        _rne_into(D, zero, q, zero, e, False, S, col)
        e[j] = 0.0
        for r in range(n):
            M[r, j] = col[r]
    for r in range(n):  # exact symmetry (the columns agree to rounding)
        for c in range(r + 1, n):
            s = 0.5 * (M[r, c] + M[c, r])
            M[r, c] = s
            M[c, r] = s


@njit(cache=True)
def inertia(D, q, M):  # pragma: no cover - compiled
    """M (n, n) <- the joint-space inertia at q (motor inertias G²·Jm on the diagonal)."""
    n = M.shape[0]
    S = np.empty((D.shape[0], 27))
    zero = np.zeros(max(n, 3))
    _inertia_into(D, q, S, zero, np.zeros(n), np.empty(n), M)


@njit(cache=True, nogil=True)
def inertia_range(D, q, M, lo, hi):  # pragma: no cover - compiled
    """M[k] (n, n) <- the joint-space inertia at rows lo <= k < hi of q (N, n); releases the GIL."""
    n = M.shape[1]
    S = np.empty((D.shape[0], 27))
    zero = np.zeros(max(n, 3))
    e = np.zeros(n)
    col = np.empty(n)
    for k in range(lo, hi):
        _inertia_into(D, q[k], S, zero, e, col, M[k])


@njit(cache=True)
def coriolis(D, q, qd, C):  # pragma: no cover - compiled
    """C (n, n) <- the Coriolis/centripetal matrix at (q, qd): C · qd = rne(q, qd, 0) without gravity or friction.

    The toolbox's construction: h(q, q̇) = Σ_jk b_jk q̇_j q̇_k is quadratic in q̇, so rne with unit velocities gives
    b_jj (one joint) and 2 b_jk (two joints, minus both diagonals); C[:, k] = Σ_j b_jk q̇_j (b symmetric in j, k), the
    Christoffel form, for which Ṁ − 2C is skew-symmetric.
    """
    n = C.shape[0]
    S = np.empty((D.shape[0], 27))
    zero = np.zeros(max(n, 3))
    u = np.zeros(n)
    col = np.empty(n)
    Csq = np.empty((n, n))
    for j in range(n):
        u[j] = 1.0
        _rne_into(D, zero, q, u, zero, False, S, col)
        u[j] = 0.0
        for r in range(n):
            Csq[r, j] = col[r]
            C[r, j] = col[r] * qd[j]
    for j in range(n):
        for k in range(j + 1, n):
            u[j] = 1.0
            u[k] = 1.0
            _rne_into(D, zero, q, u, zero, False, S, col)
            u[j] = 0.0
            u[k] = 0.0
            for r in range(n):
                b = 0.5 * (col[r] - Csq[r, j] - Csq[r, k])
                C[r, k] += b * qd[j]
                C[r, j] += b * qd[k]


@njit(cache=True, inline="always")
def _accel_into(D, g, q, qd, tau, fric, S, M, V, fixed, out):  # pragma: no cover - compiled
    """out (n,) <- M(q)⁻¹ (tau − rne(q, qd, 0)) by LDLᵀ; False when M(q) is not positive definite (a joint that
    moves no mass). Scratch: S (nj, 27), M (n, n), V (4, max(n, 3)) zeroed, fixed (n,) all False."""
    n = q.shape[0]
    zero = V[0]
    e = V[1, :n]
    col = V[2, :n]
    h = V[3, :n]
    _rne_into(D, g, q, qd, zero, fric, S, h)
    for r in range(n):
        h[r] = tau[r] - h[r]
    _inertia_into(D, q, S, zero, e, col, M)
    inv = col  # free after _inertia_into (e must stay zero): the factor's 1 / D
    _factor(M, 0.0, fixed, M, inv, n)
    for r in range(n):
        if not inv[r] < 1e290:  # _factor's stand-in for a pivot that is not positive (or D below 1e-290)
            return False
    _backsolve(M, inv, h, fixed, out, n)
    return True


@njit(cache=True)
def accel_batch(D, g, q, qd, tau, fric, qdd):  # pragma: no cover - compiled
    """qdd (N, n) <- forward dynamics M(q)⁻¹ (tau − rne(q, qd, 0)) for each row; returns the first row whose inertia is
    not positive definite, or −1."""
    n = q.shape[1]
    S = np.empty((D.shape[0], 27))
    M = np.empty((n, n))
    V = np.zeros((4, max(n, 3)))
    fixed = np.zeros(n, dtype=np.bool_)
    for k in range(q.shape[0]):
        if not _accel_into(D, g, q[k], qd[k], tau[k], fric, S, M, V, fixed, qdd[k]):
            return k
    return -1


@njit(cache=True)
def fall(D, g, q0, qd0, dt, steps, fric, Q, QD, QDD):  # pragma: no cover - compiled
    """Unforced motion (tau = 0) from (q0, qd0) by classical fourth-order Runge–Kutta with step dt [s]: Q, QD, QDD
    (steps + 1, n) <- the states and accelerations at t = 0, dt, …; returns the number of steps done (fewer when the
    inertia stops being positive definite)."""
    n = q0.shape[0]
    S = np.empty((D.shape[0], 27))
    M = np.empty((n, n))
    V = np.zeros((4, max(n, 3)))
    fixed = np.zeros(n, dtype=np.bool_)
    tau = np.zeros(n)
    kq = np.empty((4, n))
    kv = np.empty((4, n))
    qs = np.empty(n)
    vs = np.empty(n)
    a = np.empty(n)
    Q[0] = q0
    QD[0] = qd0
    for step in range(steps + 1):
        for stage in range(4 if step < steps else 1):
            if stage == 0:
                for r in range(n):
                    qs[r] = Q[step, r]
                    vs[r] = QD[step, r]
            else:
                w = dt if stage == 3 else 0.5 * dt
                for r in range(n):
                    qs[r] = Q[step, r] + w * kq[stage - 1, r]
                    vs[r] = QD[step, r] + w * kv[stage - 1, r]
            if not _accel_into(D, g, qs, vs, tau, fric, S, M, V, fixed, a):
                return step
            if stage == 0:
                for r in range(n):
                    QDD[step, r] = a[r]
            for r in range(n):
                kq[stage, r] = vs[r]
                kv[stage, r] = a[r]
        if step < steps:
            for r in range(n):
                Q[step + 1, r] = Q[step, r] + dt / 6.0 * (kq[0, r] + 2.0 * kq[1, r] + 2.0 * kq[2, r] + kq[3, r])
                QD[step + 1, r] = QD[step, r] + dt / 6.0 * (kv[0, r] + 2.0 * kv[1, r] + 2.0 * kv[2, r] + kv[3, r])
    return steps
