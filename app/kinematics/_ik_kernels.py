"""Compiled inverse-kinematics kernels (numba): damped least squares with joint limits, restarts and verification.

Everything a solve needs runs inside one compiled call, so an iteration costs well under a microsecond instead of the
~100 µs numpy's per-call machinery would take (DESIGN.md section 5). ik.py wraps the results.

Per coordinate limits `L` (n, 4):
    L[j, 0], L[j, 1]   lo, hi [rad | m] (inclusive; ±inf for a continuous joint)
    L[j, 2]            mode: 0 clamp into [lo, hi], 1 wrap by 2π into [lo, hi] (a revolute joint whose range covers a
                       full turn), 2 free (continuous, no limits)
    L[j, 3]            1.0 for a revolute coordinate (the only ones a 2π representative is chosen for)
Solve parameters `S` (NS + 6 + NT + K·(n + 12),): S[0:NS] = tol, max_iter, restarts, seed, then the six mask
weights, then the start table: K, cold (1.0: the first attempt starts from the table entry whose pose is nearest the
target instead of from q_start), the K starts (K·n, row-major) and their tool poses (K·12, each the top 3 × 4 of fk).
The first _TABLE_FIRST restarts take table entries, each chosen by its pose's nearness to the target and its
distance from the starts already tried (_next_entry), later ones are random. A plain S (NS + 6,) has no table (the
closed form's polish). The start q (n,) of the first attempt and the reference q (n,) that revolute results are moved
nearest to (modulo 2π) are separate arguments, so S is built once per robot, mask and settings (ik.py caches it) and
never copied.
Output `out` (n + NI,): the solution q (n,) then INFO: position error [m], rotation error [rad], iterations (all
attempts), restarts used, success (1.0 / 0.0).
"""

from __future__ import annotations

import math

import numpy as np

from ._jit import njit
from ._kernels import _fk_into, _jacobian_cols, _motion, _mul_const, _mul_full

NS = 4  # scalar parameters at the front of S
NI = 5  # info entries after q in out
NT = 2  # the start table's header in S: K, cold
BAD_TARGET = 1  # solve's return codes
BAD_Q0 = 2

# Dimensionless LM damping μ: the damping added to JᵀWJ is μ · mean(diag JᵀWJ).
_MU0_WARM = 1e-2  # first step of a warm attempt (from q0): close to Gauss–Newton, but safe at a singular start
_MU0 = 5e-2  # first step of a cold attempt (a table entry or a random start, farther away): a little more damped
_MU_MIN = 1e-10  # floor: quadratic-like finish near the solution, still positive definite for redundant arms
_MU_MAX = 1e8  # above this the attempt is stuck (every step made the error worse)
_MU_DOWN = 0.2  # after an accepted step
# After a rejected step. Not 1 / _MU_DOWN: with 5, a rejected step and the accepted one after it left μ where it was,
# and an attempt crawling near a singular pose then rejected every second step at that μ; raised by more than the
# fall, μ settles where steps are accepted, and an attempt that is stuck reaches _MU_MAX sooner. Measured 2026-12-18
# (cold, 10,000 targets, seeds 0 / 1, LM-iteration p99, 5 -> 10): Puma 560 76 / 80 -> 69 / 70, Panda 110 / 114 ->
# 102 / 102, Stanford 32 / 34 -> 31 / 33, UR5 62 / 63 and FANUC 41 / 40 -> 40 / 41, all solved; rejected steps per
# solve (seed 1) Puma 1.58 -> 1.27, Panda 3.67 -> 3.06. Warm solves the same (Puma mean 5.75 -> 5.76, p99 10). 20 lost
# a Panda target of 10,000; a fall of 0.25 on cold attempts (Puma 66 / 63) lost a warm FANUC one (its restarts).
_MU_UP = 10.0
# An attempt whose cost, over any _STALL_WINDOW consecutive iterations (a sliding window, checked every iteration),
# did not drop to _STALL_DROP of its value is abandoned. Checked every iteration, a crawling attempt is given up
# ~2-3 iterations sooner than by fixed windows (5 to 0.7 before): cold LM-iteration p99 on 10,000 targets Stanford
# 87 -> 81, UR5 80 -> 73, Panda 164 -> 145, all solved; 0.7 sliding lost a Stanford target, window 4 too.
_STALL_WINDOW = 5
_STALL_DROP = 0.8
# A cold solve's restarts from the table (the first _TABLE_FIRST) use a window of _STALL_SHORT iterations while the
# cost is above _STALL_FAR: an attempt heading for a local minimum is given up sooner (replayed restarts, 1,000
# targets: LM-iteration p99 Stanford 66 -> 57, UR5 60 -> 58, Panda 146 -> 139). The first attempt, warm attempts and
# the random restarts after the table keep the long window: on the first attempt too the short one gave up on
# attempts that would have succeeded (first-attempt success 86 -> 82%, UR5 81 -> 70%), and on every attempt it lost
# targets within ~1e-5 of converging, or that needed over 100 restarts (1 Stanford, 3 Panda of 10,000).
_STALL_SHORT = 3
_STALL_FAR = 1e-8
# A solve whose best attempt failed with a cost below _NEAR (errors below ~1e-4 m | rad) continues from that point
# without the stall rule, for up to _NEAR_ITER iterations from the damping _MU0_NEAR down to _MU_MIN_NEAR, with
# geodesic acceleration (_attempt); if that fails too, from the best end point at least _NEAR_APART from it
# (_solve_core). Such an end point lies in a long curved valley of the cost: near the toolbox Puma560's folded elbow
# (q3 ≈ 92.7°, the wrist centre ~0.5 mm from joint 2's axis) q2 turns the wrist centre about that axis by a fraction
# of a millimetre, the wrist making up the orientation, so an attempt crawls along it in steps of ~1e-3 rad; and
# there the smallest singular value of J is so small that the floor _MU_MIN's damping dominates it. Measured
# 2026-12-18 (an experiment copy of the kernel, method='numerical', cold, 10,000 targets, q uniform in the toolbox's
# limits, seeds 1 / 0): verified 99.71 / 99.70% before; the continuation of 100 iterations from 1e-2 rescued 9 of
# 36; 1,000 iterations 30, 1,000 with the acceleration 32 (its iterations 7,730 -> 2,048), from 1e-4 35; _NEAR 1e-10
# -> 1e-8 and the second end point: 100.00 / 99.99% (seeds 2 / 3 / 4: 99.98 / 99.94 / 99.96%); the floor 1e-12
# (1e-14, 1e-16 the same): seeds 0-4 100.00 / 100.00 / 100.00 / 99.97 / 99.99%, the continuations' iterations 4,848
# -> 913 (seed 1), the same with 200, 300 or 1,000 of them (100: seeds 2-4 99.99 / 99.96 / 99.97%); without the
# acceleration 99.97 / 99.97 / 99.95 / 99.92 / 99.93%. The Puma 560 file, Stanford, UR5, Panda, SCARA and cartesian
# never reach it (the same iterations, seed 1); the FANUC's two continued targets (seed 1) need 1329 -> 1293 in all.
_NEAR = 1e-8
_NEAR_ITER = 300
_MU0_NEAR = 1e-4
_MU_MIN_NEAR = 1e-12
_NEAR_APART = 0.1
# Geodesic acceleration (Transtrum & Sethna, arXiv:1201.5885, eqs. 13-15) in the near miss's continuation only: the
# second directional derivative of the error along the step dq by a finite difference of _GEO_H · dq, its correction
# a = -(JᵀWJ + λI)⁻¹ JᵀW f'' added as dq + a / 2 where 2|a| <= _GEO_ALPHA |dq| (their α = 0.75). It follows the
# valley's curve; elsewhere it costs a pose an iteration for few iterations saved (see _attempt).
_GEO_H = 0.1
_GEO_ALPHA = 0.75
# A free attempt (_frees_limits) whose cost fell below _OUT_COST (errors of ~3 cm | 0.03 rad) with a coordinate
# _OUT_MARGIN [rad] outside its limits, no turn by 2π bringing it inside (_outside), is converging to a solution the
# limits exclude: it is given up there (replayed 2026-12-18, 3,000 targets, seed 1, LM-iteration p99 / mean: Puma 560
# 83 / 13.7 -> 68 / 13.0, the toolbox's IRB140 176 -> 159, Orion5 123 -> 115; 4 of 1,216 free attempts that would
# have succeeded were given up on 500 Puma targets, 1,077 of 8,463 iterations saved on those that failed). The margin
# 0.05 rad, not 0.2 (2026-12-18, with _MU_UP 10; cold, 10,000 targets, seeds 0-4, LM-iteration p99 / mean): Puma 560
# 69 / 70 / 72 / 65 / 70 -> 68 / 66 / 67 / 62 / 67, mean 12.9 -> 12.7; Stanford 31 / 33 / 32 / 32 / 33 -> 28 / 29 /
# 29 / 29 / 29, mean 9.2 -> 9.0; all solved. 0.02 about the same, 0 lost a Puma target (seed 2). Arms without free
# attempts (UR5, FANUC, Panda) are unchanged.
_OUT_COST = 1e-3
_OUT_MARGIN = 0.05
_TABLE_FIRST = 8  # restarts that take the start table's entries; later ones are uniform random starts
_STEP_MAX = 1.0  # largest joint step of an iteration [rad | m]: a longer one is scaled down (the same direction)
_TWO_PI = 2.0 * math.pi


