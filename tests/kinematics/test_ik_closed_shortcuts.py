"""The closed form's shortcuts give what the work they skip would give (issue #21, the per-call cost).

_wrap, _turns and _limit_break skip a division where the formula is known to leave x as it is (x + 0.0 for _turns),
_dup the wrap of a difference that it leaves as it is but for rounding.
Each claim is checked against the skipped formula written out here, on the values where the shortcut applies and at
the edges of that range (the proofs are in the kernels' docstrings), and the kernels against examples of each case.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.kinematics import _ik_analytic_kernels as K
from app.kinematics import _ik_closed_kernels as C
from app.kinematics import _jit

TWO_PI = 2.0 * math.pi


def bits(x: float) -> str:
    return float(x).hex() + ("-" if math.copysign(1.0, x) < 0 else "+")


def test_wrap_returns_a_small_v_as_the_formula_does() -> None:
    """|v| <= 3: v − 2π·floor(v/2π + 0.5) is v, bit for bit, so _wrap returns v without the division."""
    v = np.concatenate([np.linspace(-3.0, 3.0, 20001), [0.0, -0.0, 3.0, -3.0, 5e-324, -5e-324, 1e-300]])
    with _jit.interpreted():
        for x in v.tolist():
            full = x - 2.0 * math.pi * math.floor(x / (2.0 * math.pi) + 0.5)
            assert bits(full) == bits(x) == bits(K._wrap(x))
    assert K._wrap(3.5) == pytest.approx(3.5 - TWO_PI)  # outside: the formula


def narrow_limits() -> list[tuple[float, float]]:
    return [(-2.79, 2.79), (-0.79, 3.93), (-3.93, 0.79), (-1.75, 1.75), (-3.0, 3.0), (0.0, C.NARROW), (-C.NARROW, 0.0)]


def test_turns_keeps_x_inside_a_narrow_range_as_the_formula_does() -> None:
    """x inside a range at most NARROW wide: x + 2π·ceil((lo − x)/2π − 1e-12) is x + 0.0 bit for bit (ceil is an
    int 0), and x + 2π is beyond hi (one representative); _turns gives x + 0.0 and 1 there without the division, and
    the formula elsewhere."""
    rng = np.random.default_rng(3)
    for lo, hi in narrow_limits():
        xs = np.concatenate([rng.uniform(lo, hi, 2000), [lo, hi, np.nextafter(lo, hi), np.nextafter(hi, lo)]])
        for x in xs.tolist() + ([0.0, -0.0] if lo <= 0.0 <= hi else []):
            first = x + TWO_PI * math.ceil((lo - x) / TWO_PI - 1e-12)
            assert bits(first) == bits(x + 0.0)
            assert first + TWO_PI > hi + 1e-12
    # the kernel on one row of each kind: narrow inside / outside, wide, a prismatic joint, a free joint
    L = np.array([[-2.79, 2.79, 0, 1], [-0.79, 3.93, 0, 1], [-4.64, 4.64, 1, 1], [-0.5, 0.5, 0, 0], [0, 0, 2, 1.0]])
    buf = np.array([[-0.0, -3.0, -3.1, 0.2, 7.0]])
    base = np.empty((2, 5))
    cnt = np.empty(5)
    with _jit.interpreted():
        total = C._turns(buf, 0, L, base, 1, cnt)
    assert [bits(x) for x in base[1, :2]] == [bits(0.0), bits(-3.0 + TWO_PI)]  # -3.0 < -0.79: its representative
    assert cnt.tolist() == [1, 1, 2, 1, 1] and total == 2
    assert base[1, 2] == -3.1 and base[1, 3] == 0.2 and base[1, 4] == 7.0


def test_limit_break_leaves_x_inside_a_narrow_range_as_the_formula_does() -> None:
    """x inside a range at most NARROW wide: x + 2π·round((lo + hi)/2 − x)/2π) equals x (its multiple of 2π is ±0),
    so it is inside and _limit_break goes on to the next joint without the division."""
    rng = np.random.default_rng(4)
    for lo, hi in narrow_limits():
        for x in np.concatenate([rng.uniform(lo, hi, 2000), [lo, hi]]).tolist():
            y = x + TWO_PI * round(((lo + hi) / 2 - x) / TWO_PI)
            assert y == x and lo <= y <= hi
    L = np.array([[-2.79, 2.79, 0, 1], [-0.79, 3.93, 0, 1], [-1.0, 1.0, 0, 1]])
    out = np.empty(3)
    with _jit.interpreted():
        C._limit_break(np.array([2.0, -0.5, 1.5]), L, out)
    assert out.tolist() == [2.0, 1.5, 1.0]  # the third joint, at 1.5 (no 2π moves it nearer), its upper bound
    with _jit.interpreted():
        C._limit_break(np.array([2.0, 3.5 - TWO_PI, 0.5]), L, out)
    assert out[0] == -1.0  # the second joint's representative 3.5 is inside


def test_dup_decides_a_small_difference_as_the_wrapped_one() -> None:
    """|d| <= 3: the wrapped difference (d + π) mod 2π − π is d to 1e-15, so it is above SAME exactly when d is, for
    every d not within 1e-15 of ±SAME; _dup compares such a d without the modulo, and wraps larger ones."""
    rng = np.random.default_rng(5)
    d = np.concatenate([rng.uniform(-3.0, 3.0, 20000), rng.uniform(-1e-6, 1e-6, 2000), [3.0, -3.0, 0.0, -0.0]])
    d = np.concatenate([d, [C.SAME + 2e-15, -C.SAME - 2e-15, C.SAME - 2e-15, -(C.SAME - 2e-15)]])
    for x in d.tolist():
        w = (x + math.pi) % TWO_PI - math.pi
        assert abs(w - x) <= 1e-15
        if abs(abs(x) - C.SAME) > 1e-15:
            assert (abs(w) > C.SAME) == (abs(x) > C.SAME)
    rev = np.array([1, 1, 0])
    rows = np.array([[0.1, 3.1, 0.2], [0.1, -3.1 + 1e-8, 0.2]])
    with _jit.interpreted():
        assert C._dup(np.array([0.1, 3.1 + 5e-8, 0.2]), rows, 0, 1, rev, True)  # |d| small: no wrap needed
        assert C._dup(np.array([0.1, 3.1 + 1e-8 - TWO_PI, 0.2]), rows, 0, 1, rev, True)  # |d| ~2π: wrapped
        assert not C._dup(np.array([0.1, 3.1 + 1e-8 - TWO_PI, 0.2]), rows, 0, 1, rev, False)
        assert not C._dup(np.array([0.1, 0.5, 0.2]), rows, 0, 2, rev, True)
