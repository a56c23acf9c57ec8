"""Compiled closed-form IK answers (numba): every solution of a target, or the one nearest a start, in one call.

`closed_form` (ik_solutions with mode ALL, ik's closed-form path with NEAREST / NEAREST_WARM) does all the exact
work in compiled code: the roots (_ik_analytic_kernels.solve_all, each verified by fk), every 2π representative the
revolute limits allow, the limits, a numerical polish (_ik_kernels._solve_core without restarts: one warm attempt) of
a candidate only when its verified residual is above tol, duplicates and the order by distance. Nothing is returned
that fk has not verified at tol; Python only reads the rows and names them. A
change to _ik_kernels' solver (which closed_form inlines) or to _ik_analytic_kernels compiles closed_form again: _jit
keys numba's cache on the sources of every kernel a kernel calls.

A robot's constants for one mask and one set of settings come as two flat arrays, F and Ix (ik_analytic.kernel_pack),
because a warm numba call costs ~0.4 µs per array argument on the 2-core test machine (measured 2026-12-17: 2.2 µs
with 3 arguments, 7.9 µs with 17):
    F (float64): S (NS + 6) | S_polish (NS + 6) | vec (10) | add (n) | L (n, 4) | G (m, 4, 4) | P (j, 28) | BT (2, 4, 4)
    Ix (int64):  n, kind, m, j, k | idx (4) | rev (n; 1 for a revolute coordinate) | path (k)
S and L are _ik_kernels' (S: the head of its S, without the start table; S_polish: S without restarts), kind … rev
_ik_analytic_kernels', P, path, BT fk.packed's.

One kernel with a mode, not one per task: each compiled kernel links in (and optimises again) the code of solve_all
and of the numerical solver it calls, so a second kernel cost as much compile time again (benchmarks/bench_compile.py,
docs/benchmarks.md).
"""

from __future__ import annotations

import math

import numpy as np

from . import _ik_analytic_kernels as K
from ._ik_kernels import NI, NS, _finite_target, _log_err, _norms, _solve_core
from ._jit import njit

NF = 2 * (NS + 6) + 10  # F's fixed head: S, S_polish, vec
NH = 9  # Ix's fixed head: n, kind, m, j, k, idx
CODES = 16  # configuration codes (K.CODE_* bits)
NOT_FOUND = 3  # _nearest's return code when no candidate verified (ik.py then says why); 1, 2: _ik_kernels.BAD_*
ALL = 0  # closed_form's modes: every solution (_all)
NEAREST = 1  # the solution nearest q (_nearest), cold: q is only the reference
NEAREST_WARM = 2  # the same, but a q that already meets the target is the answer
SAME = 1e-7  # [rad | m] solutions closer than this on every coordinate are one (a double root found twice)
MAX_EXPANDED = 256  # cap on the 2π representatives of one root
NARROW = 6.0  # [rad] a revolute range at most this wide (2π − 0.28) holds one value modulo 2π of a q inside it
_TWO_PI = 2.0 * math.pi


@njit(cache=True, inline="always")
def _unpack(F, Ix):  # pragma: no cover - compiled
    """The arrays packed in F and Ix (module docstring): (S, S_polish, vec, add, L, G, P, BT, idx, rev, path).
    Inlined: a caller's view that dies in the block it was made in costs nothing (numba prunes its reference
    counts there), so S (read once) and S_polish (used only to polish) cost nothing in _all."""
    n = Ix[0]
    m = Ix[2]
    j = Ix[3]
    k = Ix[4]
    S = F[0 : NS + 6]
    Sp = F[NS + 6 : 2 * (NS + 6)]
    vec = F[2 * (NS + 6) : NF]
    o = NF
    add = F[o : o + n]
    o += n
    L = F[o : o + 4 * n].reshape((n, 4))
    o += 4 * n
    G = F[o : o + 16 * m].reshape((m, 4, 4))
    o += 16 * m
    P = F[o : o + 28 * j].reshape((j, 28))
    o += 28 * j
    BT = F[o : o + 32].reshape((2, 4, 4))
    idx = Ix[5:NH]
    rev = Ix[NH : NH + n]  # 1 where revolute (a view: an array of bools was an allocation a call)
    path = Ix[NH + n : NH + n + k]
    return S, Sp, vec, add, L, G, P, BT, idx, rev, path