@njit(cache=True, inline="always")
def _rand(state):  # pragma: no cover - compiled
    """A uniform float in [0, 1) from a splitmix64 generator (Steele, Lea & Flood, OOPSLA 2014); state: uint64 (1,)."""
    z = state[0] + np.uint64(0x9E3779B97F4A7C15)
    state[0] = z
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@njit(cache=True, inline="always")
def _log_err(Tt, T, e):  # pragma: no cover - compiled
    """e (6,) <- [p_t − p; log(R_t · Rᵀ)], the world-frame pose error of T (3, 4) towards Tt (4, 4)."""
    for r in range(3):
        e[r] = Tt[r, 3] - T[r, 3]
    # E = R_t · Rᵀ
    E00 = Tt[0, 0] * T[0, 0] + Tt[0, 1] * T[0, 1] + Tt[0, 2] * T[0, 2]
    E01 = Tt[0, 0] * T[1, 0] + Tt[0, 1] * T[1, 1] + Tt[0, 2] * T[1, 2]
    E02 = Tt[0, 0] * T[2, 0] + Tt[0, 1] * T[2, 1] + Tt[0, 2] * T[2, 2]
    E10 = Tt[1, 0] * T[0, 0] + Tt[1, 1] * T[0, 1] + Tt[1, 2] * T[0, 2]
    E11 = Tt[1, 0] * T[1, 0] + Tt[1, 1] * T[1, 1] + Tt[1, 2] * T[1, 2]
    E12 = Tt[1, 0] * T[2, 0] + Tt[1, 1] * T[2, 1] + Tt[1, 2] * T[2, 2]
    E20 = Tt[2, 0] * T[0, 0] + Tt[2, 1] * T[0, 1] + Tt[2, 2] * T[0, 2]
    E21 = Tt[2, 0] * T[1, 0] + Tt[2, 1] * T[1, 1] + Tt[2, 2] * T[1, 2]
    E22 = Tt[2, 0] * T[2, 0] + Tt[2, 1] * T[2, 1] + Tt[2, 2] * T[2, 2]
    vx = 0.5 * (E21 - E12)
    vy = 0.5 * (E02 - E20)
    vz = 0.5 * (E10 - E01)
    s = math.sqrt(vx * vx + vy * vy + vz * vz)  # sin θ
    c = 0.5 * (E00 + E11 + E22 - 1.0)  # cos θ
    theta = math.atan2(s, c)
    if c > -0.5:
        # θ < 120°: the skew part is accurate; θ / sin θ -> 1 as θ -> 0
        k = theta / s if s > 1e-300 else 1.0
        e[3] = k * vx
        e[4] = k * vy
        e[5] = k * vz
        return
    # Near π the skew part vanishes: take the axis from the symmetric part (R + Rᵀ)/2 − cos θ·I = (1 − cos θ)·u·uᵀ,
    # using its largest diagonal entry, and the axis sign from the skew part.
    omc = 1.0 - c
    if E00 >= E11 and E00 >= E22:
        ux = math.sqrt(max((E00 - c) / omc, 0.0))
        uy = 0.5 * (E01 + E10) / (omc * ux)
        uz = 0.5 * (E02 + E20) / (omc * ux)
    elif E11 >= E22:
        uy = math.sqrt(max((E11 - c) / omc, 0.0))
        ux = 0.5 * (E01 + E10) / (omc * uy)
        uz = 0.5 * (E12 + E21) / (omc * uy)
    else:
        uz = math.sqrt(max((E22 - c) / omc, 0.0))
        ux = 0.5 * (E02 + E20) / (omc * uz)
        uy = 0.5 * (E12 + E21) / (omc * uz)
    if ux * vx + uy * vy + uz * vz < 0.0:
        ux, uy, uz = -ux, -uy, -uz
    e[3] = theta * ux
    e[4] = theta * uy
    e[5] = theta * uz


