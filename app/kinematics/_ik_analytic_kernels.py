"""Compiled closed-form IK (numba): every root of the geometries of ik_geometry.py, each verified by fk.

One call returns all candidate solutions of a target (up to MAX_ROOTS rows of out: q (n,), position error [m],
rotation error [rad] over the mask's rows) and a bit set of what it met (FLAG_*). ik_analytic.py expands them by 2π
within the limits, labels and orders them.

The constants are the ones ik_geometry.Geometry holds (T = C_0 · M_1(v_1) · C_1 · … · M_n(v_n) · C_n, v = q + add):
    kind SPHERICAL: G = C (7, 4, 4); vec[0:3] the wrist centre in joint 4's moving frame, vec[3:6] in joint 6's.
    kind PARALLEL:  G = D (r + 1, 4, 4), the revolute-only chain (prismatic joints at v = 0); idx[0:r] the revolute
                    coordinates, idx[r] the prismatic one or -1; idx[r + 1] = r.
    kind CARTESIAN: G = C (n + 1, 4, 4) with joints 1-3 prismatic, then one or three revolute joints.
    vec[6:9]: see _spherical and _parallel; vec[9]: the wrist's sign (+1 or -1), "no flip" where bend · vec[9] >= 0
    (bend: see _wrist; ik_analytic._wrist_sign).
Every root comes from one equation A·cos θ + B·sin θ = C (_roots): two roots, a double root (clamped when |C| exceeds
√(A² + B²) by less than _CLAMP, a pose on the boundary), or none: then FLAG_BEYOND is set when the excess is beyond
_PROOF, which proves the target unreachable (the geometry's constants are exact), else FLAG_NEAR.
The finders call no cos or sin: a root's cos and sin come from its equation's terms (_roots), an angle that is the
difference of two azimuths gets them from the two directions (_diff_cs), and the classic wrist's second root is its
first turned by half turns (_wrist); they are cos and sin of the root to a few units in the last place, and the fk
checks take them (roots_into, fk_resume). On the Puma that left 33 -> 25 atan2 and ~26 -> 0 sincos a target in the
finders, and ~8 sincos fewer in the checks (docs/benchmarks.md, 2026-12-18, session 9).

The root finders _spherical, _parallel, _cartesian are compiled functions of their own (`@njit(cache=True)`), not
`inline="always"`: numba's IR inlining of these larger helpers into solve_all cost more than it saved. Measured with
benchmarks/bench_compile.py (2026-12-17, empty cache, CPU seconds on a shared 2-core machine): 99.5 s to compile
solve_all with every helper inlined, 61.7 s without inlining _spherical / _parallel / _cartesian, 40.5 s with no
inlining at all; a warm call on the Puma took 23.8, 23.7 and 13.5 µs (median of 2,000). The small helpers they call
in loops (_wrist, _planar and the ones those call) are inlined: numba counts the references of every array argument
of a function that passes it on to another compiled function (an atomic increment and decrement, each a call, per
argument and call: numba's pruning of those counts cannot see into the callee), so _wrist alone, called for each arm
pose with eight arrays, made ~28 such calls each time. With them inlined, numba's reference counting fell from ~17.5%
to ~9% of the closed form's samples (perf, 2026-12-17 evening, docs/benchmarks.md).

Scratch: numba allocates every np.empty of a kernel on the heap (~75-160 ns each here, with its release), and one
ik_solutions call made ~45 of them. So the root finders write into a workspace the caller allocates once: ws
(WS + k + 1, 4, 4) for a path of k joints, blocks 0 … WS-1 the finders' 4 × 4 matrices and rows of four (vectors of
2 or 3), then fk's frames (fk_resume's W); vs (NV, 16), rows for longer vectors (q, fk's qv (k + 1,), the
error e; a closed form has k = n <= 6). The values computed are the same operations in the same order as with
fresh arrays (the same bits); solve_all allocates a workspace for its callers.
"""

from __future__ import annotations

import math

import numpy as np

from ._ik_kernels import _log_err, _norms
from ._jit import njit
from ._kernels import _fk_into, _mul_const, _mul_full

SPHERICAL = 1
PARALLEL = 2
CARTESIAN = 3
MAX_ROOTS = 8
WS = 11  # workspace blocks of the root finders (module docstring); fk's frames follow
NV = 6  # rows of the vector workspace vs

CODE_SHOULDER = 4  # configuration bits: righty (front)
CODE_ELBOW = 2  # elbow up
CODE_WRIST = 1  # no flip (spherical wrist, Cartesian wrist); righty (parallel)
CODE_BEND = 8  # the wrist bent positively about axis 5 (bend >= 0, see _wrist), whatever "no flip" means
FLAG_BEYOND = 1  # an equation has no real root, by a margin: the target is unreachable
FLAG_NEAR = 2  # no real root, but only by rounding: the numerical solver should try
FLAG_SHOULDER = 4  # the wrist centre on axis 1 (or the 2R's point on its first axis): q1 free, taken from q_ref
FLAG_WRIST = 8  # axis 6 along axis 4: q4 + q6 fixed, q4 taken from q_ref
FLAG_ELBOW = 16  # a double root of the elbow (the arm stretched or folded)
FLAG_SHOULDER_EDGE = 32  # a double root of q1: the wrist centre as near axis 1 as a shoulder offset lets it
_DOUBLE = 64  # _roots: a double root, or two within _TWIN of each other; its caller names the singularity
_TWIN = 1e-7  # [rad] roots φ ± a with sin a below this are flagged _DOUBLE, both returned (rounding: ~1e-8 there)
_CLAMP = 1e-9  # relative excess of |C| treated as a double root
_PROOF = 1e-7  # relative excess of |C| that proves no root
_TINY = 1e-12
_ORTHO = 1e-14  # _wrist's flip: axes orthogonal / along each other to this (0.0 on the classic wrists in robots/)


