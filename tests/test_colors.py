"""colorize: viridis endpoints, clamping, NaN grey, uint8 (N, 3)."""

from __future__ import annotations

import numpy as np

from app.colors import NAN_RGB, colorize, robust_limits


def test_endpoints_and_shape() -> None:
    c = colorize(np.array([0.0, 0.5, 1.0]))
    assert c.dtype == np.uint8 and c.shape == (3, 3)
    # matplotlib's viridis: row 0 (0.267004, 0.004874, 0.329415), row 128 (0.127568, 0.566949, 0.550556) at 0.5
    # (128/255 = 0.502, within one row), row 255 (0.993248, 0.906157, 0.143936); × 255, rounded
    np.testing.assert_array_equal(c[0], [68, 1, 84])
    np.testing.assert_allclose(c[1], [33, 145, 140], atol=2)
    np.testing.assert_array_equal(c[2], [253, 231, 37])


def test_limits_clamp_and_nan() -> None:
    c = colorize(np.array([-5.0, 2.0, 99.0, np.nan, np.inf]), lo=0.0, hi=2.0)
    np.testing.assert_array_equal(c[0], colorize(np.array([0.0]), 0.0, 2.0)[0])
    np.testing.assert_array_equal(c[2], c[1])
    assert tuple(c[3]) == NAN_RGB and tuple(c[4]) == NAN_RGB


def test_constant_values_get_the_middle_colour() -> None:
    c = colorize(np.full(4, 7.0))
    assert np.all(c == c[0]) and tuple(c[0]) == tuple(colorize(np.array([0.5]), 0.0, 1.0)[0])


def test_monotone_lightness() -> None:
    # viridis grows lighter from end to end: the sum of the channels of the map (a lightness proxy) rises
    c = colorize(np.linspace(0, 1, 50)).astype(int).sum(axis=1)
    assert np.all(np.diff(c) >= 0)


def test_robust_limits() -> None:
    v = np.concatenate([np.linspace(0, 1, 1000), [1e6], [np.nan]])
    lo, hi = robust_limits(v)
    assert 0 <= lo < 0.02 and 0.98 < hi <= 1.0
    assert robust_limits(np.array([np.nan])) == (0.0, 1.0)