@njit(cache=True, inline="always")
def _norms(e, w):  # pragma: no cover - compiled
    """(position error [m], rotation error [rad], cost Σ w·e²) over the rows the mask keeps (w != 0)."""
    pe = 0.0
    re = 0.0
    cost = 0.0
    for r in range(6):
        if w[r] != 0.0:
            cost += w[r] * e[r] * e[r]
            if r < 3:
                pe += e[r] * e[r]
            else:
                re += e[r] * e[r]
    return math.sqrt(pe), math.sqrt(re), cost


@njit(cache=True, inline="always")
def _toward(x, lo, hi):  # pragma: no cover - compiled
    """x [rad] turned towards the range [lo, hi]: above it the largest x − 2πk <= hi, below it the smallest x + 2πk >=
    lo, else x itself; inside the range whenever some turn of x is."""
    if x > hi:
        return x - _TWO_PI * math.ceil((x - hi) / _TWO_PI)
    if x < lo:
        return x + _TWO_PI * math.ceil((lo - x) / _TWO_PI)
    return x


@njit(cache=True, inline="always")
def _project(q, L, free):  # pragma: no cover - compiled
    """q (n,) <- q moved into its limits: clamped, wrapped by 2π (mode 1) or left alone (mode 2, and with free a
    clamped revolute coordinate: a free attempt's, _frees_limits)."""
    for j in range(q.shape[0]):
        mode = L[j, 2]
        lo = L[j, 0]
        hi = L[j, 1]
        if mode == 2.0 or (free and mode == 0.0 and L[j, 3] == 1.0):
            continue
        if mode == 1.0:
            q[j] = _toward(q[j], lo, hi)  # the range covers a full turn: this representative lies inside it
        if q[j] > hi:
            q[j] = hi
        elif q[j] < lo:
            q[j] = lo


@njit(cache=True, inline="always")
def _factor(A, lam, fixed, M, inv, n):  # pragma: no cover - compiled
    """The LDLᵀ factorisation of A + lam·I (n, n), A's upper triangle read (A may be M itself), with the `fixed`
    coordinates' rows and columns replaced by the identity's, so that a solve holds them (Δq_j = 0): M (n, n) <- L
    below the diagonal (unit diagonal, not stored) and L·D above it; inv (n,) <- 1 / D (0 for a fixed coordinate,
    1e300 for a pivot that is not positive).

    n is the size, passed as a constant where the caller knows it (6, 7): the loops then unroll. No square roots and
    one division a column, where a Cholesky factor takes a square root and a division a column and divisions in
    the solves (measured 2026-12-18, 6 × 6, numba loop, thread CPU: factor 313 -> 132 ns, solve 143 -> 45 ns)."""
    for j in range(n):
        if fixed[j]:
            for i in range(j + 1, n):
                M[i, j] = 0.0
                M[j, i] = 0.0
            inv[j] = 0.0
            continue
        d = A[j, j] + lam
        for k in range(j):
            d -= M[j, k] * M[k, j]
        r = 1.0 / d if d > 0.0 else 1e300
        inv[j] = r
        for i in range(j + 1, n):
            if fixed[i]:
                M[j, i] = 0.0
                M[i, j] = 0.0
                continue
            t = A[j, i]
            for k in range(j):
                t -= M[i, k] * M[k, j]
            M[j, i] = t
            M[i, j] = t * r


@njit(cache=True, inline="always")
def _backsolve(M, inv, g, fixed, x, n):  # pragma: no cover - compiled
    """x (n,) <- (L·D·Lᵀ)⁻¹ g for the factor from _factor (M, inv); fixed coordinates get 0."""
    for i in range(n):
        s = 0.0 if fixed[i] else g[i]
        for k in range(i):
            s -= M[i, k] * x[k]
        x[i] = s
    for i in range(n - 1, -1, -1):
        s = x[i] * inv[i]
        for k in range(i + 1, n):
            s -= M[k, i] * x[k]
        x[i] = s


@njit(cache=True, inline="always")
def _normal_eq(J, e, w, A, g, WJ, n):  # pragma: no cover - compiled
    """A (n, n) upper triangle <- Jᵀ W J, g (n,) <- Jᵀ W e over the kept rows; returns mean(diag A). WJ (6, n)
    scratch <- W · J. n as in _factor (a constant where the caller knows it).

    A row the mask drops (w = 0) adds exact zeros (J and e are finite), so each sum is the one over the kept rows,
    the same products in the same order, bit for bit; without a branch in the inner loops they compile to straight
    code (measured 2026-12-17, 6 joints: 486 -> 421 ns, 7 joints 629 -> 526 ns). Only the upper triangle is
    written (_factor reads no other); a constant n: 344 -> 214 ns (2026-12-18, 6 joints)."""
    for r in range(6):
        wr = w[r]
        for i in range(n):
            WJ[r, i] = wr * J[r, i]
    tr = 0.0
    for i in range(n):
        s = 0.0
        for r in range(6):
            s += WJ[r, i] * e[r]
        g[i] = s
        for j in range(i, n):
            s = 0.0
            for r in range(6):
                s += WJ[r, i] * J[r, j]
            A[i, j] = s
        tr += A[i, i]
    return tr / n


