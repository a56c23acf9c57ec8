"""`pendant workspace FILE --samples N`: sample a robot's workspace, print its statistics as JSON, write the cloud."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from . import add_robot_options, pick_robot

VALUES = ("height", "manipulability", "limit_distance")
MAX_SAMPLES = 50_000_000  # ~1.2 GB of float32 points and q: beyond that a typo, not a request


def add_parser(sub: argparse._SubParsersAction[argparse.ArgumentParser], name: str) -> None:
    p = sub.add_parser(
        name,
        help="sample a robot's workspace: statistics as JSON, the cloud as PLY or CSV",
        description="Sample joint vectors within the limits (uniform: numpy default_rng(SEED); grid: a regular grid "
        "of at most N points), compute the tool positions and print JSON: bounding box, reach from the robot base "
        "and the volume by voxel occupancy (a convex hull would overstate a non-convex workspace), lengths in the "
        "file's unit and the volume also in m³. --out writes the cloud in metres: .ply (binary, coloured by --value) "
        "or .csv (x_m, y_m, z_m and the --value column).",
    )
    p.add_argument("file", metavar="FILE", help="robot or scene file")
    p.add_argument("--samples", type=int, default=100_000, metavar="N", help="joint vectors to sample (default 100000)")
    p.add_argument("--seed", type=int, default=0, metavar="S", help="random seed for --method uniform (default 0)")
    p.add_argument("--method", choices=("uniform", "grid"), default="uniform", help="sampling (default uniform)")
    add_robot_options(p)
    p.add_argument(
        "--resolution",
        type=float,
        metavar="R",
        help="voxel edge for the volume, in the file's length unit (default: automatic, ~8 points a voxel)",
    )
    p.add_argument(
        "--value",
        choices=VALUES,
        default="height",
        help="per-point value: PLY colour and CSV column (default height; manipulability costs ~2 s/M)",
    )
    p.add_argument("--out", metavar="PATH", help="write the cloud: PATH ending in .ply or .csv")
    p.set_defaults(run=run)


def _fail(msg: str) -> int:
    print(f"pendant workspace: {msg}", file=sys.stderr)
    return 1


def run(args: argparse.Namespace) -> int:
    from app.kinematics import workspace, workspace_stats

    if not 1 <= args.samples <= MAX_SAMPLES:
        return _fail(f"--samples must be between 1 and {MAX_SAMPLES}, got {args.samples}")
    if args.resolution is not None and not (math.isfinite(args.resolution) and args.resolution > 0):
        return _fail(f"--resolution must be a positive length in the file's unit, got {args.resolution}")
    out = Path(args.out) if args.out else None
    if out is not None and out.suffix.lower() not in (".ply", ".csv"):
        return _fail(f"--out {args.out}: the file must end in .ply or .csv")
    try:
        robot, _ = pick_robot(args.file, args.robot, args.tip)
    except (ValueError, OSError) as e:
        return _fail(str(e))
    L = robot.units.length_scale
    u = robot.units.length
    t0 = time.perf_counter()
    try:
        cloud = workspace(robot, args.samples, seed=args.seed, method=args.method, values=(args.value,))
    except ValueError as e:  # e.g. a prismatic joint without finite limits
        return _fail(str(e))
    seconds = time.perf_counter() - t0
    stats = workspace_stats(cloud, None if args.resolution is None else args.resolution * L)

    def length(x: float) -> float:
        return float(f"{float(x) / L:.7g}")  # the float32 points carry ~7 significant digits

    report = {
        "robot": robot.name,
        "units": {"length": u},
        "method": args.method,
        "seed": args.seed,
        "samples": args.samples,
        "n_points": stats.n_points,
        "grid_counts": list(cloud.grid_counts) if cloud.grid_counts is not None else None,
        "bbox_min": [length(x) for x in stats.bbox_min],
        "bbox_max": [length(x) for x in stats.bbox_max],
        "origin": [length(x) for x in stats.origin],
        "reach_max": length(stats.reach_max),
        "reach_min": length(stats.reach_min),
        "volume_method": "voxel occupancy",
        "resolution": length(stats.resolution_m),
        "volume_m3": stats.volume_m3,
        "volume_error_m3": stats.volume_error_m3,
        f"volume_{u}3": stats.volume_m3 / L**3,
        "occupied_voxels": stats.occupied_voxels,
        "points_per_voxel": round(stats.points_per_voxel, 3),
        "seconds": round(seconds, 4),
    }
    if stats.points_per_voxel < 5:
        report["warning"] = "fewer than 5 points per voxel: the volume is understated; sample more or coarsen"
    if out is not None:
        from app.cloudio import csv_bytes, ply_bytes
        from app.colors import colorize, robust_limits
        from app.robotfile.writer import atomic_write_bytes

        values = cloud.values[args.value]
        if out.suffix.lower() == ".ply":
            data = ply_bytes(cloud.points, colorize(values, *robust_limits(values)))
        else:
            data = csv_bytes(cloud.points, values, "height_m" if args.value == "height" else args.value)
        try:
            atomic_write_bytes(out, data)
        except OSError as e:
            return _fail(f"cannot write {out}: {e}")
        report["out"] = str(out)
    json.dump(report, sys.stdout, indent=2)
    print()
    return 0
