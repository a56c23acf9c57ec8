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
_CLAMP = 1e-9  # relative excess of |C| treated as a double root
_PROOF = 1e-7  # relative excess of |C| that proves no root
_TINY = 1e-12
_ORTHO = 1e-14  # _wrist's flip: axes orthogonal / along each other to this (0.0 on the classic wrists in robots/)


@njit(cache=True, inline="always")
def _roots(A, B, C):  # pragma: no cover - compiled
    """Roots θ of A·cos θ + B·sin θ = C with their cos and sin: (count, flags, θ0, θ1, cos θ0, sin θ0, cos θ1,
    sin θ1); count -1 when A = B = 0 = C (any θ), unused entries 0. θ = φ ± a with φ = atan2(B, A), a = acos(C/R)
    (R = √(A² + B²)), and the cos and sin come from the equation's terms, not from θ: cos φ = A/R, sin φ = B/R,
    cos a = C/R, sin a = √((1 − C/R)(1 + C/R)) (that product, not 1 − (C/R)², keeps sin a accurate near a double
    root), so cos θ = cos φ cos a ∓ sin φ sin a and so on. They are cos θ and sin θ to a few units in the last place
    (θ itself is rounded once more), which is all the fk checks that take them need (roots_into)."""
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
    if abs(c) > 1.0:
        excess = (abs(c) - 1.0) * R / scale
        if excess > _CLAMP:
            return 0, FLAG_BEYOND if excess > _PROOF else FLAG_NEAR, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
        if c > 0:
            return 1, FLAG_ELBOW, phi, 0.0, cp, sp, 0.0, 0.0
        return 1, FLAG_ELBOW, phi + math.pi, 0.0, -cp, -sp, 0.0, 0.0
    a = math.acos(c)
    sa = math.sqrt((1.0 - c) * (1.0 + c))
    return 2, 0, phi + a, phi - a, cp * c - sp * sa, sp * c + cp * sa, cp * c + sp * sa, sp * c - cp * sa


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
def _mrz_cs(A, c, s, out):  # pragma: no cover - compiled
    """out (4, 4) <- A · Rz(v) for c = cos v, s = sin v."""
    for r in range(4):
        x = A[r, 0]
        y = A[r, 1]
        out[r, 0] = c * x + s * y
        out[r, 1] = c * y - s * x
        out[r, 2] = A[r, 2]
        out[r, 3] = A[r, 3]


@njit(cache=True, inline="always")
def _mm(A, B, out):  # pragma: no cover - compiled
    """out (4, 4) <- A · B for rigid transforms."""
    for r in range(3):
        for c in range(4):
            s = A[r, 0] * B[0, c] + A[r, 1] * B[1, c] + A[r, 2] * B[2, c]
            if c == 3:
                s += A[r, 3]
            out[r, c] = s
    out[3, 0] = 0.0
    out[3, 1] = 0.0
    out[3, 2] = 0.0
    out[3, 3] = 1.0


@njit(cache=True, inline="always")
def _inv_apply(T, p, out):  # pragma: no cover - compiled
    """out (3,) <- T⁻¹ · p for a rigid T (4, 4) and a point p (3,)."""
    d0 = p[0] - T[0, 3]
    d1 = p[1] - T[1, 3]
    d2 = p[2] - T[2, 3]
    for k in range(3):
        out[k] = T[0, k] * d0 + T[1, k] * d1 + T[2, k] * d2


@njit(cache=True, inline="always")
def _plane(Kc, x):  # pragma: no cover - compiled
    """(p (2), u1 (2), u2 (2)) of the planar 2R of _planar: Kc · Rz(v_b) · x has xy p + cos v_b · u1 + sin v_b · u2."""
    p0 = Kc[0, 3]
    p1 = Kc[1, 3]
    u10 = Kc[0, 0] * x[0] + Kc[0, 1] * x[1]
    u11 = Kc[1, 0] * x[0] + Kc[1, 1] * x[1]
    u20 = -Kc[0, 0] * x[1] + Kc[0, 1] * x[0]
    u21 = -Kc[1, 0] * x[1] + Kc[1, 1] * x[0]
    return p0, p1, u10, u11, u20, u21