@njit(cache=True, inline="always")
def _step(J, e, w, A, g, WJ, M, inv, fixed, dq, q, L, free, mu, scale, moved, n):  # pragma: no cover - compiled
    """dq (n,) <- the damped step (JᵀWJ + λI) dq = JᵀWe, λ = mu · scale, under the active set of limits; A, g and
    scale = mean(diag JᵀWJ) (returned) formed again only when the point moved since, else the given scale is used
    (after a rejected step _attempt passes that step's length-cap ratio: see there).

    Active set: a coordinate at a limit whose step points outwards is held, and the step solved again, so limits act
    during the iteration instead of truncating a step computed without them (free: clamped revolute coordinates
    are not, a free attempt's, _frees_limits). n as in _factor."""
    if moved:
        scale = _normal_eq(J, e, w, A, g, WJ, n)
        if not scale > 0.0:
            scale = 1.0
    lam = mu * scale
    for j in range(n):
        fixed[j] = False
    for _ in range(n + 1):
        _factor(A, lam, fixed, M, inv, n)
        _backsolve(M, inv, g, fixed, dq, n)
        changed = False
        for j in range(n):
            if not fixed[j] and L[j, 2] == 0.0 and not (free and L[j, 3] == 1.0):
                if (q[j] <= L[j, 0] and dq[j] < 0.0) or (q[j] >= L[j, 1] and dq[j] > 0.0):
                    fixed[j] = True
                    changed = True
        if not changed:
            break
    return scale


@njit(cache=True, inline="always")
def _scratch(n, k):  # pragma: no cover - compiled
    """The 2-D work arrays of _attempt, allocated once per target:
    (T (3, 4), WJ (6, n), J (6, n), C (k + 1, 3, 4), axes (k, 3), orig (k, 3), A (n, n), M (n, n))."""
    return (
        np.empty((3, 4)),
        np.empty((6, n)),
        np.empty((6, n)),
        np.empty((k + 1, 3, 4)),
        np.empty((k, 3)),
        np.empty((k, 3)),
        np.empty((n, n)),
        np.empty((n, n)),
    )


@njit(cache=True, inline="always")
def _merge(P, path, BT, C):  # pragma: no cover - compiled
    """C (k + 1, 3, 4) <- the chain's constant frames between its k motions (top 3 × 4 rows): C[0] = base · pre of
    path[0], C[m] = post of path[m − 1] · pre of path[m], C[k] = post of path[k − 1] · tool (P's layout in
    compiled.py). The pose is then C[0] · M_0(q) · C[1] · … · M_{k−1}(q) · C[k]: one constant product a link where
    _kernels._fk_into makes two, the same transform rounded differently (~1e-16; the result is verified with
    _fk_into). Built once per solve: ~k + 1 products, against two per link in every fk of every iteration."""
    k = path.shape[0]
    for r in range(3):
        for c in range(4):
            C[0, r, c] = BT[0, r, c]
    for m in range(k):
        i = path[m]
        _mul_const(C[m], P, i, 0)
        for r in range(3):
            for c in range(4):
                C[m + 1, r, c] = P[i, 12 + 4 * r + c]
    _mul_full(C[k], BT[1])


@njit(cache=True, inline="always")
def _pose(C, P, path, q, T, axes, orig):  # pragma: no cover - compiled
    """T (3, 4) <- the tool pose at q from the merged chain C (_merge); axes, orig (k, 3) <- each motion's world
    axis and origin before it (what _kernels._jacobian_cols builds J from)."""
    for r in range(3):
        for c in range(4):
            T[r, c] = C[0, r, c]
    for m in range(path.shape[0]):
        for r in range(3):
            axes[m, r] = T[r, 2]
            orig[m, r] = T[r, 3]
        _motion(T, P, path[m], q)
        _mul_full(T, C[m + 1])


@njit(cache=True, inline="always")
def _outside(q, L):  # pragma: no cover - compiled
    """How far q (n,) lies outside the limits of its clamped revolute coordinates (those a free attempt frees,
    _frees_limits) [rad]: the largest over them of the distance from q_j, or from q_j turned by 2π towards the range,
    to the nearest limit; 0 when every such coordinate has a turn inside its limits."""
    far = 0.0
    for j in range(q.shape[0]):
        if L[j, 2] != 0.0 or L[j, 3] != 1.0:
            continue
        lo = L[j, 0]
        hi = L[j, 1]
        c = _toward(q[j], lo, hi)
        if lo <= c <= hi:
            continue
        d = min(abs(q[j] - lo), abs(q[j] - hi), abs(c - lo), abs(c - hi))
        far = max(far, d)
    return far


@njit(cache=True, inline="always")
def _wrist_flip(P, path, q, qf):  # pragma: no cover - compiled
    """qf (n,) <- q with the chain's last three motions at the wrist's other solution, (v4 + π, −v5, v6 + π) in their
    joint values v = mult · q + offset: the same tool pose where they are revolute joints whose axes meet, axis 5
    perpendicular to axes 4 and 6 (a spherical wrist; Craig, Introduction to Robotics, 3rd ed., §4.7, the PUMA 560's
    flipped wrist), another pose elsewhere (the caller compares the two). Returns False, qf not made, when there are
    fewer than three motions, a prismatic one among the last three, or two of them driven by one coordinate.

    Measured 2026-12-18 (an experiment copy of the kernel, cold, 10,000 targets, seeds 0-3): of the Puma 560's free
    attempts given up near a solution outside the limits (seed 1), q5 (±100°) was outside in 48% and q4 (-110°..170°)
    in 39%; the flip brings such a q4 inside. The kernel's LM-iteration p99 / mean, seeds 0-3: Puma 68 / 66 / 67 / 62
    -> 55 / 56 / 59 / 54, 12.7 -> 11.6; Stanford 28 / 29 / 29 / 29 -> 26 / 25 / 25 / 26, 8.9 -> 8.65; all solved. Arms
    without free attempts (UR5, FANUC, Panda) never reach it; the cost test (at most twice the attempt's) counted the
    same at 1.5 and 4 in the experiment copy."""
    k = path.shape[0]
    if k < 3:
        return False
    i4, i5, i6 = path[k - 3], path[k - 2], path[k - 1]
    j4, j5, j6 = int(P[i4, 25]), int(P[i5, 25]), int(P[i6, 25])
    if P[i4, 24] > 0.5 or P[i5, 24] > 0.5 or P[i6, 24] > 0.5 or j4 == j5 or j5 == j6 or j4 == j6:
        return False
    if P[i4, 26] == 0.0 or P[i5, 26] == 0.0 or P[i6, 26] == 0.0:
        return False
    for j in range(q.shape[0]):
        qf[j] = q[j]
    qf[j4] += math.pi / P[i4, 26]
    qf[j5] = -qf[j5] - 2.0 * P[i5, 27] / P[i5, 26]
    qf[j6] += math.pi / P[i6, 26]
    return True