@njit(cache=True)
def _residual(P, path, BT, Tt, w, q, W, qv, T, e):  # pragma: no cover - compiled
    """(position error [m], rotation error [rad]) of fk(q) towards Tt over the rows of w; T (3, 4), e (6,) scratch,
    W, qv the frames of the previous call (_ik_analytic_kernels.fk_resume: the links q shares with it are not
    evaluated again, and the result has the same bits as a whole fk)."""
    K.fk_resume(P, path, BT, q, W, qv, T, T, -1, 0)  # no known cos and sin
    _log_err(Tt, T, e)
    pe, re, _ = _norms(e, w)
    return pe, re


@njit(cache=True)
def _turns(buf, i, L, base, b, cnt):  # pragma: no cover - compiled
    """base[b] (n,), cnt (n+,) <- per coordinate of x = buf[i, :n] (n = L's rows) the lowest value ≡ x modulo 2π inside
    its limits and how many such values there are (a revolute joint with finite limits; others: x itself, 1 inside
    the limits, 0 outside); returns the number of combinations, at most MAX_EXPANDED. (The row by its index: a view
    of it costs numba a reference count, an atomic increment and decrement, more than this loop's arithmetic.)
    An x inside a range at most NARROW wide is its only value there, and the division (this loop's cost) is skipped:
    ceil((lo − x)/2π − 1e-12) is 0 (an int, in numba as in Python: the quotient lies in [−0.96, 0]), so the formula
    gives x + 0.0 (x itself, but +0.0 for −0.0), and x + 2π > hi."""
    total = 1
    for j in range(L.shape[0]):
        lo = L[j, 0]
        hi = L[j, 1]
        c = 0
        x = buf[i, j]
        first = x
        if L[j, 3] == 1.0 and L[j, 2] != 2.0:
            if lo <= x <= hi and hi - lo <= NARROW:
                first = x + 0.0
                c = 1
            else:
                first = x + _TWO_PI * math.ceil((lo - x) / _TWO_PI - 1e-12)
                while first + _TWO_PI * c <= hi + 1e-12:
                    c += 1
        elif L[j, 2] == 2.0 or lo <= x <= hi:
            c = 1
        base[b, j] = first
        cnt[j] = c
        total = min(total * c, MAX_EXPANDED)
    return total


@njit(cache=True)
def _dup(q, buf, lo, k, rev, wrap):  # pragma: no cover - compiled
    """Whether q (n+,) equals one of the rows buf[lo : lo + k] within SAME on each of its first n coordinates
    (n = rev's length; revolute ones modulo 2π when wrap). One call a candidate, reading buf in place: a view of a
    row and a call for each pair cost more than the comparison (numba counts the references of every view). A
    difference |d| <= 3 is not wrapped: there (d + π) mod 2π − π is d but for rounding (d + π lies in [0.14, 6.15]),
    so it is above SAME exactly when d is (but within 1e-15 of SAME), and the float modulo (numba's fmod, ~1.4% of a
    Puma call's samples) is skipped: closed_form 4.74-4.84 -> 4.69-4.72 µs (docs/benchmarks.md, session 9)."""
    for o in range(lo, lo + k):
        same = True
        for j in range(rev.shape[0]):
            d = q[j] - buf[o, j]
            if wrap and rev[j] and abs(d) > 3.0:  # below 3 the wrap leaves |d| as it is, but for rounding
                d = (d + math.pi) % _TWO_PI - math.pi
            if abs(d) > SAME:
                same = False
                break
        if same:
            return True
    return False


