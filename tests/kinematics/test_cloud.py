"""Cloud helpers: even subsampling, slabs, voxel occupancy consistent with workspace_stats, nearest distance."""

from __future__ import annotations

import numpy as np
import pytest

from app.kinematics.cloud import VoxelOccupancy, even_subsample, nearest_distance, slab_mask
from app.kinematics.workspace import workspace_stats


@pytest.mark.parametrize(("n", "limit"), [(10, 10), (10, 20), (2_000_000, 1_000_000), (1_500_000, 1_000_000), (7, 3)])
def test_even_subsample(n: int, limit: int) -> None:
    idx = even_subsample(n, limit)
    m = min(n, limit)
    assert idx.shape == (m,) and idx[0] == 0 and idx[-1] < n
    assert np.all(np.diff(idx) >= 1)  # sorted, distinct
    gaps = np.diff(idx)
    assert gaps.max() - gaps.min() <= 1  # evenly spread: every gap is floor or ceil of n/m


def test_slab_mask() -> None:
    p = np.array([[0, 0, 0.0], [0, 0, 0.09], [0, 0, 0.1], [0, 0, -0.11]])
    np.testing.assert_array_equal(slab_mask(p, 2, 0.0, 0.1), [True, True, False, False])
    with pytest.raises(ValueError):
        slab_mask(p, 3, 0.0, 0.1)


def test_occupancy_matches_stats_volume() -> None:
    rng = np.random.default_rng(0)
    p = rng.random((20000, 3))
    st = workspace_stats(p)
    occ = VoxelOccupancy.from_points(p, st.resolution_m, st.bbox_min)
    assert occ.occupied == st.occupied_voxels
    assert occ.volume_m3 == pytest.approx(st.volume_m3)
    # every sample is in an occupied voxel; points outside the grid are not
    assert np.all(occ.contains(p[:500]))
    assert not occ.contains([5.0, 5.0, 5.0])[0] and not occ.contains([-0.5, 0.5, 0.5])[0]
    assert not occ.contains([np.nan, 0.5, 0.5])[0]


def test_occupancy_of_a_hollow_shape() -> None:
    # a shell 0.9 < r < 1: the centre voxel is empty, a point on the shell is inside
    rng = np.random.default_rng(1)
    v = rng.normal(size=(50000, 3))
    p = v / np.linalg.norm(v, axis=1, keepdims=True) * rng.uniform(0.9, 1.0, size=(50000, 1))
    occ = VoxelOccupancy.from_points(p, 0.05)
    assert not occ.contains([0.0, 0.0, 0.0])[0]
    assert occ.contains([0.0, 0.0, 0.95])[0]


def test_nearest_distance() -> None:
    p = np.array([[0, 0, 0], [1, 0, 0], [0, 2, 0]], dtype=np.float32)
    assert nearest_distance(p, [1.0, 0.0, 0.5]) == pytest.approx(0.5)
    assert nearest_distance(np.zeros((0, 3)), [0, 0, 0]) == np.inf