@njit(cache=True, inline="always")
def _accelerate(P, path, C, Tt, w, q, J, e, M, inv, fixed, dq, qn, en, T, axes, orig, f2, a):  # pragma: no cover
    """dq (n,) <- dq + a / 2, a the geodesic acceleration (the constants' comment above _GEO_H), unless 2|a| >
    _GEO_ALPHA |dq|. M, inv, fixed: the factor of the step's solve (_step); e (6,) the error at q, J (6, n) its
    Jacobian. Scratch: qn (n,), en (6,), T, axes, orig (the next trial point's pose overwrites them), f2 (6,), a
    (n,)."""
    n = q.shape[0]
    for j in range(n):
        qn[j] = q[j] + _GEO_H * dq[j]
    _pose(C, P, path, qn, T, axes, orig)
    _log_err(Tt, T, en)
    # f'' ≈ (2 / h) · ((f(q + h·dq) − f(q)) / h − J·dq), f(q + h·dq) − f(q) = e − en (e is the target minus f)
    for r in range(6):
        jd = 0.0
        for j in range(n):
            jd += J[r, j] * dq[j]
        f2[r] = (2.0 / _GEO_H) * ((e[r] - en[r]) / _GEO_H - jd)
    for j in range(n):
        s = 0.0
        for r in range(6):
            s -= w[r] * J[r, j] * f2[r]
        qn[j] = s
    _backsolve(M, inv, qn, fixed, a, n)
    aa = 0.0
    vv = 0.0
    for j in range(n):
        aa += a[j] * a[j]
        vv += dq[j] * dq[j]
    if 4.0 * aa <= _GEO_ALPHA * _GEO_ALPHA * vv:
        for j in range(n):
            dq[j] += 0.5 * a[j]


@njit(cache=True)
def _attempt(P, path, L, Tt, w, q, tol, max_iter, Wv, Wm, fixed, res, mu0, far, stall, free):  # pragma: no cover
    """One Levenberg–Marquardt run from q (n,), updated in place to the best point reached; mu0 the first damping,
    far the cost above which the short stall window applies (np.inf: never), stall False: no stall rule at all, the
    damping's floor _MU_MIN_NEAR and geodesic acceleration (a near miss's continuation, _NEAR), free True: a free
    attempt (_frees_limits), the clamped revolute coordinates unbounded.

    Scratch, allocated once per target: Wv (9, max(n, 6)) vectors, Wm the tuple from _scratch (its C already
    _merge'd), fixed (n,). res (3,) <- position error, rotation error, cost at q. Returns (iterations, converged).

    No geodesic acceleration in an ordinary attempt, only in a near miss's continuation (stall False, _NEAR): its
    probe (one more pose, rotation log and back-substitution, ~0.8 µs, in 86% of the iterations) cost about half an
    iteration again and saved few iterations (2026-12-17, the iterations of every attempt from 40 starts on 1,000
    targets, replayed with the stall rule: mean / p99 per target Stanford 12.0 / 70 with it, 12.2 / 69 without, UR5
    14.0 / 77 and 14.8 / 84, Panda 17.2 / 158 and 19.0 / 187).
    """
    n = q.shape[0]
    T, WJ, J, C, axes, orig, A, M = Wm
    e = Wv[3, :6]
    en = Wv[4, :6]
    g = Wv[0, :n]
    dq = Wv[1, :n]
    qn = Wv[2, :n]
    inv = Wv[6, :n]
    _pose(C, P, path, q, T, axes, orig)
    _log_err(Tt, T, e)
    pe, re, cost = _norms(e, w)
    res[0], res[1], res[2] = pe, re, cost
    if pe <= tol and re <= tol:
        return 0, True
    _jacobian_cols(P, path, T, axes, orig, J)
    mu = mu0
    floor = _MU_MIN if stall else _MU_MIN_NEAR  # a near miss's continuation (see _NEAR)
    it = 0
    ring = Wv[5, :_STALL_WINDOW]  # ring[it % _STALL_WINDOW]: the cost after iteration it (0: at the start)
    ring[0] = cost
    moved = True  # the point moved since JᵀWJ and JᵀWe were formed (after a rejected step they still hold)
    scale = 1.0
    flip = 0  # 1: the next trial point qn is the wrist's other solution of q, not a step (below); 2: it was tried
    while it < max_iter:
        it += 1
        if flip != 1:
            # the linear algebra with n a constant for the common sizes: its loops unroll (see _factor)
            if n == 6:
                scale = _step(J, e, w, A, g, WJ, M, inv, fixed, dq, q, L, free, mu, scale, moved, 6)
            elif n == 7:
                scale = _step(J, e, w, A, g, WJ, M, inv, fixed, dq, q, L, free, mu, scale, moved, 7)
            else:
                scale = _step(J, e, w, A, g, WJ, M, inv, fixed, dq, q, L, free, mu, scale, moved, n)
            moved = False
            if not stall:
                _accelerate(P, path, C, Tt, w, q, J, e, M, inv, fixed, dq, qn, en, T, axes, orig, Wv[7, :6], Wv[8, :n])
            # Far from the solution a Gauss–Newton step can swing a joint by radians into another basin of the error;
            # capping the largest joint step keeps the attempt near its start (fewer stalls at limits, measured).
            big = 0.0
            for j in range(n):
                big = max(big, abs(dq[j]))
            cap = _STEP_MAX / big if big > _STEP_MAX else 1.0
            for j in range(n):
                qn[j] = q[j] + cap * dq[j]
            # If this step is rejected, the next λ is mu · cap, not mu · mean(diag JᵀWJ): the schedule was tuned with
            # it, and the mean diagonal there lost a Panda target of 10,000 and moved the iteration p99 both ways
            # (2026-12-18: Stanford 53 / 54 -> 53 / 53, Panda 110 / 114 -> 105 / 113, Puma 110 / 116 -> 113 / 118).
            scale = cap
            _project(qn, L, free)
        _pose(C, P, path, qn, T, axes, orig)
        _log_err(Tt, T, en)
        pe_n, re_n, cost_n = _norms(en, w)
        # the flipped wrist is the same pose, to rounding, where the three joints are a spherical wrist
        if cost_n < cost or (flip == 1 and cost_n <= 2.0 * cost):
            if flip == 1:
                flip = 2
            for j in range(n):
                q[j] = qn[j]
            _jacobian_cols(P, path, T, axes, orig, J)  # only at an accepted point: a rejected step needs no J
            e, en = en, e
            moved = True
            pe, re, cost = pe_n, re_n, cost_n
            res[0], res[1], res[2] = pe, re, cost
            if pe <= tol and re <= tol:
                return it, True
            if free and cost < _OUT_COST and _outside(q, L) > _OUT_MARGIN:
                # A free attempt nearing a solution that no turn by 2π brings inside the limits: given up, unless the
                # wrist's other solution of the same pose lies inside them (once an attempt): the next trial point.
                if flip != 0 or not _wrist_flip(P, path, q, qn) or _outside(qn, L) > _OUT_MARGIN:
                    return it, False
                flip = 1
            mu = max(mu * _MU_DOWN, floor)
        else:
            if flip == 1:
                return it, False  # another pose: the three joints are not a spherical wrist
            mu *= _MU_UP
            if mu > _MU_MAX:
                return it, False  # a local minimum (or a tol below what float64 can reach)
        slot = it % _STALL_WINDOW
        if stall and it >= _STALL_WINDOW and cost > _STALL_DROP * ring[slot]:
            return it, False  # crawling over the last window: a restart is cheaper
        if cost > far and it >= _STALL_SHORT and cost > _STALL_DROP * ring[(it - _STALL_SHORT) % _STALL_WINDOW]:
            return it, False
        ring[slot] = cost
    return it, False