@njit(cache=True, inline="always")
def _roots(A, B, C, S):  # pragma: no cover - compiled
    """Roots θ of A·cos θ + B·sin θ = C with their cos and sin: (count, flags, θ0, θ1, cos θ0, sin θ0, cos θ1,
    sin θ1); count -1 when A = B = 0 = C (any θ), unused entries 0. θ = φ ± a with φ = atan2(B, A), a = acos(C/R)
    (R = √(A² + B²)), and the cos and sin come from the equation's terms, not from θ: cos φ = A/R, sin φ = B/R,
    cos a = C/R, sin a = √((1 − C/R)(1 + C/R)) (that product, not 1 − (C/R)², keeps sin a accurate near a double
    root; a itself is atan2(sin a, cos a)), so cos θ = cos φ cos a ∓ sin φ sin a and so on. They are cos θ and
    sin θ to a few units in the last place (θ itself is rounded once more), which is all the fk checks that take
    them need (roots_into). flags: FLAG_BEYOND / FLAG_NEAR with no root, _DOUBLE with a double root (clamped: one
    θ) or two within _TWIN. S: R·sin a from other terms of the caller's problem (>= 0), or -1 when it has none.
    Near a double root C/R holds only ~eps/a of a (its distance from 1 is a²/2, known to eps), so a caller that
    knows sin a otherwise passes it: the classic wrist's |sin v5| is the target axis' xy length."""
    R = math.sqrt(A * A + B * B)
    scale = max(R, abs(C), 1.0)
    if R <= _TINY * scale:
        if abs(C) <= _CLAMP * scale:
            return -1, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        return 0, FLAG_BEYOND if abs(C) > _PROOF * scale else FLAG_NEAR, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    c = C / R
    phi = math.atan2(B, A)
    cp = A / R
    sp = B / R
    if S >= 0.0:
        c = max(-1.0, min(1.0, c))
    elif abs(c) > 1.0:
        excess = (abs(c) - 1.0) * R / scale
        if excess > _CLAMP:
            return 0, FLAG_BEYOND if excess > _PROOF else FLAG_NEAR, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if c > 0:
            return 1, _DOUBLE, phi, 0.0, cp, sp, 0.0, 0.0
        return 1, _DOUBLE, phi + math.pi, 0.0, -cp, -sp, 0.0, 0.0
    sa = min(S / R, 1.0) if S >= 0.0 else math.sqrt((1.0 - c) * (1.0 + c))
    a = math.atan2(sa, c)  # θ's bits and the pair's are of one a
    twin = _DOUBLE if sa <= _TWIN else 0
    return 2, twin, phi + a, phi - a, cp * c - sp * sa, sp * c + cp * sa, cp * c + sp * sa, sp * c - cp * sa


@njit(cache=True, inline="always")
def _diff_cs(y0, y1, ry, g0, g1, v):  # pragma: no cover - compiled
    """(cos v, sin v) of v = atan2(y1, y0) − atan2(g1, g0), ry = |(y0, y1)|: from the two directions (products and a
    division: cos v = (y · g)/(|y| |g|), sin v = (y × g)/(|y| |g|)), to a few units in the last place; cos and sin of
    v itself where a direction is too short to have one."""
    d = ry * math.sqrt(g0 * g0 + g1 * g1)
    if not d > 1e-200:
        return math.cos(v), math.sin(v)
    return (y0 * g0 + y1 * g1) / d, (y1 * g0 - y0 * g1) / d


@njit(cache=True)
def _wrap(v):  # pragma: no cover - compiled
    """v [rad] moved into (-π, π]. A |v| <= 3 is returned as it is, without the division: there floor(v/2π + 0.5) is
    0 (its argument lies in [0.02, 0.98]), so the formula gives v − 0.0 = v, bit for bit (−0.0 included)."""
    if -3.0 <= v <= 3.0:
        return v
    w = v - 2.0 * math.pi * math.floor(v / (2.0 * math.pi) + 0.5)
    if w > math.pi:
        w -= 2.0 * math.pi
    elif w <= -math.pi:
        w += 2.0 * math.pi
    return w


@njit(cache=True, inline="always")
def _mrz_cs(A, a, c, s, R, o):  # pragma: no cover - compiled
    """R[o] (4, 4) <- A[a] · Rz(v) for c = cos v, s = sin v. (Matrices here are blocks of (m, 4, 4) arrays named by
    their index, G's or the workspace's: a view of a block costs numba a reference count, module docstring.)"""
    for r in range(4):
        x = A[a, r, 0]
        y = A[a, r, 1]
        R[o, r, 0] = c * x + s * y
        R[o, r, 1] = c * y - s * x
        R[o, r, 2] = A[a, r, 2]
        R[o, r, 3] = A[a, r, 3]


@njit(cache=True, inline="always")
def _mm(A, a, B, b, R, o):  # pragma: no cover - compiled
    """R[o] (4, 4) <- A[a] · B[b] for rigid transforms."""
    for r in range(3):
        for c in range(4):
            s = A[a, r, 0] * B[b, 0, c] + A[a, r, 1] * B[b, 1, c] + A[a, r, 2] * B[b, 2, c]
            if c == 3:
                s += A[a, r, 3]
            R[o, r, c] = s
    R[o, 3, 0] = 0.0
    R[o, 3, 1] = 0.0
    R[o, 3, 2] = 0.0
    R[o, 3, 3] = 1.0


@njit(cache=True, inline="always")
def _inv_apply(T, t, p0, p1, p2):  # pragma: no cover - compiled
    """T[t]⁻¹ · p (3 floats) for a rigid T[t] (4, 4) and a point p (p0, p1, p2)."""
    d0 = p0 - T[t, 0, 3]
    d1 = p1 - T[t, 1, 3]
    d2 = p2 - T[t, 2, 3]
    return (
        T[t, 0, 0] * d0 + T[t, 1, 0] * d1 + T[t, 2, 0] * d2,
        T[t, 0, 1] * d0 + T[t, 1, 1] * d1 + T[t, 2, 1] * d2,
        T[t, 0, 2] * d0 + T[t, 1, 2] * d1 + T[t, 2, 2] * d2,
    )