@njit(cache=True, inline="always")
def _planar(Kc, x, y, out):  # pragma: no cover - compiled
    """The planar 2R Rz(v_a) · Kc · Rz(v_b) · x = y in the xy plane (Kc maps z to ±z): rows (v_a, v_b, cross) into
    out (4, 4), cross = (link 1 × link 2) · z, the elbow's side, and (cos v_b, sin v_b, cos v_a, sin v_a) into
    out[2 + row] (_roots', _diff_cs'); returns (count, flags). x, y (3,) points; only their xy parts enter."""
    p0, p1, u10, u11, u20, u21 = _plane(Kc, x)
    A = 2.0 * (p0 * u10 + p1 * u11)
    B = 2.0 * (p0 * u20 + p1 * u21)
    C = y[0] * y[0] + y[1] * y[1] - p0 * p0 - p1 * p1 - x[0] * x[0] - x[1] * x[1]
    k, flags, t0, t1, c0, s0, c1, s1 = _roots(A, B, C)
    if k <= 0:
        return 0, flags  # k = -1 needs zero-length links, which detection rules out
    ay = math.atan2(y[1], y[0])
    ry = math.sqrt(y[0] * y[0] + y[1] * y[1])
    for j in range(k):
        v_b, c, s = (t0, c0, s0) if j == 0 else (t1, c1, s1)
        g0, g1, cross = _elbow_cs(Kc, x, c, s)
        v_a = ay - math.atan2(g1, g0)
        out[j, 0] = v_a
        out[j, 1] = v_b
        out[j, 2] = cross
        out[2 + j, 0] = c
        out[2 + j, 1] = s
        out[2 + j, 2], out[2 + j, 3] = _diff_cs(y[0], y[1], ry, g0, g1, v_a)
    return k, flags


@njit(cache=True, inline="always")
def _elbow(Kc, x, v_b):  # pragma: no cover - compiled
    """(g0, g1, cross) of the planar 2R of _planar at its second joint's value v_b: g the xy of Kc · Rz(v_b) · x,
    cross = (link 1 × link 2) · z, the elbow's side (the configuration's sign)."""
    return _elbow_cs(Kc, x, math.cos(v_b), math.sin(v_b))


@njit(cache=True, inline="always")
def _elbow_cs(Kc, x, c, s):  # pragma: no cover - compiled
    """_elbow at the v_b with c = cos v_b, s = sin v_b."""
    p0, p1, u10, u11, u20, u21 = _plane(Kc, x)
    g0 = p0 + c * u10 + s * u20
    g1 = p1 + c * u11 + s * u21
    return g0, g1, p0 * (g1 - p1) - p1 * (g0 - p0)


