"""Colour maps for per-point values: values (N,) -> RGB (N, 3) uint8, the form viser's point clouds take.

The map is viridis (van der Walt and Smith, matplotlib's default since 2.0): perceptually uniform, readable in grey and
by the common colour-vision deficiencies. It is interpolated linearly between 33 anchors, rows 0, 8, …, 248, 255 of
matplotlib's 256-entry table (_cm_listed._viridis_data × 255), which stays within 1.7/255 of the full table.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

U8 = NDArray[np.uint8]

_ROWS = np.array([*range(0, 256, 8), 255], dtype=np.float64)
VIRIDIS: NDArray[np.float64] = np.array(
    [
        [68.1, 1.2, 84.0],
        [70.6, 12.8, 95.8],
        [72.0, 24.2, 106.4],
        [72.1, 34.7, 115.6],
        [71.1, 44.7, 123.3],
        [69.0, 54.6, 129.3],
        [66.0, 64.1, 133.8],
        [62.5, 73.4, 137.0],
        [58.6, 82.2, 139.2],
        [54.6, 90.7, 140.6],
        [50.9, 98.8, 141.4],
        [47.3, 106.7, 142.0],
        [44.0, 114.4, 142.3],
        [41.0, 122.0, 142.3],
        [38.0, 129.6, 142.1],
        [35.1, 137.1, 141.5],
        [32.5, 144.6, 140.4],
        [30.7, 152.1, 138.6],
        [30.8, 159.6, 136.0],
        [33.7, 167.0, 132.5],
        [40.3, 174.4, 127.9],
        [50.1, 181.5, 122.2],
        [62.7, 188.4, 115.3],
        [77.6, 195.0, 107.1],
        [94.1, 201.2, 97.6],
        [112.2, 206.8, 86.9],
        [131.6, 211.9, 75.0],
        [151.9, 216.4, 62.0],
        [173.0, 220.3, 48.3],
        [194.4, 223.5, 35.0],
        [215.6, 226.3, 25.4],
        [236.2, 228.8, 26.5],
        [253.3, 231.1, 36.7],
    ]
)
_T = _ROWS / 255.0
NAN_RGB = (128, 128, 128)  # NaN or inf values are drawn grey


def robust_limits(values: ArrayLike, percent: float = 1.0) -> tuple[float, float]:
    """(lo, hi): the percent-th and (100 − percent)-th percentiles of the finite values, so a few extreme points (the
    manipulability peak, say) do not squeeze every other point into one colour; (0, 1) when none is finite."""
    v = np.asarray(values, dtype=np.float64).ravel()
    v = v[np.isfinite(v)]
    if v.size == 0:
        return 0.0, 1.0
    lo, hi = np.percentile(v, [percent, 100.0 - percent])
    return float(lo), float(hi)


def colorize(values: ArrayLike, lo: float | None = None, hi: float | None = None) -> U8:
    """values (N,) -> (N, 3) uint8 RGB on viridis: lo (default: the finite minimum) dark purple, hi (default: the
    finite maximum) yellow, values outside [lo, hi] clamped to the ends; NaN and inf grey. When hi <= lo every finite
    value gets the middle colour."""
    v = np.asarray(values, dtype=np.float64).ravel()
    finite = np.isfinite(v)
    if lo is None or hi is None:
        fv = v[finite]
        if lo is None:
            lo = float(fv.min()) if fv.size else 0.0
        if hi is None:
            hi = float(fv.max()) if fv.size else 1.0
    if not (np.isfinite(lo) and np.isfinite(hi)):
        raise ValueError(f"colorize: lo and hi must be finite numbers, got {lo!r}, {hi!r}")
    if hi > lo:
        t = np.clip((np.where(finite, v, lo) - lo) / (hi - lo), 0.0, 1.0)
    else:
        t = np.full(v.shape, 0.5)
    out = np.empty((v.size, 3), dtype=np.uint8)
    for c in range(3):
        out[:, c] = np.rint(np.interp(t, _T, VIRIDIS[:, c]))
    out[~finite] = NAN_RGB
    return out