@njit(cache=True, inline="always")
def _plane(K, k, x0, x1):  # pragma: no cover - compiled
    """(p (2), u1 (2), u2 (2)) of the planar 2R of _planar: K[k] · Rz(v_b) · x has xy p + cos v_b · u1 + sin v_b ·
    u2."""
    p0 = K[k, 0, 3]
    p1 = K[k, 1, 3]
    u10 = K[k, 0, 0] * x0 + K[k, 0, 1] * x1
    u11 = K[k, 1, 0] * x0 + K[k, 1, 1] * x1
    u20 = -K[k, 0, 0] * x1 + K[k, 0, 1] * x0
    u21 = -K[k, 1, 0] * x1 + K[k, 1, 1] * x0
    return p0, p1, u10, u11, u20, u21


@njit(cache=True, inline="always")
def _planar(K, k, x0, x1, y0, y1, R, o):  # pragma: no cover - compiled
    """The planar 2R Rz(v_a) · K[k] · Rz(v_b) · x = y in the xy plane (K[k] maps z to ±z; x, y points given by their
    xy): rows (v_a, v_b, cross) into R[o] (4, 4), cross = (link 1 × link 2) · z, the elbow's side, and (cos v_b,
    sin v_b, cos v_a, sin v_a) into R[o, 2 + row] (_roots', _diff_cs'); returns (count, flags)."""
    p0, p1, u10, u11, u20, u21 = _plane(K, k, x0, x1)
    A = 2.0 * (p0 * u10 + p1 * u11)
    B = 2.0 * (p0 * u20 + p1 * u21)
    C = y0 * y0 + y1 * y1 - p0 * p0 - p1 * p1 - x0 * x0 - x1 * x1
    n, flags, t0, t1, c0, s0, c1, s1 = _roots(A, B, C, -1.0)
    if n <= 0:
        return 0, flags  # n = -1 needs zero-length links, which detection rules out
    ay = math.atan2(y1, y0)
    ry = math.sqrt(y0 * y0 + y1 * y1)
    for j in range(n):
        v_b, c, s = (t0, c0, s0) if j == 0 else (t1, c1, s1)
        g0, g1, cross = _elbow_cs(K, k, x0, x1, c, s)
        v_a = ay - math.atan2(g1, g0)
        R[o, j, 0] = v_a
        R[o, j, 1] = v_b
        R[o, j, 2] = cross
        R[o, 2 + j, 0] = c
        R[o, 2 + j, 1] = s
        R[o, 2 + j, 2], R[o, 2 + j, 3] = _diff_cs(y0, y1, ry, g0, g1, v_a)
    return n, (flags ^ _DOUBLE) | FLAG_ELBOW if flags & _DOUBLE else flags  # the elbow's double root: stretched


@njit(cache=True, inline="always")
def _elbow(K, k, x0, x1, v_b):  # pragma: no cover - compiled
    """(g0, g1, cross) of the planar 2R of _planar at its second joint's value v_b: g the xy of K[k] · Rz(v_b) · x,
    cross = (link 1 × link 2) · z, the elbow's side (the configuration's sign)."""
    return _elbow_cs(K, k, x0, x1, math.cos(v_b), math.sin(v_b))


@njit(cache=True, inline="always")
def _elbow_cs(K, k, x0, x1, c, s):  # pragma: no cover - compiled
    """_elbow at the v_b with c = cos v_b, s = sin v_b."""
    p0, p1, u10, u11, u20, u21 = _plane(K, k, x0, x1)
    g0 = p0 + c * u10 + s * u20
    g1 = p1 + c * u11 + s * u21
    return g0, g1, p0 * (g1 - p1) - p1 * (g0 - p0)