@njit(cache=True, inline="always")
def _wrist(Q, K45, K56, v4_ref, out, M, N, cs6):  # pragma: no cover - compiled
    """Rz(v4) · K45 · Rz(v5) · K56 · Rz(v6) = Q (rotations; Q (3+, 3+)): rows (v4, v5, v6, bend) into out (4, 4),
    bend = ((axis 4 × axis 6) · axis 5), the sign of the wrist's bend, (cos v4, sin v4, cos v5, sin v5) into
    out[2 + row] and (cos v6, sin v6) into cs6[row, 0:2] (each to a few units in the last place, without a cos or
    sin: _roots, _diff_cs, and v6's atan2 arguments over their length); returns (count, flags). M, N (4, 4)
    scratch. Paden–Kahan subproblem 2 for axis 6's direction, then v6 (Murray, Li & Sastry, A Mathematical
    Introduction to Robotic Manipulation, 1994, sec. 3.3).

    The classic wrist (axis 5 ⊥ axis 4, axis 6 along axis 4 at v5 = 0, both to _ORTHO): its second root is the
    first one flipped, (v4 ± π, v5', v6 ± π) with v5' = −v5 (mod 2π): Rz(π) · K45 · Rz(−v5) · K56 · Rz(π) =
    K45 · Rz(v5) · K56 there (a half turn about axis 4 is one about axis 6 at v5 = 0, and it turns Rz(v5) to Rz(−v5)),
    and _roots' φ is 0 or π (A = ±1, B = 0), so v5' is its second root. Its v4, v6 and their cos and sin are the
    first root's, turned by π (no atan2); not at a wrist singularity (|g_xy| <= 1e-9), where v4 is taken from v4_ref."""
    u0, u1, u2, m0, m1, m2, um = _axes(K45, K56)
    x2 = u0 * m1 - u1 * m0  # (u × m) · z; its x and y enter h (_bend)
    g0 = Q[0, 2]
    g1 = Q[1, 2]
    g2 = Q[2, 2]
    k, flags, t0, t1, c0, s0, c1, s1 = _roots(m2 - um * u2, x2, g2 - um * u2)
    if k <= 0:
        return 0, flags
    gxy = math.sqrt(g0 * g0 + g1 * g1)
    ag = math.atan2(g1, g0) if gxy > 1e-12 else 0.0  # axis 6's azimuth in the target: the same for both roots
    flip = gxy > 1e-9 and abs(u2) <= _ORTHO and abs(m0) <= _ORTHO and abs(m1) <= _ORTHO
    for j in range(k):
        v5, c5, s5 = (t0, c0, s0) if j == 0 else (t1, c1, s1)
        h0, h1, bend = _bend_cs(K45, K56, c5, s5)
        out[j, 1] = v5
        out[j, 3] = bend
        out[2 + j, 2] = c5
        out[2 + j, 3] = s5
        if j == 1 and flip:
            out[1, 0] = _half_turn(out[0, 0])
            out[1, 2] = _half_turn(out[0, 2])
            out[3, 0] = -out[2, 0]
            out[3, 1] = -out[2, 1]
            cs6[1, 0] = -cs6[0, 0]
            cs6[1, 1] = -cs6[0, 1]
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
                M[a, b] = 1.0 if a == b else 0.0
        M[0, 0] = c4
        M[0, 1] = -s4
        M[1, 0] = s4
        M[1, 1] = c4
        _mm(M, K45, N)
        _mrz_cs(N, c5, s5, M)
        _mm(M, K56, N)
        n00 = N[0, 0] * Q[0, 0] + N[1, 0] * Q[1, 0] + N[2, 0] * Q[2, 0]
        n10 = N[0, 1] * Q[0, 0] + N[1, 1] * Q[1, 0] + N[2, 1] * Q[2, 0]
        v6 = math.atan2(n10, n00)
        out[j, 0] = v4
        out[j, 2] = v6
        out[2 + j, 0] = c4
        out[2 + j, 1] = s4
        cs6[j, 0], cs6[j, 1] = _diff_cs(n00, n10, math.sqrt(n00 * n00 + n10 * n10), 1.0, 0.0, v6)  # (n00, n10)/|n|
    return k, flags


@njit(cache=True, inline="always")
def _half_turn(v):  # pragma: no cover - compiled
    """v ± π [rad], the one in (-π, π] for a v in (-2π, 2π)."""
    return v - math.pi if v > 0.0 else v + math.pi


@njit(cache=True, inline="always")
def _axes(K45, K56):  # pragma: no cover - compiled
    """(u (3), m (3), u · m) of the wrist of _wrist: u = axis 5 in joint 4's moving frame (K45's z), m = axis 6 at
    v5 = 0 (K45 · K56's z)."""
    u0 = K45[0, 2]
    u1 = K45[1, 2]
    u2 = K45[2, 2]
    m0 = K45[0, 0] * K56[0, 2] + K45[0, 1] * K56[1, 2] + K45[0, 2] * K56[2, 2]
    m1 = K45[1, 0] * K56[0, 2] + K45[1, 1] * K56[1, 2] + K45[1, 2] * K56[2, 2]
    m2 = K45[2, 0] * K56[0, 2] + K45[2, 1] * K56[1, 2] + K45[2, 2] * K56[2, 2]
    um = u0 * m0 + u1 * m1 + u2 * m2
    return u0, u1, u2, m0, m1, m2, um