@njit(cache=True)
def _order(d, lo, col, k, order, o):  # pragma: no cover - compiled
    """order[o : o + k] <- 0 … k-1 sorted by d[lo + i, col] (stable: insertion sort, k is small). (d, rows and
    offsets: a slice of d or order would be a view, which numba counts.)"""
    for i in range(k):
        order[o + i] = i
    for i in range(1, k):
        v = order[o + i]
        x = d[lo + v, col]
        j = i - 1
        while j >= 0 and d[lo + order[o + j], col] > x:
            order[o + j + 1] = order[o + j]
            j -= 1
        order[o + j + 1] = v


@njit(cache=True)
def _limit_break(q, L, out):  # pragma: no cover - compiled
    """out (3,) <- (j, value, limit) [rad | m] for the first joint j of q (n,) no 2π representative of which is
    inside its limits (value: the representative nearest the middle of the range; limit: the bound it passes). An x
    inside a range at most NARROW wide is inside, and the division is skipped (there round(((lo + hi)/2 − x)/2π) is
    0, which leaves x inside)."""
    for j in range(L.shape[0]):
        lo = L[j, 0]
        hi = L[j, 1]
        if L[j, 2] == 2.0:
            continue
        x = q[j]
        if L[j, 3] == 1.0 and not (lo <= x <= hi and hi - lo <= NARROW):
            x += _TWO_PI * round(((lo + hi) / 2 - x) / _TWO_PI)
        if not lo <= x <= hi:
            out[0] = j
            out[1] = x
            out[2] = hi if x > hi else lo
            return
    out[0] = -1.0


@njit(cache=True, nogil=True)
def closed_form(F, Ix, allowed, Tt, q, mode, out):  # pragma: no cover - compiled
    """mode ALL: _all(F, Ix, Tt, q, out), returns its (k_in, k_out, flags); NEAREST / NEAREST_WARM:
    _nearest(F, Ix, allowed, Tt, q, mode == NEAREST_WARM, out[0]), returns (its status, 0, 0). allowed (int): bit c
    set where configuration code c may be the answer (ik_analytic.allowed), only read by _nearest (an int costs
    numba's dispatch less than an array); out (rows, n + 7) for ALL, (1, n + 7) otherwise."""
    if mode == ALL:
        return _all(F, Ix, Tt, q, out)
    return _nearest(F, Ix, allowed, Tt, q, mode == NEAREST_WARM, out[0]), 0, 0