@njit(cache=True, inline="always")
def _wrist(ws, Q, G, v4_ref, o, M, N, C6):  # pragma: no cover - compiled
    """Rz(v4) · K45 · Rz(v5) · K56 · Rz(v6) = ws[Q] (rotations, K45 = G[4], K56 = G[5]): rows (v4, v5, v6, bend)
    into ws[o] (4, 4), bend = ((axis 4 × axis 6) · axis 5), the sign of the wrist's bend, (cos v4, sin v4, cos v5,
    sin v5) into ws[o, 2 + row] and (cos v6, sin v6) into ws[C6, row, 0:2] (each to a few units in the last place,
    without a cos or sin: _roots, _diff_cs, and v6's atan2 arguments over their length); returns (count, flags).
    ws[M], ws[N] scratch. Paden–Kahan subproblem 2 for axis 6's direction, then v6 (Murray, Li & Sastry, A
    Mathematical Introduction to Robotic Manipulation, 1994, sec. 3.3).

    The classic wrist (axis 5 ⊥ axis 4, axis 6 along axis 4 at v5 = 0, both to _ORTHO): its second root is the
    first one flipped, (v4 ± π, v5', v6 ± π) with v5' = −v5 (mod 2π): Rz(π) · K45 · Rz(−v5) · K56 · Rz(π) =
    K45 · Rz(v5) · K56 there (a half turn about axis 4 is one about axis 6 at v5 = 0, and it turns Rz(v5) to Rz(−v5)),
    and _roots' φ is 0 or π (A = ±1, B = 0), so v5' is its second root. Its v4, v6 and their cos and sin are the
    first root's, turned by π (no atan2); not at a wrist singularity (|g_xy| <= 1e-9), where v4 is taken from v4_ref."""
    u0, u1, u2, m0, m1, m2, um = _axes(G)
    x2 = u0 * m1 - u1 * m0  # (u × m) · z; its x and y enter h (_bend)
    g0 = ws[Q, 0, 2]
    g1 = ws[Q, 1, 2]
    g2 = ws[Q, 2, 2]
    gxy = math.sqrt(g0 * g0 + g1 * g1)
    classic = abs(u2) <= _ORTHO and abs(m0) <= _ORTHO and abs(m1) <= _ORTHO
    # the classic wrist's |sin v5| is gxy: from g2 alone a v5 of 4e-6 came 1e-10 rad off, and q4, q6 6e-8 (a FANUC
    # target, whose own q was then not among its solutions to 1e-9)
    k, flags, t0, t1, c0, s0, c1, s1 = _roots(m2 - um * u2, x2, g2 - um * u2, gxy if classic else -1.0)
    flags &= ~_DOUBLE  # v5's double root is axis 6 along axis 4: the wrist singularity, found from g below
    if k <= 0:
        return 0, flags
    ag = math.atan2(g1, g0) if gxy > 1e-12 else 0.0  # axis 6's azimuth in the target: the same for both roots
    flip = gxy > 1e-9 and classic
    for j in range(k):
        v5, c5, s5 = (t0, c0, s0) if j == 0 else (t1, c1, s1)
        h0, h1, bend = _bend_cs(G, c5, s5)
        ws[o, j, 1] = v5
        ws[o, j, 3] = bend
        ws[o, 2 + j, 2] = c5
        ws[o, 2 + j, 3] = s5
        if j == 1 and flip:
            ws[o, 1, 0] = _half_turn(ws[o, 0, 0])
            ws[o, 1, 2] = _half_turn(ws[o, 0, 2])
            ws[o, 3, 0] = -ws[o, 2, 0]
            ws[o, 3, 1] = -ws[o, 2, 1]
            ws[C6, 1, 0] = -ws[C6, 0, 0]
            ws[C6, 1, 1] = -ws[C6, 0, 1]
            continue
        if gxy <= 1e-12:
            v4 = v4_ref
            c4 = math.cos(v4)
            s4 = math.sin(v4)
            flags |= FLAG_WRIST
        else:
            v4 = ag - math.atan2(h1, h0)
            c4, s4 = _diff_cs(g0, g1, gxy, h0, h1, v4)
            if gxy <= 1e-9:
                flags |= FLAG_WRIST
        # N = (Rz(v4) · K45 · Rz(v5) · K56)ᵀ · Q: a rotation about z by v6
        for a in range(3):
            for b in range(4):
                ws[M, a, b] = 1.0 if a == b else 0.0
        ws[M, 0, 0] = c4
        ws[M, 0, 1] = -s4
        ws[M, 1, 0] = s4
        ws[M, 1, 1] = c4
        _mm(ws, M, G, 4, ws, N)
        _mrz_cs(ws, N, c5, s5, ws, M)
        _mm(ws, M, G, 5, ws, N)
        n00 = ws[N, 0, 0] * ws[Q, 0, 0] + ws[N, 1, 0] * ws[Q, 1, 0] + ws[N, 2, 0] * ws[Q, 2, 0]
        n10 = ws[N, 0, 1] * ws[Q, 0, 0] + ws[N, 1, 1] * ws[Q, 1, 0] + ws[N, 2, 1] * ws[Q, 2, 0]
        v6 = math.atan2(n10, n00)
        ws[o, j, 0] = v4
        ws[o, j, 2] = v6
        ws[o, 2 + j, 0] = c4
        ws[o, 2 + j, 1] = s4
        ws[C6, j, 0], ws[C6, j, 1] = _diff_cs(n00, n10, math.sqrt(n00 * n00 + n10 * n10), 1.0, 0.0, v6)  # n / |n|
    return k, flags


@njit(cache=True, inline="always")
def _half_turn(v):  # pragma: no cover - compiled
    """v ± π [rad], the one in (-π, π] for a v in (-2π, 2π)."""
    return v - math.pi if v > 0.0 else v + math.pi


@njit(cache=True, inline="always")
def _axes(G):  # pragma: no cover - compiled
    """(u (3), m (3), u · m) of the wrist of _wrist (K45 = G[4], K56 = G[5]): u = axis 5 in joint 4's moving frame
    (K45's z), m = axis 6 at v5 = 0 (K45 · K56's z)."""
    u0 = G[4, 0, 2]
    u1 = G[4, 1, 2]
    u2 = G[4, 2, 2]
    m0 = G[4, 0, 0] * G[5, 0, 2] + G[4, 0, 1] * G[5, 1, 2] + G[4, 0, 2] * G[5, 2, 2]
    m1 = G[4, 1, 0] * G[5, 0, 2] + G[4, 1, 1] * G[5, 1, 2] + G[4, 1, 2] * G[5, 2, 2]
    m2 = G[4, 2, 0] * G[5, 0, 2] + G[4, 2, 1] * G[5, 1, 2] + G[4, 2, 2] * G[5, 2, 2]
    um = u0 * m0 + u1 * m1 + u2 * m2
    return u0, u1, u2, m0, m1, m2, um


@njit(cache=True)
def _bend(G, v5):  # pragma: no cover - compiled
    """(h0, h1, bend) of the wrist of _wrist at v5: h the xy of axis 6's direction in joint 4's moving frame,
    bend = (axis 4 × axis 6) · axis 5 (its sign: the wrist's configuration)."""
    return _bend_cs(G, math.cos(v5), math.sin(v5))


@njit(cache=True, inline="always")
def _bend_cs(G, c, s):  # pragma: no cover - compiled
    """_bend at the v5 with c = cos v5, s = sin v5."""
    u0, u1, u2, m0, m1, m2, um = _axes(G)
    x0 = u1 * m2 - u2 * m1
    x1 = u2 * m0 - u0 * m2
    h0 = um * u0 + c * (m0 - um * u0) + s * x0
    h1 = um * u1 + c * (m1 - um * u1) + s * x1
    return h0, h1, u1 * h0 - u0 * h1


@njit(cache=True, inline="always")
def _wrist_target(F, f, Tt, E, e, R, o):  # pragma: no cover - compiled
    """R[o] (3 × 3 of it) <- F[f].Rᵀ · R_t · E[e].Rᵀ: the rotation the wrist must make from joint 4's frame F[f] to
    the target."""
    for a in range(3):
        for b in range(3):
            acc = 0.0
            for m in range(3):
                t = Tt[m, 0] * E[e, b, 0] + Tt[m, 1] * E[e, b, 1] + Tt[m, 2] * E[e, b, 2]
                acc += F[f, m, a] * t
            R[o, a, b] = acc