@njit(cache=True)
def _bend(K45, K56, v5):  # pragma: no cover - compiled
    """(h0, h1, bend) of the wrist of _wrist at v5: h the xy of axis 6's direction in joint 4's moving frame,
    bend = (axis 4 × axis 6) · axis 5 (its sign: the wrist's configuration)."""
    return _bend_cs(K45, K56, math.cos(v5), math.sin(v5))


@njit(cache=True, inline="always")
def _bend_cs(K45, K56, c, s):  # pragma: no cover - compiled
    """_bend at the v5 with c = cos v5, s = sin v5."""
    u0, u1, u2, m0, m1, m2, um = _axes(K45, K56)
    x0 = u1 * m2 - u2 * m1
    x1 = u2 * m0 - u0 * m2
    h0 = um * u0 + c * (m0 - um * u0) + s * x0
    h1 = um * u1 + c * (m1 - um * u1) + s * x1
    return h0, h1, u1 * h0 - u0 * h1


@njit(cache=True, inline="always")
def _wrist_target(F, Tt, E, Q):  # pragma: no cover - compiled
    """Q (3, 3) <- F.Rᵀ · R_t · E.Rᵀ: the rotation the wrist must make from joint 4's frame F to the target."""
    for a in range(3):
        for b in range(3):
            acc = 0.0
            for m in range(3):
                t = Tt[m, 0] * E[b, 0] + Tt[m, 1] * E[b, 1] + Tt[m, 2] * E[b, 2]
                acc += F[m, a] * t
            Q[a, b] = acc


@njit(cache=True, inline="always")
def _centres(G, vec, Tt, w1, x, y6, W):  # pragma: no cover - compiled
    """w1 (3+,) <- the wrist centre of target Tt in joint 1's frame before its motion; x (3+,) <- the wrist centre in
    joint 3's moving frame (a constant of the arm): _spherical's points. y6, W (3+,) scratch."""
    _inv_apply(G[6], vec[3:6], y6)  # the wrist centre in the tool frame
    for r in range(3):
        W[r] = Tt[r, 0] * y6[0] + Tt[r, 1] * y6[1] + Tt[r, 2] * y6[2] + Tt[r, 3]
    _inv_apply(G[0], W, w1)
    w4 = vec[0:3]
    for r in range(3):
        x[r] = G[3, r, 0] * w4[0] + G[3, r, 1] * w4[1] + G[3, r, 2] * w4[2] + G[3, r, 3]


@njit(cache=True)
def _shoulder(vec, w1, v1):  # pragma: no cover - compiled
    """(z0, z1, front): the xy of the wrist centre in joint 1's moving frame at v1, and whether it lies in front."""
    return _shoulder_cs(vec, w1, math.cos(v1), math.sin(v1))


@njit(cache=True, inline="always")
def _shoulder_cs(vec, w1, c, s):  # pragma: no cover - compiled
    """_shoulder at the v1 with c = cos v1, s = sin v1."""
    z0 = c * w1[0] + s * w1[1]
    z1 = -s * w1[0] + c * w1[1]
    return z0, z1, vec[7] * z0 + vec[8] * z1 >= 0.0