@njit(cache=True, inline="always")
def _nearest_turn(q, ref, L):  # pragma: no cover - compiled
    """q (n,) <- each revolute coordinate moved by a multiple of 2π to the representative nearest ref that is still
    inside its limits (continuous joints: nearest ref)."""
    for j in range(q.shape[0]):
        if L[j, 3] == 0.0:
            continue  # prismatic: never wrapped
        m0 = math.floor((ref[j] - q[j]) / _TWO_PI + 0.5)
        best = q[j]
        best_d = abs(q[j] - ref[j])
        for dm in range(-1, 2):
            c = q[j] + _TWO_PI * (m0 + dm)
            if L[j, 2] != 2.0 and (c < L[j, 0] or c > L[j, 1]):
                continue
            d = abs(c - ref[j])
            if d < best_d:
                best = c
                best_d = d
        q[j] = best


@njit(cache=True, inline="always")
def _distance(a, b, L):  # pragma: no cover - compiled
    """|a − b| of two configurations (n,) [rad | m], the 2-norm of the SI values (as ik_solutions orders them), a
    revolute joint that turns fully (limit mode 1 or 2) measured the shorter way round: to the nearest multiple of 2π
    by a floor, where a float % (a libm fmod call and a sign fix) made 8 restarts' ordering (_next_entry) cost 29-45
    µs on the UR5, whose joints all turn fully, as much as ~20 LM iterations (2026-12-18, numba loop, thread CPU,
    load 2.5-3.6, the two alternately: 29 / 45 -> 12 / 10 µs)."""
    s = 0.0
    for j in range(a.shape[0]):
        d = a[j] - b[j]
        if L[j, 3] == 1.0 and L[j, 2] != 0.0:
            d -= _TWO_PI * math.floor(d * (1.0 / _TWO_PI) + 0.5)
        s += d * d
    return math.sqrt(s)


@njit(cache=True, inline="always")
def _rank_table(Tt, w, starts, poses, L, q0, first, e):  # pragma: no cover - compiled
    """The restart order's state, made at a solve's first restart: order (3, K), row 0 each entry's rank by its
    masked pose cost towards Tt (0: nearest, ties by index), row 1 its distance from the starts tried so far (here
    q0 (n,), attempt 0's start), row 2 1.0 for an entry already tried (first, a cold solve's entry, or none: -1).
    e (6,) scratch."""
    K = starts.shape[0]
    order = np.empty((3, K))
    cost = order[2]  # the costs first, then the tried flags
    for k in range(K):
        _log_err(Tt, poses[k], e)
        cost[k] = _norms(e, w)[2]
    for k in range(K):
        r = 0
        for j in range(K):
            if cost[j] < cost[k] or (cost[j] == cost[k] and j < k):
                r += 1
        order[0, k] = r
    for k in range(K):
        order[1, k] = _distance(starts[k], q0, L)
        order[2, k] = 1.0 if k == first else 0.0
    return order


@njit(cache=True, inline="always")
def _next_entry(order, starts, L):  # pragma: no cover - compiled
    """The table entry a restart takes (an untried one must be left): the lowest rank / K − distance / (the largest
    distance), where distance is the entry's from the nearest start tried so far (_rank_table's order, updated here:
    the entry is marked tried and the distances shortened by it). A near pose is a good start, but after a failed one
    a start far from it leads into another basin more often than the next-nearest pose does (2026-12-17: every
    attempt of 1,000 targets from all 32 entries recorded, restarts replayed; LM-iteration p99 per target, table
    order 84 (UR5) and 69 (Stanford), this order 60 and 66, by nearness alone 74 and 130)."""
    K = starts.shape[0]
    far = 0.0
    for k in range(K):
        if order[2, k] == 0.0:
            far = max(far, order[1, k])
    pick = -1
    low = np.inf
    for k in range(K):
        if order[2, k] == 0.0:
            score = order[0, k] / K - (order[1, k] / far if far > 0.0 else 0.0)
            if score < low:
                low = score
                pick = k
    order[2, pick] = 1.0
    for k in range(K):
        order[1, k] = min(order[1, k], _distance(starts[k], starts[pick], L))
    return pick


@njit(cache=True, inline="always")
def _frees_limits(L, w):  # pragma: no cover - compiled
    """Whether free attempts apply to the limits L (n, 4) and mask w (6,): attempts with every clamped revolute
    coordinate unbounded (_attempt's free), their solutions turned into the limits (_turn_inside). Not where no
    coordinate is a clamped revolute one, nor on an arm redundant for the mask (more coordinates than rows w keeps).

    A non-redundant arm has isolated solutions; free of its limits, an attempt converges to one of them far more
    often than an attempt held at the limits does, and the solution, turned by 2π (_turn_inside), is often inside
    them: the limits of the Puma 560 (270° for q2 and q3, 200° for q5) make an attempt from its start table stall at a
    limit on most of its hardest targets (their solutions near a limit). Measured 2026-12-18 (the 100 of 10,000
    targets, seed 1, whose solves took most iterations; every attempt from the 32 table entries): 6.9% of the
    attempts held at the limits succeed, 21.7% of the free ones end at a solution inside them. A redundant arm's
    solutions form a manifold the free attempt ends anywhere on, mostly outside the limits (the Panda's iteration p99
    135 -> 243 when free), so it keeps its limits."""
    n = L.shape[0]
    rows = 0
    for r in range(6):
        if w[r] != 0.0:
            rows += 1
    some = False
    for j in range(n):
        if L[j, 2] == 0.0 and L[j, 3] == 1.0:
            some = True
    return some and n <= rows