@njit(cache=True, inline="always")
def _centres(G, vec, Tt):  # pragma: no cover - compiled
    """(w (3), x (3)): w the wrist centre of target Tt in joint 1's frame before its motion, x the wrist centre in
    joint 3's moving frame (a constant of the arm): _spherical's points."""
    y0, y1, y2 = _inv_apply(G, 6, vec[3], vec[4], vec[5])  # the wrist centre in the tool frame
    W0 = Tt[0, 0] * y0 + Tt[0, 1] * y1 + Tt[0, 2] * y2 + Tt[0, 3]
    W1 = Tt[1, 0] * y0 + Tt[1, 1] * y1 + Tt[1, 2] * y2 + Tt[1, 3]
    W2 = Tt[2, 0] * y0 + Tt[2, 1] * y1 + Tt[2, 2] * y2 + Tt[2, 3]
    w0, w1, w2 = _inv_apply(G, 0, W0, W1, W2)
    x0 = G[3, 0, 0] * vec[0] + G[3, 0, 1] * vec[1] + G[3, 0, 2] * vec[2] + G[3, 0, 3]
    x1 = G[3, 1, 0] * vec[0] + G[3, 1, 1] * vec[1] + G[3, 1, 2] * vec[2] + G[3, 1, 3]
    x2 = G[3, 2, 0] * vec[0] + G[3, 2, 1] * vec[1] + G[3, 2, 2] * vec[2] + G[3, 2, 3]
    return w0, w1, w2, x0, x1, x2


@njit(cache=True)
def _shoulder(vec, w0, w1, v1):  # pragma: no cover - compiled
    """(z0, z1, front): the xy of the wrist centre (w0, w1 in joint 1's frame) in joint 1's moving frame at v1, and
    whether it lies in front."""
    return _shoulder_cs(vec, w0, w1, math.cos(v1), math.sin(v1))


@njit(cache=True, inline="always")
def _shoulder_cs(vec, w0, w1, c, s):  # pragma: no cover - compiled
    """_shoulder at the v1 with c = cos v1, s = sin v1."""
    z0 = c * w0 + s * w1
    z1 = -s * w0 + c * w1
    return z0, z1, vec[7] * z0 + vec[8] * z1 >= 0.0


# the root finders' workspace blocks (ws, module docstring): 0 and 1 are fk's (roots_into) and rows of points
_PAIR = 2  # _planar's rows
_TRIP = 3  # _wrist's rows
_F = 4
_H = 5
_Q = 6  # the wrist's target rotation
_M = 7
_N = 8
_C6 = 9  # _wrist's cos and sin of v6
_F2 = 10


@njit(cache=True)
def _spherical(G, vec, add, Tt, qref, V, ws):  # pragma: no cover - compiled
    """All (v1 … v6) of a spherical-wrist arm into V[:, 0:6] (MAX_ROOTS, 9+) and their configurations into V[:, 8]
    (CODE_*: see ik_geometry.Config for the signs); returns (count, flags). vec[6] = σ, vec[7:9] the front direction
    (xy in joint 1's moving frame). ws: the workspace (module docstring), its blocks by number and G's by index,
    points as floats: no views (each cost numba a reference count, an atomic increment and decrement; the ~22 this
    made a call were ~0.5 µs, docs/benchmarks.md, session 9). A V of 27 columns or more also gets each root's known
    angles in V[:, 9:27] (roots_into's layout): v1 … v6 with their cos and sin, which the finder has without calling
    cos or sin (_roots, _diff_cs, _wrist), for the root and for fk."""
    flags = 0
    w0, w1, w2, x0, x1, x2 = _centres(G, vec, Tt)
    # axes 2 ∥ 3: W's coordinate along axis 2 is fixed, k = z of K23 · Rz(v3) · x (K12 = G[1], K23 = G[2])
    kz = G[2, 2, 2] * x2 + G[2, 2, 3]
    n0 = G[1, 0, 2]
    n1 = G[1, 1, 2]
    n2 = G[1, 2, 2]
    A = n0 * w0 + n1 * w1
    B = n0 * w1 - n1 * w0
    C = kz + n0 * G[1, 0, 3] + n1 * G[1, 1, 3] + n2 * G[1, 2, 3] - n2 * w2
    k1, f, t0, t1, ca, sa, cb, sb = _roots(A, B, C, -1.0)
    flags |= (f ^ _DOUBLE) | FLAG_SHOULDER_EDGE if f & _DOUBLE else f
    if k1 == -1:
        flags |= FLAG_SHOULDER
        k1 = 1
        t0 = qref[0] + add[0]
        ca = math.cos(t0)
        sa = math.sin(t0)
    count = 0
    trig = V.shape[1] >= 27  # 4n + 3, n = 6
    for i1 in range(max(k1, 0)):
        v1, c1, s1 = (t0, ca, sa) if i1 == 0 else (t1, cb, sb)
        z0, z1, shoulder = _shoulder_cs(vec, w0, w1, c1, s1)
        y0, y1, _ = _inv_apply(G, 1, z0, z1, w2)  # W in joint 2's frame before its motion
        k2, f = _planar(G, 2, x0, x1, y0, y1, ws, _PAIR)
        flags |= f
        if k2 > 0:
            _mrz_cs(G, 0, c1, s1, ws, _F)
            _mm(ws, _F, G, 1, ws, _F2)  # joint 2's frame before its motion, in the world: the same for both elbows
        for i2 in range(k2):
            elbow = (ws[_PAIR, i2, 2] * vec[6] >= 0.0) == shoulder
            v2 = ws[_PAIR, i2, 0]
            v3 = ws[_PAIR, i2, 1]
            c2 = ws[_PAIR, 2 + i2, 2]
            s2 = ws[_PAIR, 2 + i2, 3]
            c3 = ws[_PAIR, 2 + i2, 0]
            s3 = ws[_PAIR, 2 + i2, 1]
            _mrz_cs(ws, _F2, c2, s2, ws, _F)
            _mm(ws, _F, G, 2, ws, _H)
            _mrz_cs(ws, _H, c3, s3, ws, _F)
            _mm(ws, _F, G, 3, ws, _H)  # joint 4's frame before its motion, in the world
            _wrist_target(ws, _H, Tt, G, 6, ws, _Q)
            k3, f = _wrist(ws, _Q, G, qref[3] + add[3], _TRIP, _M, _N, _C6)
            flags |= f
            for i3 in range(k3):
                V[count, 0] = v1
                V[count, 1] = v2
                V[count, 2] = v3
                V[count, 3] = ws[_TRIP, i3, 0]
                V[count, 4] = ws[_TRIP, i3, 1]
                V[count, 5] = ws[_TRIP, i3, 2]
                bend = ws[_TRIP, i3, 3]
                c = (CODE_SHOULDER if shoulder else 0) + (CODE_ELBOW if elbow else 0)
                c += CODE_WRIST if bend * vec[9] >= 0.0 else 0
                c += CODE_BEND if bend >= 0.0 else 0
                V[count, 8] = c
                if trig:
                    _known(V, count, 9, v1, c1, s1)
                    _known(V, count, 12, v2, c2, s2)
                    _known(V, count, 15, v3, c3, s3)
                    _known(V, count, 18, ws[_TRIP, i3, 0], ws[_TRIP, 2 + i3, 0], ws[_TRIP, 2 + i3, 1])
                    _known(V, count, 21, ws[_TRIP, i3, 1], ws[_TRIP, 2 + i3, 2], ws[_TRIP, 2 + i3, 3])
                    _known(V, count, 24, ws[_TRIP, i3, 2], ws[_C6, i3, 0], ws[_C6, i3, 1])
                count += 1
    return count, flags


