"""Operations on a sampled point cloud: even subsampling, slab (cross-section) selection, voxel-occupancy lookup and
the distance to the nearest sample. Pure numpy; points (N, 3) [m] in any one frame.

The occupancy lookup uses the same voxel grid as workspace.workspace_stats (cubic voxels of side h aligned on the
cloud's bounding-box minimum), so "is this point reachable?" and the reported volume agree.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

# Points per step when scanning a cloud for the nearest sample: keeps the temporary (chunk, 3) arrays small.
_SCAN_CHUNK = 262144


def even_subsample(n: int, limit: int) -> NDArray[np.int64]:
    """Indices of min(n, limit) points spread evenly over range(n): floor(k · n / m) for k = 0 … m−1, sorted and
    distinct. A uniformly sampled cloud keeps its distribution; the first point is always kept."""
    if n < 0 or limit < 0:
        raise ValueError(f"even_subsample: n and limit must be >= 0, got {n}, {limit}")
    m = min(int(n), int(limit))
    if m == n:
        return np.arange(n, dtype=np.int64)
    return (np.arange(m, dtype=np.int64) * int(n)) // m


def slab_mask(points: ArrayLike, axis: int, centre: float, half_width: float) -> NDArray[np.bool_]:
    """(N,) True where |points[:, axis] − centre| < half_width. points (N, 3), centre and half_width [m]."""
    p = np.asarray(points)
    if axis not in (0, 1, 2):
        raise ValueError(f"slab_mask: axis must be 0, 1 or 2, got {axis!r}")
    return np.abs(p[:, axis].astype(np.float64) - float(centre)) < float(half_width)


def nearest_distance(points: ArrayLike, target: ArrayLike) -> float:
    """Distance [m] from target (3,) to the nearest of points (N, 3); inf for an empty cloud. Brute force in chunks
    (~10 ms for 1M points): called once per typed target, so no spatial index is built."""
    p = np.asarray(points)
    t = np.asarray(target, dtype=np.float64).reshape(3)
    best = np.inf
    for s in range(0, p.shape[0], _SCAN_CHUNK):
        d = p[s : s + _SCAN_CHUNK].astype(np.float64) - t
        best = min(best, float(np.einsum("ij,ij->i", d, d).min()))
    return float(np.sqrt(best))


@dataclass(frozen=True, eq=False)
class VoxelOccupancy:
    """The set of occupied cubic voxels of side `resolution_m` on a grid aligned on `origin_m` (3,) [m]: voxel
    (i, j, k) spans origin + [i, i+1)·h × [j, j+1)·h × [k, k+1)·h. `keys` are the sorted flat indices of the occupied
    voxels over a grid of `dims` (3,) voxels."""

    origin_m: NDArray[np.float64]
    resolution_m: float
    dims: NDArray[np.int64]
    keys: NDArray[np.int64]

    @classmethod
    def from_points(cls, points: ArrayLike, resolution_m: float, origin_m: ArrayLike | None = None) -> VoxelOccupancy:
        """points (N, 3) [m], N >= 1; origin default the points' minimum (as workspace_stats)."""
        p = np.asarray(points, dtype=np.float64)
        if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] == 0:
            raise ValueError(f"VoxelOccupancy: points must have shape (N, 3) with N >= 1, got {p.shape}")
        h = float(resolution_m)
        if not (h > 0 and np.isfinite(h)):
            raise ValueError(f"VoxelOccupancy: resolution must be a positive length [m], got {resolution_m!r}")
        lo = p.min(axis=0) if origin_m is None else np.asarray(origin_m, dtype=np.float64).reshape(3)
        idx = np.maximum(np.floor((p - lo) / h).astype(np.int64), 0)
        dims = idx.max(axis=0) + 1
        keys = np.unique((idx[:, 0] * dims[1] + idx[:, 1]) * dims[2] + idx[:, 2])
        return cls(origin_m=lo, resolution_m=h, dims=dims, keys=keys)

    @property
    def occupied(self) -> int:
        return int(self.keys.shape[0])

    @property
    def volume_m3(self) -> float:
        return self.occupied * self.resolution_m**3

    def contains(self, targets: ArrayLike) -> NDArray[np.bool_]:
        """targets (3,) or (M, 3) [m] -> (M,) bool: the voxel holding the target is occupied (outside the grid:
        False)."""
        t = np.atleast_2d(np.asarray(targets, dtype=np.float64))
        with np.errstate(invalid="ignore"):
            f = np.floor((t - self.origin_m) / self.resolution_m)
        inside = np.all(np.isfinite(f), axis=1) & np.all((f >= 0) & (f < self.dims), axis=1)
        idx = np.where(inside[:, None], f, 0).astype(np.int64)
        flat = (idx[:, 0] * self.dims[1] + idx[:, 1]) * self.dims[2] + idx[:, 2]
        pos = np.searchsorted(self.keys, flat)
        hit = (pos < self.keys.shape[0]) & (self.keys[np.minimum(pos, self.keys.shape[0] - 1)] == flat)
        return inside & hit