@njit(cache=True)
def _all(F, Ix, Tt, ref, out):  # pragma: no cover - compiled
    """Every distinct verified solution of Tt (4, 4) [m] into out (rows, n + 7), nearest ref (n,) [rad | m] first:
    q (n,), position error [m], rotation error [rad], configuration code, distance |q − ref| (2-norm of the SI values)
    and, on a row outside the limits, the joint that breaks one, its value and the limit (_limit_break).

    Returns (k_in, k_out, flags): rows 0 … k_in-1 are inside the limits (each root at every 2π representative the
    limits allow, verified at tol, polished first if its residual was above), rows k_in … k_in+k_out-1 are roots
    verified at tol that no representative brings inside the limits, each once (modulo 2π); flags: the roots'
    K.FLAG_* bits. k_in is -1 / -2 when Tt / ref has a non-finite entry (nothing solved). out must hold
    K.MAX_ROOTS · (the most representatives a root can have) + K.MAX_ROOTS rows (ik_analytic.kernel_pack's rows).
    Four allocations a call (buf, the workspace ws and vs, iv): the root finders and fk write into
    the workspace (_ik_analytic_kernels' module docstring), where they used to allocate ~40 arrays of their own. The
    loops make no views (rows by index, q copied), and only the arrays that the called kernels take are views, made
    once (iv's three parts by offset, the polish's and _limit_break's rows where they are used): each view costs
    numba a reference count (an atomic increment and decrement, ~20% of this kernel's samples on 2026-12-18 with
    ~45 views a call, docs/benchmarks.md).
    """
    bad = _finite_target(Tt, ref)
    if bad != 0:
        return -bad, 0, 0
    S, Sp, vec, add, L, G, P, BT, idx, rev, path = _unpack(F, Ix)
    n = add.shape[0]
    tol = S[0]
    w = S[NS : NS + 6]
    nr = out.shape[0]
    cap = nr - K.MAX_ROOTS
    # candidates from 0, roots outside the limits from cap, then the roots with their known angles (K.roots_into)
    buf = np.empty((nr + K.MAX_ROOTS, max(n + 7, 4 * n + 3)))
    rows = buf[nr:]
    ws = np.empty((K.WS + path.shape[0] + 1, 4, 4))
    vs = np.empty((K.NV, 16))
    k, flags = K.roots_into(Ix[1], G, idx, vec, add, rev, P, path, BT, Tt, ref, rows, ws, vs)  # checked below
    T = ws[0]  # the root finders' workspace is free again
    e = vs[0]
    q = vs[1]
    qv = vs[2]
    qv[0] = 0.0  # fk_resume holds no frames yet
    W = ws[K.WS :]
    iv = np.empty(3 * nr, dtype=np.int64)  # the count of each coordinate's values (_turns), its digit, the order
    dg = nr  # digit a at iv[dg + a]
    od = 2 * nr  # the order at iv[od:]
    k_in = 0
    k_out = 0
    for i in range(k):
        ri = nr + i  # the root's row in buf
        total = _turns(buf, ri, L, vs, 3, iv)  # the lowest values into vs[3]
        outside = total == 0  # then the root itself is verified once, and kept apart
        for a in range(n):
            iv[dg + a] = 0
        for _ in range(max(total, 1)):
            for a in range(n):
                q[a] = buf[ri, a] if outside else min(max(vs[3, a] + _TWO_PI * iv[dg + a], L[a, 0]), L[a, 1])
            # each representative verified at its own q (a 2π shift changes fk by rounding); those of one root
            # share their first joints, and the two wrist solutions of an arm pose their first three. _residual's
            # work written out: a call of it passed ten arrays, each reference counted (an atomic increment and
            # decrement) on every call; fk_resume gets _all's own arrays, which numba does not count again
            K.fk_resume(P, path, BT, q, W, qv, T, buf, ri, n + 3)  # with the root finder's cos and sin
            _log_err(Tt, T, e)
            pe, re, _ = _norms(e, w)
            if outside:
                if pe <= tol and re <= tol and not _dup(q, buf, cap, k_out, rev, True):
                    for a in range(n):
                        buf[cap + k_out, a] = q[a]
                    buf[cap + k_out, n] = pe
                    buf[cap + k_out, n + 1] = re
                    buf[cap + k_out, n + 2] = buf[ri, n + 2]
                    lim = vs[5]
                    _limit_break(q, L, lim)
                    for a in range(3):
                        buf[cap + k_out, n + 4 + a] = lim[a]
                    k_out += 1
                continue
            if not (pe <= tol and re <= tol):
                polished = vs[4]  # n + NI <= 11 entries
                _solve_core(P, path, BT, L, Tt, Sp, q, q, polished)
                pe = polished[n]
                re = polished[n + 1]
                ok = polished[n + 4] > 0.5
                for a in range(n):
                    q[a] = polished[a]
            else:
                ok = True
            a = n - 1  # the next combination: the last coordinate fastest
            while a >= 0:
                iv[dg + a] += 1
                if iv[dg + a] < iv[a]:
                    break
                iv[dg + a] = 0
                a -= 1
            if not ok or k_in >= cap or _dup(q, buf, 0, k_in, rev, False):
                continue
            for a in range(n):
                buf[k_in, a] = q[a]
            buf[k_in, n] = pe
            buf[k_in, n + 1] = re
            buf[k_in, n + 2] = buf[ri, n + 2]
            k_in += 1
    for i in range(k_in + k_out):
        r = i if i < k_in else cap + i - k_in
        s = 0.0
        for a in range(n):
            s += (buf[r, a] - ref[a]) ** 2
        buf[r, n + 3] = math.sqrt(s)
    _order(buf, 0, n + 3, k_in, iv, od)
    _order(buf, cap, n + 3, k_out, iv, od + k_in)
    for i in range(k_in + k_out):
        r = iv[od + i] if i < k_in else cap + iv[od + i]
        for a in range(n + 7):
            out[i, a] = buf[r, a]
    return k_in, k_out, flags