@njit(cache=True, inline="always")
def _known(V, i, o, v, c, s):  # pragma: no cover - compiled
    """V[i, o : o + 3] <- (v, cos v, sin v): a known angle of root i (roots_into's layout)."""
    V[i, o] = v
    V[i, o + 1] = c
    V[i, o + 2] = s


@njit(cache=True)
def _parallel(G, idx, vec, add, Tt, V, P, path, BT, ws, vs):  # pragma: no cover - compiled
    """All v of a parallel-axis arm (planar 2R / 3R, SCARA) into V[:, 0:n] (MAX_ROOTS, n + 3+), CODE_WRIST in
    V[:, n + 2] where righty (vec[6]: the sign that turns the 2R's cross product into world terms); returns (count,
    flags). ws, vs: the workspace (module docstring)."""
    n = add.shape[0]
    nr = G.shape[0] - 1
    ip = idx[nr]
    flags = 0
    T = ws[6]
    v, q = vs[3], vs[4]
    o0 = Tt[0, 3]
    o1 = Tt[1, 3]
    o2 = Tt[2, 3]
    if nr == 3:
        # the origin of the last revolute joint's frame: org = p_t − R_t · D_3.Rᵀ · D_3.p (D = G)
        t0 = G[3, 0, 0] * G[3, 0, 3] + G[3, 1, 0] * G[3, 1, 3] + G[3, 2, 0] * G[3, 2, 3]
        t1 = G[3, 0, 1] * G[3, 0, 3] + G[3, 1, 1] * G[3, 1, 3] + G[3, 2, 1] * G[3, 2, 3]
        t2 = G[3, 0, 2] * G[3, 0, 3] + G[3, 1, 2] * G[3, 1, 3] + G[3, 2, 2] * G[3, 2, 3]
        o0 -= 0.0 + Tt[0, 0] * t0 + Tt[0, 1] * t1 + Tt[0, 2] * t2
        o1 -= 0.0 + Tt[1, 0] * t0 + Tt[1, 1] * t1 + Tt[1, 2] * t2
        o2 -= 0.0 + Tt[2, 0] * t0 + Tt[2, 1] * t1 + Tt[2, 2] * t2
    y0, y1, _ = _inv_apply(G, 0, o0, o1, o2)
    k, f = _planar(G, 1, G[2, 0, 3], G[2, 1, 3], y0, y1, ws, _PAIR)
    flags |= f
    count = 0
    for j in range(k):
        for a in range(n):
            v[a] = 0.0
        v[idx[0]] = ws[_PAIR, j, 0]
        v[idx[1]] = ws[_PAIR, j, 1]
        if nr == 3:
            _mrz_cs(G, 0, ws[_PAIR, 2 + j, 2], ws[_PAIR, 2 + j, 3], ws, _F)
            _mm(ws, _F, G, 1, ws, _H)
            _mrz_cs(ws, _H, ws[_PAIR, 2 + j, 0], ws[_PAIR, 2 + j, 1], ws, _F)
            _mm(ws, _F, G, 2, ws, _H)
            # Rz(v3) = Hᵀ · R_t · D_3ᵀ
            n00 = 0.0
            n10 = 0.0
            for m in range(3):
                t0 = Tt[m, 0] * G[3, 0, 0] + Tt[m, 1] * G[3, 0, 1] + Tt[m, 2] * G[3, 0, 2]
                n00 += ws[_H, m, 0] * t0
                n10 += ws[_H, m, 1] * t0
            v[idx[2]] = math.atan2(n10, n00)
        if ip >= 0:
            # the prismatic joint moves the tool along the common axis: its value from two fk evaluations
            for a in range(n):
                q[a] = v[a] - add[a]
            q[ip] = -add[ip]
            _fk_into(P, path, BT, q, T)
            d0 = T[0, 3]
            d1 = T[1, 3]
            d2 = T[2, 3]
            q[ip] = 1.0 - add[ip]
            _fk_into(P, path, BT, q, T)
            e0 = T[0, 3] - d0
            e1 = T[1, 3] - d1
            e2 = T[2, 3] - d2
            ee = e0 * e0 + e1 * e1 + e2 * e2
            v[ip] = ((Tt[0, 3] - d0) * e0 + (Tt[1, 3] - d1) * e1 + (Tt[2, 3] - d2) * e2) / ee
        for a in range(n):
            V[count, a] = v[a]
        V[count, n + 2] = CODE_WRIST if ws[_PAIR, j, 2] * vec[6] >= 0.0 else 0
        count += 1
    return count, flags