@njit(cache=True)
def _spherical(G, vec, add, Tt, qref, V, ws):  # pragma: no cover - compiled
    """All (v1 … v6) of a spherical-wrist arm into V[:, 0:6] (MAX_ROOTS, 9+) and their configurations into V[:, 8]
    (CODE_*: see ik_geometry.Config for the signs); returns (count, flags). vec[6] = σ, vec[7:9] the front direction
    (xy in joint 1's moving frame). ws: the workspace (module docstring). A V of 27 columns or more also gets each
    root's known angles in V[:, 9:27] (roots_into's layout): v1 … v6 with their cos and sin, which the finder has
    without calling cos or sin (_roots, _diff_cs, _wrist), for the root and for fk."""
    flags = 0
    E = G[6]
    w1, x = ws[0, 0], ws[0, 1]  # rows of four: points
    y, z = ws[1, 0], ws[1, 1]
    pair, trip, F, H, Q, F2 = ws[2], ws[3], ws[4], ws[5], ws[6], ws[10]  # 4 × 4 blocks
    M, N, cs6 = ws[7], ws[8], ws[9]  # _wrist's
    # every view made once here: numba counts the references of each view it makes (an atomic increment and
    # decrement, ~20-30 ns each on the test machine), and in the loops below they were made for every arm pose
    G0, K12, K23, G3, K45, K56 = G[0], G[1], G[2], G[3], G[4], G[5]
    _centres(G, vec, Tt, w1, x, ws[1, 2], ws[1, 3])
    # axes 2 ∥ 3: W's coordinate along axis 2 is fixed, k = z of K23 · Rz(v3) · x
    kz = K23[2, 2] * x[2] + K23[2, 3]
    n0 = K12[0, 2]
    n1 = K12[1, 2]
    n2 = K12[2, 2]
    A = n0 * w1[0] + n1 * w1[1]
    B = n0 * w1[1] - n1 * w1[0]
    C = kz + n0 * K12[0, 3] + n1 * K12[1, 3] + n2 * K12[2, 3] - n2 * w1[2]
    k1, f, t0, t1, ca, sa, cb, sb = _roots(A, B, C)
    flags |= f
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
        z[0], z[1], shoulder = _shoulder_cs(vec, w1, c1, s1)
        z[2] = w1[2]
        _inv_apply(K12, z, y)  # W in joint 2's frame before its motion
        k2, f = _planar(K23, x, y, pair)
        flags |= f
        if k2 > 0:
            _mrz_cs(G0, c1, s1, F)
            _mm(F, K12, F2)  # joint 2's frame before its motion, in the world: the same for both elbows
        for i2 in range(k2):
            elbow = (pair[i2, 2] * vec[6] >= 0.0) == shoulder
            v2 = pair[i2, 0]
            v3 = pair[i2, 1]
            c2 = pair[2 + i2, 2]
            s2 = pair[2 + i2, 3]
            c3 = pair[2 + i2, 0]
            s3 = pair[2 + i2, 1]
            _mrz_cs(F2, c2, s2, F)
            _mm(F, K23, H)
            _mrz_cs(H, c3, s3, F)
            _mm(F, G3, H)  # joint 4's frame before its motion, in the world
            _wrist_target(H, Tt, E, Q)
            k3, f = _wrist(Q, K45, K56, qref[3] + add[3], trip, M, N, cs6)
            flags |= f
            for i3 in range(k3):
                V[count, 0] = v1
                V[count, 1] = v2
                V[count, 2] = v3
                V[count, 3] = trip[i3, 0]
                V[count, 4] = trip[i3, 1]
                V[count, 5] = trip[i3, 2]
                c = (CODE_SHOULDER if shoulder else 0) + (CODE_ELBOW if elbow else 0)
                c += CODE_WRIST if trip[i3, 3] * vec[9] >= 0.0 else 0
                c += CODE_BEND if trip[i3, 3] >= 0.0 else 0
                V[count, 8] = c
                if trig:
                    _known(V, count, 9, v1, c1, s1)
                    _known(V, count, 12, v2, c2, s2)
                    _known(V, count, 15, v3, c3, s3)
                    _known(V, count, 18, trip[i3, 0], trip[2 + i3, 0], trip[2 + i3, 1])
                    _known(V, count, 21, trip[i3, 1], trip[2 + i3, 2], trip[2 + i3, 3])
                    _known(V, count, 24, trip[i3, 2], cs6[i3, 0], cs6[i3, 1])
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
    D0 = G[0]
    D1 = G[1]
    D2 = G[2]
    org, y, x = ws[0, 0], ws[0, 1], ws[0, 2]
    pair, F, H, T = ws[2], ws[4], ws[5], ws[6]
    v, q = vs[3], vs[4]
    if nr == 3:
        # the origin of the last revolute joint's frame: org = p_t − R_t · D_3.Rᵀ · D_3.p
        D3 = G[3]
        for r in range(3):
            acc = 0.0
            for m in range(3):
                t = D3[0, m] * D3[0, 3] + D3[1, m] * D3[1, 3] + D3[2, m] * D3[2, 3]
                acc += Tt[r, m] * t
            org[r] = Tt[r, 3] - acc
    else:
        for r in range(3):
            org[r] = Tt[r, 3]
    _inv_apply(D0, org, y)
    for r in range(3):
        x[r] = G[2, r, 3]
    k, f = _planar(D1, x, y, pair)
    flags |= f
    count = 0
    for j in range(k):
        for a in range(n):
            v[a] = 0.0
        v[idx[0]] = pair[j, 0]
        v[idx[1]] = pair[j, 1]
        if nr == 3:
            _mrz_cs(D0, pair[2 + j, 2], pair[2 + j, 3], F)
            _mm(F, D1, H)
            _mrz_cs(H, pair[2 + j, 0], pair[2 + j, 1], F)
            _mm(F, D2, H)
            # Rz(v3) = Hᵀ · R_t · D_3ᵀ
            n00 = 0.0
            n10 = 0.0
            for m in range(3):
                t0 = Tt[m, 0] * G[3, 0, 0] + Tt[m, 1] * G[3, 0, 1] + Tt[m, 2] * G[3, 0, 2]
                n00 += H[m, 0] * t0
                n10 += H[m, 1] * t0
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
        V[count, n + 2] = CODE_WRIST if pair[j, 2] * vec[6] >= 0.0 else 0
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
    T, wr, F, H, Q, D = ws[2], ws[3], ws[4], ws[5], ws[6], ws[10]
    for a in range(4):
        for b in range(4):
            F[a, b] = 1.0 if a == b else 0.0
    for j in range(4):
        _mm(F, G[j], H)
        F[:, :] = H
    # F: joint 4's frame before its motion (prismatic joints at v = 0; they do not rotate it)
    _wrist_target(F, Tt, G[n], Q)
    if n == 4:
        k = 1
        wr[0, 0] = math.atan2(Q[1, 0], Q[0, 0])
    else:
        k, flags = _wrist(Q, G[4], G[5], qref[3] + add[3], wr, ws[7], ws[8], ws[9])
    count = 0
    for j in range(k):
        for a in range(3, n):
            q[a] = wr[j, a - 3] - add[a]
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
            V[count, a] = wr[j, a - 3]
        V[count, n + 2] = CODE_WRIST if (n == 6 and wr[j, 3] * vec[9] >= 0.0) else 0
        count += 1
    return count, flags


