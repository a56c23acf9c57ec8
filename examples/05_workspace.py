"""Workspace point clouds: the seed's 10,000-sample Monte-Carlo cloud of the Cartesian robot, and a SCARA shell.

MATLAB (the seed's loop):  for i = 1:10000, q = [rand*500, ...]; T = robot.fkine(q); points(i,:) = transl(T); end
Pendant:                   cloud = app.workspace(robot, 10_000, seed=0);  stats = app.workspace_stats(cloud)

Run: python examples/05_workspace.py
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

import app

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def main() -> None:
    cart = app.load_robot(ROBOTS / "cartesian.yaml")
    t0 = time.perf_counter()
    cloud = app.workspace(cart, 10_000, seed=0)  # uniform within the joint limits; points (N, 3) float32 [m]
    dt = time.perf_counter() - t0
    stats = app.workspace_stats(cloud)
    print(f"{cart.name}: {len(cloud)} points {cloud.points.shape} {cloud.points.dtype} in {dt * 1000:.1f} ms")
    print(
        f"  bounding box {np.round(stats.bbox_min * 1000)} .. {np.round(stats.bbox_max * 1000)} mm "
        "(the reachable box is x 300..700, y 0..500, z 0..300)"
    )
    h_mm, ppv = stats.resolution_m * 1000, stats.points_per_voxel
    print(
        f"  volume {stats.volume_m3:.4f} ± {stats.volume_error_m3:.4f} m³ by voxel occupancy "
        f"(h = {h_mm:.1f} mm, {ppv:.1f} points a voxel); the box is 0.0600 m³"
    )

    # More samples, finer voxels: the estimate closes in on the box.
    big = app.workspace_stats(app.workspace(cart, 200_000, seed=0), resolution=0.02)
    print(f"  200k samples at h = 20 mm: {big.volume_m3:.4f} ± {big.volume_error_m3:.4f} m³")

    # The same seed gives the same cloud.
    again = app.workspace(cart, 10_000, seed=0)
    print(f"  same seed, same cloud: {np.array_equal(again.points, cloud.points)}")

    # A SCARA on a regular grid, with per-point values for colouring.
    scara = app.load_robot(ROBOTS / "scara.yaml")
    grid = app.workspace(scara, 20_000, method="grid", values=("manipulability", "height"))
    s = app.workspace_stats(grid)
    m = grid.values["manipulability"]
    print(
        f"{scara.name}: grid {grid.grid_counts} = {len(grid)} points, reach {s.reach_min * 1000:.0f} .. "
        f"{s.reach_max * 1000:.0f} mm from the base origin"
    )
    print(
        f"  manipulability (task rows x y z rz): median {np.median(m):.4f}, min {m.min():.1e} "
        "(J2 = ±90°: the arm is stretched)"
    )
    print(f"  height z {grid.values['height'].min() * 1000:.0f} .. {grid.values['height'].max() * 1000:.0f} mm")


if __name__ == "__main__":
    main()