@njit(cache=True)
def _cartesian(G, vec, add, Tt, qref, V, P, path, BT, ws, vs):  # pragma: no cover - compiled
    """All v of a Cartesian arm (PPP + 1 or 3 revolute joints) into V[:, 0:n] (MAX_ROOTS, n + 3+), CODE_WRIST in
    V[:, n + 2] where the wrist is not flipped (three revolute joints; vec[9] as for a spherical wrist); returns
    (count, flags). ws, vs: the workspace (module docstring)."""
    n = add.shape[0]
    flags = 0
    p0, q = ws[0, 0], vs[3]
    T, D = ws[_PAIR], ws[_F2]
    for a in range(4):
        for b in range(4):
            ws[_F, a, b] = 1.0 if a == b else 0.0
    for j in range(4):
        _mm(ws, _F, G, j, ws, _H)
        for a in range(4):
            for b in range(4):
                ws[_F, a, b] = ws[_H, a, b]
    # F: joint 4's frame before its motion (prismatic joints at v = 0; they do not rotate it)
    _wrist_target(ws, _F, Tt, G, n, ws, _Q)
    if n == 4:
        k = 1
        ws[_TRIP, 0, 0] = math.atan2(ws[_Q, 1, 0], ws[_Q, 0, 0])
    else:
        k, flags = _wrist(ws, _Q, G, qref[3] + add[3], _TRIP, _M, _N, _C6)
    count = 0
    for j in range(k):
        for a in range(3, n):
            q[a] = ws[_TRIP, j, a - 3] - add[a]
        for a in range(3):
            q[a] = -add[a]
        _fk_into(P, path, BT, q, T)
        for r in range(3):
            p0[r] = T[r, 3]
        for c in range(3):
            q[c] += 1.0
            _fk_into(P, path, BT, q, T)
            for r in range(3):
                D[r, c] = T[r, 3] - p0[r]
            q[c] -= 1.0
        # D · v = p_t − p0 by Cramer's rule (D is well conditioned: detection checked the directions)
        b0 = Tt[0, 3] - p0[0]
        b1 = Tt[1, 3] - p0[1]
        b2 = Tt[2, 3] - p0[2]
        det = (
            D[0, 0] * (D[1, 1] * D[2, 2] - D[1, 2] * D[2, 1])
            - D[0, 1] * (D[1, 0] * D[2, 2] - D[1, 2] * D[2, 0])
            + D[0, 2] * (D[1, 0] * D[2, 1] - D[1, 1] * D[2, 0])
        )
        for c in range(3):
            s0 = D[0, c]
            s1 = D[1, c]
            s2 = D[2, c]
            D[0, c] = b0
            D[1, c] = b1
            D[2, c] = b2
            dc = (
                D[0, 0] * (D[1, 1] * D[2, 2] - D[1, 2] * D[2, 1])
                - D[0, 1] * (D[1, 0] * D[2, 2] - D[1, 2] * D[2, 0])
                + D[0, 2] * (D[1, 0] * D[2, 1] - D[1, 1] * D[2, 0])
            )
            D[0, c] = s0
            D[1, c] = s1
            D[2, c] = s2
            V[count, c] = dc / det
        for a in range(3, n):
            V[count, a] = ws[_TRIP, j, a - 3]
        V[count, n + 2] = CODE_WRIST if (n == 6 and ws[_TRIP, j, 3] * vec[9] >= 0.0) else 0
        count += 1
    return count, flags


@njit(cache=True, nogil=True)
def solve_all(kind, G, idx, vec, add, rev, P, path, BT, w, Tt, qref, verify, out):  # pragma: no cover - compiled
    """Every closed-form root of target Tt (4, 4) into out (MAX_ROOTS, n + 3): q (n,) [rad | m] (revolute values in
    (-π, π]), position error [m], rotation error [rad] over the rows of w (6,), the configuration code (CODE_* bits).
    qref (n,) fixes a free joint at a singular pose. verify False leaves the errors at 0 (a caller that verifies only
    the root it picks saves an fk a root). Returns (count, flags). roots_into with a workspace of its own, then the
    fk check of each root."""
    ws = np.empty((WS + path.shape[0] + 1, 4, 4))
    vs = np.empty((NV, 16))
    count, flags = roots_into(kind, G, idx, vec, add, rev, P, path, BT, Tt, qref, out, ws, vs)
    n = add.shape[0]
    known = out.shape[1] >= 4 * n + 3
    T = ws[0]
    e = vs[0]
    q = vs[1]
    qv = vs[2]
    qv[0] = 0.0  # fk_resume holds no frames yet
    W = ws[WS:]
    for i in range(count):
        pe = 0.0
        re = 0.0
        if verify:
            for a in range(n):
                q[a] = out[i, a]
            # the two wrist solutions of an arm pose share joints 1-3; the finder's cos and sin are reused
            fk_resume(P, path, BT, q, W, qv, T, out, i if known else -1, n + 3)
            _log_err(Tt, T, e)
            pe, re, _ = _norms(e, w)
        out[i, n] = pe
        out[i, n + 1] = re
    return count, flags


@njit(cache=True, inline="always")
def roots_into(kind, G, idx, vec, add, rev, P, path, BT, Tt, qref, out, ws, vs):  # pragma: no cover - compiled
    """The roots of solve_all into out (MAX_ROOTS, n + 3+): q (revolute values wrapped into (-π, π]) and the
    configuration code in column n + 2 (the errors are not written), with the workspace ws (WS + k + 1, 4, 4),
    vs (NV, 16) (module docstring). Nothing is allocated and no view made. An out of 4n + 3 columns or more also
    gets each root's known angles: out[i, n + 3 + 3j : n + 6 + 3j] = (v, cos v, sin v), the value of coordinate j's
    joint variable whose cos and sin the finder has (to a few units in the last place, from its own terms: _roots,
    _diff_cs), or NaN where it has none (fk_resume's C: an fk at the root's q takes them where its joint value has
    v's bits, instead of calling cos and sin); else out's other columns are not written."""
    n = add.shape[0]
    if kind == SPHERICAL:
        count, flags = _spherical(G, vec, add, Tt, qref, out, ws)
    elif kind == PARALLEL:
        count, flags = _parallel(G, idx, vec, add, Tt, out, P, path, BT, ws, vs)
    else:
        count, flags = _cartesian(G, vec, add, Tt, qref, out, P, path, BT, ws, vs)
    if out.shape[1] >= 4 * n + 3 and kind != SPHERICAL:
        for i in range(count):
            for j in range(n):
                out[i, n + 3 + 3 * j] = math.nan
    for i in range(count):
        for a in range(n):
            qa = out[i, a] - add[a]
            out[i, a] = _wrap(qa) if rev[a] else qa
    return count, flags