@njit(cache=True, inline="always")
def _frees(attempt, first, restarts):  # pragma: no cover - compiled
    """Whether an attempt runs free of the limits (where _frees_limits allows): a cold solve's first attempt (when
    restarts may follow), the table's restarts, and every second random restart after them. A warm solve's first
    attempt (from q0: a jog, a path sample) and the other random restarts keep the limits: held at them an attempt
    ends at the nearest pose inside them, which a solve without restarts reports. Replayed 2026-12-18 (2,000 targets,
    seed 1, LM-iteration p99 / max, the schedule of before -> this one): Puma 560 134 / 698 -> 83 / 354, Stanford
    55 / 325 -> 36 / 163, the toolbox's IRB140 267 / 1412 -> 179 / 2175, KR5 136 -> 117, Orion5 220 -> 124; every
    attempt free: 81 / 204, 36 / 190, 175 / 2755."""
    if attempt == 0:
        return first >= 0 and restarts > 0
    return attempt <= _TABLE_FIRST or attempt % 2 == 0


@njit(cache=True, inline="always")
def _turn_inside(q, L):  # pragma: no cover - compiled
    """q (n,) <- each clamped revolute coordinate outside its limits turned by a multiple of 2π into them where one
    lands inside (the same pose); returns whether every coordinate is then inside its limits."""
    inside = True
    for j in range(q.shape[0]):
        lo = L[j, 0]
        hi = L[j, 1]
        if L[j, 2] == 0.0 and L[j, 3] == 1.0:
            c = _toward(q[j], lo, hi)
            if lo <= c <= hi:
                q[j] = c
        if L[j, 2] != 2.0 and not (lo <= q[j] <= hi):
            inside = False
    return inside


@njit(cache=True, nogil=True)
def _solve_core(P, path, BT, L, Tt, S, q_start, q_ref, out):  # pragma: no cover - compiled
    """Solve one target Tt (4, 4) with the parameters S (see the module docstring) from q_start (n,), revolute results
    moved nearest q_ref (n,), into out (n + NI,)."""
    n = L.shape[0]
    tol = S[0]
    max_iter = int(S[1])
    restarts = int(S[2])
    w = S[NS : NS + 6]
    state = np.empty(1, dtype=np.uint64)
    state[0] = np.uint64(int(S[3]))
    q = np.empty(n)
    best = np.empty(n)
    k = path.shape[0]
    Wv = np.empty((9, max(n, 6)))
    Wm = _scratch(n, k)
    _merge(P, path, BT, Wm[3])
    fixed = np.zeros(n, dtype=np.bool_)
    res = np.empty(3)
    K = int(S[NS + 6]) if S.shape[0] > NS + 6 else 0
    at = NS + 6 + NT
    starts = S[at : at + K * n].reshape((K, n))
    poses = S[at + K * n : at + K * (n + 12)].reshape((K, 3, 4))
    first = -1  # the table entry a cold solve starts from
    if K > 0 and S[NS + 7] > 0.5:
        e = Wv[3, :6]
        low = np.inf
        w_rot = min(w[3], w[4], w[5])
        for k in range(K):
            Tk = poses[k]
            # A lower bound of the entry's cost first, without the rotation log: the position terms, plus
            # min(rotation weights) · 2(1 − cos θ) <= Σ w·e² over the rotation rows (2(1 − cos θ) <= θ², and
            # 2(1 − cos θ) = 3 − trace(R_t · R_kᵀ)). An entry it already puts above the best one so far is skipped;
            # the margin keeps rounding from skipping a near tie, so the entry chosen is the one the full scan chose.
            lb = 0.0
            for r in range(3):
                d = Tt[r, 3] - Tk[r, 3]
                lb += w[r] * d * d
            if w_rot > 0.0:
                tr = 0.0
                for r in range(3):
                    for c in range(3):
                        tr += Tt[r, c] * Tk[r, c]
                lb += w_rot * max(3.0 - tr, 0.0)
            if lb * (1.0 - 1e-9) - 1e-12 >= low:
                continue
            _log_err(Tt, Tk, e)
            c = _norms(e, w)[2]
            if c < low:
                low = c
                first = k
        for j in range(n):
            q[j] = starts[first, j]
    else:
        for j in range(n):
            q[j] = q_start[j]
    _project(q, L, False)
    frees = restarts > 0 and _frees_limits(L, w)  # none for a polish (no restarts)
    best_cost = np.inf
    apart = np.empty(n)  # the best end point at least _NEAR_APART from best's
    apart_cost = np.inf
    total = 0
    used = 0
    ok = False
    order = np.empty((3, 0))  # the table's ranks and distances, made at the first restart (_rank_table)
    for attempt in range(restarts + 1):
        if attempt > 0:
            used = attempt
            # the table first, then uniform random starts: a target near the limits may need one
            if attempt <= _TABLE_FIRST and attempt <= K - (1 if first >= 0 else 0):
                if attempt == 1:
                    for j in range(n):  # attempt 0's start again: the table entry, or q_start inside the limits
                        q[j] = starts[first, j] if first >= 0 else q_start[j]
                    _project(q, L, False)
                    order = _rank_table(Tt, w, starts, poses, L, q, first, Wv[3, :6])
                k = _next_entry(order, starts, L)
                for j in range(n):
                    q[j] = starts[k, j]
            else:
                for j in range(n):
                    lo = L[j, 0]
                    hi = L[j, 1]
                    if not (math.isfinite(lo) and math.isfinite(hi)):
                        lo, hi = -math.pi, math.pi
                    q[j] = lo + (hi - lo) * _rand(state)
        mu0 = _MU0_WARM if attempt == 0 and first < 0 else _MU0
        far = _STALL_FAR if first >= 0 and 1 <= attempt <= _TABLE_FIRST else np.inf  # a cold solve's table restarts
        free = frees and _frees(attempt, first, restarts)
        iters, ok = _attempt(P, path, L, Tt, w, q, tol, max_iter, Wv, Wm, fixed, res, mu0, far, True, free)
        if free:
            if not _turn_inside(q, L):  # a solution (or end point) outside the limits: q moved into them, its cost
                ok = False
                _project(q, L, False)
                _pose(Wm[3], P, path, q, Wm[0], Wm[4], Wm[5])
                _log_err(Tt, Wm[0], Wv[3, :6])
                res[0], res[1], res[2] = _norms(Wv[3, :6], w)
        total += iters
        if ok or res[2] < best_cost:
            if best_cost < _NEAR and _distance(q, best, L) >= _NEAR_APART:
                apart_cost = best_cost
                for j in range(n):
                    apart[j] = best[j]
            best_cost = res[2]
            for j in range(n):
                best[j] = q[j]
        elif res[2] < min(apart_cost, _NEAR) and _distance(q, best, L) >= _NEAR_APART:
            apart_cost = res[2]
            for j in range(n):
                apart[j] = q[j]
        if ok:
            break
    for again in range(2):
        # The best attempt ended within ~1e-4 of the target, crawling: the stall rule gave it up, restarts did no
        # better. Its point is continued without the stall rule, then the best one apart from it (see _NEAR).
        start = best if again == 0 else apart
        if ok or (best_cost if again == 0 else apart_cost) >= _NEAR:
            break
        for j in range(n):
            q[j] = start[j]
        iters, ok = _attempt(P, path, L, Tt, w, q, tol, _NEAR_ITER, Wv, Wm, fixed, res, _MU0_NEAR, np.inf, False, False)
        total += iters
        if ok or res[2] < best_cost:
            best_cost = res[2]
            for j in range(n):
                best[j] = q[j]
    _nearest_turn(best, q_ref, L)
    # Verify at the returned q: the residual recomputed from scratch and the limits checked inclusively.
    T = Wm[0]
    e = Wv[3, :6]
    _fk_into(P, path, BT, best, T)  # the chain's own fk, not the iterations' merged one: fk's answer is verified
    _log_err(Tt, T, e)
    pe, re, _ = _norms(e, w)
    inside = True
    for j in range(n):
        if L[j, 2] != 2.0 and not (L[j, 0] <= best[j] <= L[j, 1]):
            inside = False
    for j in range(n):
        out[j] = best[j]
    out[n] = pe
    out[n + 1] = re
    out[n + 2] = total
    out[n + 3] = used
    out[n + 4] = 1.0 if (pe <= tol and re <= tol and inside) else 0.0