@njit(cache=True)
def _nearest(F, Ix, allowed, Tt, q0, warm, out):  # pragma: no cover - compiled
    """The verified closed-form solution of Tt (4, 4) [m] nearest q0 (n,) [rad | m] whose configuration code c has
    bit c set in allowed (int), into out (n + NI + 1+,): q, then _ik_kernels' INFO (position error [m],
    rotation error [rad], iterations, restarts 0, success 1.0), then the configuration code.

    Candidates: each root moved by 2π to the representative inside the limits nearest q0, nearest first; each is
    verified by fk at tol and, above it, polished without restarts. With warm a q0 inside the limits that already
    meets tol is the answer, named by its own configuration (K.code_of), and nothing is solved. Returns 0 (solved),
    _ik_kernels.BAD_TARGET / BAD_Q0 (a non-finite entry: nothing solved) or NOT_FOUND.
    """
    bad = _finite_target(Tt, q0)
    if bad != 0:
        return bad
    S, Sp, vec, add, L, G, P, BT, idx, rev, path = _unpack(F, Ix)
    n = add.shape[0]
    tol = S[0]
    w = S[NS : NS + 6]
    qref = np.empty(n)
    for a in range(n):
        qref[a] = q0[a]
    T = np.empty((3, 4))
    e = np.empty(6)
    W = np.empty((path.shape[0] + 1, 3, 4))
    qv = np.zeros(path.shape[0] + 1)
    if warm:
        pe, re = _residual(P, path, BT, Tt, w, qref, W, qv, T, e)
        inside = True
        for a in range(n):
            if L[a, 2] != 2.0 and not (L[a, 0] <= qref[a] <= L[a, 1]):
                inside = False
        if pe <= tol and re <= tol and inside:
            code = K.code_of(Ix[1], G, idx, vec, add, Tt, qref)  # q0's own configuration, nothing solved
            if (allowed >> code) & 1 == 1:
                for a in range(n):
                    out[a] = qref[a]
                out[n] = pe
                out[n + 1] = re
                out[n + 2] = 0.0
                out[n + 3] = 0.0
                out[n + 4] = 1.0
                out[n + NI] = code
                return 0
    rows = np.zeros((K.MAX_ROOTS, n + 3))  # zeros: nearest_inside reads every row (a slice would be another type)
    k, _ = K.solve_all(Ix[1], G, idx, vec, add, rev, P, path, BT, w, Tt, qref, False, rows)  # verified below
    Q = np.empty((K.MAX_ROOTS, n))
    ok = np.empty(K.MAX_ROOTS, dtype=np.bool_)
    K.nearest_inside(rows, L, qref, Q, ok)
    d = np.empty((k, 1))
    for i in range(k):
        s = 0.0
        for a in range(n):
            s += (Q[i, a] - qref[a]) ** 2
        d[i, 0] = math.sqrt(s) if (ok[i] and (allowed >> int(rows[i, n + 2])) & 1 == 1) else np.inf
    order = np.empty(k, dtype=np.int64)
    _order(d, 0, 0, k, order, 0)
    for i in order:
        if d[i, 0] == np.inf:
            break
        pe, re = _residual(P, path, BT, Tt, w, Q[i], W, qv, T, e)
        if pe <= tol and re <= tol:
            for a in range(n):
                out[a] = Q[i, a]
            out[n] = pe
            out[n + 1] = re
            out[n + 2] = 0.0
            out[n + 3] = 0.0
            out[n + 4] = 1.0
        else:
            _solve_core(P, path, BT, L, Tt, Sp, Q[i], Q[i], out)
        if out[n + 4] > 0.5:
            out[n + NI] = rows[i, n + 2]
            return 0
    return NOT_FOUND