@njit(cache=True)
def code_of(kind, G, idx, vec, add, Tt, q):  # pragma: no cover - compiled
    """The configuration code (CODE_* bits) of q (n,) [rad | m], a q that meets target Tt (4, 4): the sign tests
    solve_all makes for the root that is q, on the same quantities (_shoulder, _elbow, _bend) at q's own joint
    values, without solving. Equal to the code of q's root wherever no tested sign is within rounding of 0 (a
    singular pose, where the configuration is not defined)."""
    if kind == SPHERICAL:
        w0, w1, _, x0, x1, _ = _centres(G, vec, Tt)
        shoulder = _shoulder(vec, w0, w1, q[0] + add[0])[2]
        elbow = (_elbow(G, 2, x0, x1, q[2] + add[2])[2] * vec[6] >= 0.0) == shoulder
        bend = _bend(G, q[4] + add[4])[2]
        code = (CODE_SHOULDER if shoulder else 0) + (CODE_ELBOW if elbow else 0)
        code += CODE_WRIST if bend * vec[9] >= 0.0 else 0
        return code + (CODE_BEND if bend >= 0.0 else 0)
    if kind == PARALLEL:
        return CODE_WRIST if _elbow(G, 1, G[2, 0, 3], G[2, 1, 3], q[idx[1]] + add[idx[1]])[2] * vec[6] >= 0.0 else 0
    if add.shape[0] == 6:  # a Cartesian arm's 3-axis wrist
        return CODE_WRIST if _bend(G, q[4] + add[4])[2] * vec[9] >= 0.0 else 0
    return 0


@njit(cache=True, nogil=True)
def nearest_inside(rows, L, ref, Q, inside):  # pragma: no cover - compiled
    """Q[i] (k, n) <- root rows[i, :n] with each revolute joint moved by 2π to the value inside its limits nearest
    ref (n,) (L: _ik_kernels' limit table); inside[i] <- whether every joint has such a value (prismatic joints are
    never moved)."""
    n = L.shape[0]
    two_pi = 2.0 * math.pi
    for i in range(rows.shape[0]):
        ok = True
        for j in range(n):
            x = rows[i, j]
            if L[j, 3] == 1.0:
                m = math.floor((ref[j] - x) / two_pi + 0.5)
                if L[j, 2] != 2.0:
                    m_lo = math.ceil((L[j, 0] - x) / two_pi)
                    m_hi = math.floor((L[j, 1] - x) / two_pi)
                    if m_lo > m_hi:
                        ok = False
                    m = min(max(m, m_lo), m_hi)
                x += two_pi * m
            elif L[j, 2] != 2.0 and not (L[j, 0] <= x <= L[j, 1]):
                ok = False
            Q[i, j] = x
        inside[i] = ok


@njit(cache=True)
def fk_resume(P, path, BT, q, W, qv, T, C, ci, co):  # pragma: no cover - compiled
    """T (3, 4) <- base · Π A_i(q) along path · tool: _kernels._fk_into's operations in its order (its bits, but see C),
    from the last frame the previous call on W, qv left valid for q. W (k + 1, 3, 4) holds base, then the frame after
    each link of the path; qv (k + 1,) holds in qv[0] how many of those links W holds (0 before the first call) and in
    qv[1 + m] the coordinate link m was evaluated at. Consecutive closed-form roots share their first joints (the
    two wrist solutions of one arm pose, the 2π representatives of one root), so most calls redo a few links only.

    C[ci, co + 3j : co + 3j + 3] = (v, cos v, sin v): a value of coordinate j's joint variable whose cosine and sine
    are known already (roots_into's known angles); a revolute link of coordinate j whose joint value has v's bits
    takes them instead of calling cos and sin (a NaN v matches nothing). With the root finders' pairs (a few units
    in the last place from libm's) T differs from _fk_into's by rounding, ~1e-16 m and rad on an arm of metres, which
    a check against tol (1e-9 by default) cannot tell. ci < 0: none known (C is not read), _fk_into's bits.
    _kernels._motion's work is written out here, not called: with inlined helpers that take T, numba kept reference
    counts (atomic increments and decrements) in this loop, ~20 a call, and this runs ~12 times a target."""
    k = path.shape[0]
    m = 0
    held = int(qv[0])
    if held == 0:
        for r in range(3):
            for c in range(4):
                W[0, r, c] = BT[0, r, c]
    while m < held:
        if not _same_bits(q[int(P[path[m], 25])], qv[1 + m]):  # -0.0 too: the same bits, or recompute
            break
        m += 1
    for r in range(3):
        for c in range(4):
            T[r, c] = W[m, r, c]
    for mm in range(m, k):
        i = path[mm]
        j = int(P[i, 25])
        _mul_const(T, P, i, 0)
        v = P[i, 26] * q[j] + P[i, 27]
        if P[i, 24] > 0.5:
            for r in range(3):
                T[r, 3] += v * T[r, 2]
        else:
            if ci >= 0 and _same_bits(v, C[ci, co + 3 * j]):
                cv = C[ci, co + 3 * j + 1]
                sv = C[ci, co + 3 * j + 2]
            else:
                cv = math.cos(v)
                sv = math.sin(v)
            for r in range(3):
                x = T[r, 0]
                y = T[r, 1]
                T[r, 0] = cv * x + sv * y
                T[r, 1] = cv * y - sv * x
        _mul_const(T, P, i, 12)
        qv[1 + mm] = q[j]
        for r in range(3):
            for c in range(4):
                W[mm + 1, r, c] = T[r, c]
    qv[0] = k
    _mul_full(T, BT[1])


@njit(cache=True, inline="always")
def _same_bits(x, y):  # pragma: no cover - compiled
    """Whether floats x and y have the same bits: equal, and of the same sign for ±0.0 (NaN is never the same)."""
    return x == y and math.copysign(1.0, x) == math.copysign(1.0, y)