@njit(cache=True, nogil=True)
def solve_all(kind, G, idx, vec, add, rev, P, path, BT, w, Tt, qref, verify, out):  # pragma: no cover - compiled
    """Every closed-form root of target Tt (4, 4) into out (MAX_ROOTS, n + 3): q (n,) [rad | m] (revolute values in
    (-π, π]), position error [m], rotation error [rad] over the rows of w (6,), the configuration code (CODE_* bits).
    qref (n,) fixes a free joint at a singular pose. verify False leaves the errors at 0 (a caller that verifies only
    the root it picks saves an fk a root). Returns (count, flags). roots_into with a workspace of its own."""
    ws = np.empty((WS + path.shape[0] + 1, 4, 4))
    vs = np.empty((NV, 16))
    return roots_into(kind, G, idx, vec, add, rev, P, path, BT, w, Tt, qref, verify, out, ws, vs)


@njit(cache=True, inline="always")
def roots_into(kind, G, idx, vec, add, rev, P, path, BT, w, Tt, qref, verify, out, ws, vs):  # pragma: no cover
    """solve_all into out (MAX_ROOTS, n + 3+) with the workspace ws (WS + k + 1, 4, 4), vs (NV, 16) (module
    docstring). Nothing is allocated. An out of 4n + 3 columns or more also gets each root's known angles: out[i,
    n + 3 + 3j : n + 6 + 3j] = (v, cos v, sin v), the value of coordinate j's joint variable whose cos and sin the
    finder has (to a few units in the last place, from its own terms: _roots, _diff_cs), or NaN where it has none
    (fk_resume's C: an fk at the root's q takes them where its joint value has v's bits, instead of calling cos and
    sin); else out's other columns are not written."""
    n = add.shape[0]
    if kind == SPHERICAL:
        count, flags = _spherical(G, vec, add, Tt, qref, out, ws)
    elif kind == PARALLEL:
        count, flags = _parallel(G, idx, vec, add, Tt, out, P, path, BT, ws, vs)
    else:
        count, flags = _cartesian(G, vec, add, Tt, qref, out, P, path, BT, ws, vs)
    known = out.shape[1] >= 4 * n + 3
    if known and kind != SPHERICAL:
        for i in range(count):
            for j in range(n):
                out[i, n + 3 + 3 * j] = math.nan
    T = ws[0]
    e = vs[0]
    q = vs[1]
    qv = vs[2]
    qv[0] = 0.0  # fk_resume holds no frames yet
    W = ws[WS:]
    for i in range(count):
        for a in range(n):
            qa = out[i, a] - add[a]
            q[a] = _wrap(qa) if rev[a] else qa
            out[i, a] = q[a]
        pe = 0.0
        re = 0.0
        if verify:
            # the two wrist solutions of an arm pose share joints 1-3; the finder's cos and sin are reused
            fk_resume(P, path, BT, q, W, qv, T, out, i if known else -1, n + 3)
            _log_err(Tt, T, e)
            pe, re, _ = _norms(e, w)
        out[i, n] = pe
        out[i, n + 1] = re
    return count, flags