@njit(cache=True, inline="always")
def _finite_target(T, q):  # pragma: no cover - compiled
    """0 when T (4, 4) and q (n,) are finite, else BAD_TARGET or BAD_Q0 (the first that is not)."""
    for r in range(4):
        for c in range(4):
            if not math.isfinite(T[r, c]):
                return BAD_TARGET
    for j in range(q.shape[0]):
        if not math.isfinite(q[j]):
            return BAD_Q0
    return 0


@njit(cache=True, nogil=True)
def solve(G, Tt, q0, out):  # pragma: no cover - compiled
    """One target: Tt (4, 4), q0 (n,) the start and the reference, out (n + NI,); the chain, limits and S packed in G
    (ik._pack_single: one array argument where five cost numba's dispatch ~0.4 µs each).

    Returns 0, or BAD_TARGET / BAD_Q0 (nothing solved) when Tt / q0 has a non-finite entry: checking here costs
    nothing, where numpy's isfinite reductions cost microseconds a call (ik raises the error).
    """
    n = int(G[0])
    nj = int(G[1])
    k = int(G[2])
    o = 4
    path = np.empty(k, dtype=np.int64)
    for m in range(k):
        path[m] = int(G[o + m])
    o += k
    P = G[o : o + 28 * nj].reshape((nj, 28))
    o += 28 * nj
    BT = G[o : o + 32].reshape((2, 4, 4))
    o += 32
    L = G[o : o + 4 * n].reshape((n, 4))
    o += 4 * n
    S = G[o : o + int(G[3])]
    bad = _finite_target(Tt, q0)
    if bad == 0:
        _solve_core(P, path, BT, L, Tt, S, q0, q0, out)
    return bad


@njit(cache=True, nogil=True)
def solve_range(P, path, BT, L, Tts, S, starts, out, lo, hi):  # pragma: no cover - compiled
    """Targets lo <= i < hi of Tts (N, 4, 4), each solved exactly as `solve` would from starts[i, :n] with revolute
    results nearest starts[i, n:] (starts (N, 2n)); out (N, n + NI). Releases the GIL, so ik.py can run several
    ranges at once on threads of its own (a dynamic schedule, see _threads.run_chunks)."""
    n = L.shape[0]
    for i in range(lo, hi):
        _solve_core(P, path, BT, L, Tts[i], S, starts[i, :n], starts[i, n:], out[i])


@njit(cache=True, nogil=True)
def solve_path(P, path, BT, L, Tts, S, q_prev, limit, k0, out, info):  # pragma: no cover - compiled
    """Warm-started samples of a path: sample k of Tts (M, 4, 4), for k = k0, k0 + 1, …, solved as `solve` would from
    the previous sample's answer (q_prev (n,) for k0), into out[k] (M, n) and info[k] (M, NI).

    Stops at the first sample that is not solved or whose answer moves a joint by more than limit (n,) from the
    previous one (not checked for k = 0) and returns its index, M when every sample passed; q_prev ends as the last
    accepted answer. cartesian_path handles the sample it stopped at (subdivision, the reason) and calls again.
    """
    M = Tts.shape[0]
    n = L.shape[0]
    row = np.empty(n + NI)
    for k in range(k0, M):
        _solve_core(P, path, BT, L, Tts[k], S, q_prev, q_prev, row)
        for j in range(NI):
            info[k, j] = row[n + j]
        for j in range(n):
            out[k, j] = row[j]
        if row[n + 4] < 0.5:
            return k
        if k > 0:
            for j in range(n):
                # not (d <= limit): a NaN limit counts as a jump, as in trajectory._jump
                if not (abs(row[j] - q_prev[j]) - limit[j] <= 0.0):
                    return k
        for j in range(n):
            q_prev[j] = row[j]
    return M