@njit(cache=True)
def code_of(kind, G, idx, vec, add, Tt, q):  # pragma: no cover - compiled
    """The configuration code (CODE_* bits) of q (n,) [rad | m], a q that meets target Tt (4, 4): the sign tests
    solve_all makes for the root that is q, on the same quantities (_shoulder, _elbow, _bend) at q's own joint
    values, without solving. Equal to the code of q's root wherever no tested sign is within rounding of 0 (a
    singular pose, where the configuration is not defined)."""
    if kind == SPHERICAL:
        v = np.empty((4, 3))
        w1 = v[0]
        x = v[1]
        _centres(G, vec, Tt, w1, x, v[2], v[3])
        shoulder = _shoulder(vec, w1, q[0] + add[0])[2]
        elbow = (_elbow(G[2], x, q[2] + add[2])[2] * vec[6] >= 0.0) == shoulder
        bend = _bend(G[4], G[5], q[4] + add[4])[2]
        code = (CODE_SHOULDER if shoulder else 0) + (CODE_ELBOW if elbow else 0)
        code += CODE_WRIST if bend * vec[9] >= 0.0 else 0
        return code + (CODE_BEND if bend >= 0.0 else 0)
    if kind == PARALLEL:
        x = np.empty(3)
        for r in range(3):
            x[r] = G[2, r, 3]
        return CODE_WRIST if _elbow(G[1], x, q[idx[1]] + add[idx[1]])[2] * vec[6] >= 0.0 else 0
    if add.shape[0] == 6:  # a Cartesian arm's 3-axis wrist
        return CODE_WRIST if _bend(G[4], G[5], q[4] + add[4])[2] * vec[9] >= 0.0 else 0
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
