"""Workspace benchmark: samples/s per robot (positions only, and with all per-point values) and the 1M-sample time.

Robots come from robots/*.yaml when app.robotfile.load_robot exists (files that are scenes, not robots, are skipped),
else from DH tables of the seed arms built here. Times by time.perf_counter, best of --repeat runs after a warm-up.

    python benchmarks/bench_workspace.py [-n 1000000] [--repeat 3] [--values-n 200000] [--robots fanuc puma560 ...]
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from app.kinematics import Robot  # noqa: E402
from app.kinematics.dh import dh_rows, robot_from_dh  # noqa: E402
from app.kinematics.transforms import transl  # noqa: E402
from app.kinematics.workspace import VALUE_NAMES, workspace, workspace_stats  # noqa: E402


def _fallback_robots() -> list[Robot]:
    """The seed FANUC (modified DH) and a planar 2-link arm, when robot files cannot be loaded."""
    fanuc = dh_rows(
        "modified",
        [0.0] * 6,
        [x * 1e-3 for x in (670, 0, 0, 1280, 0, 215)],
        [x * 1e-3 for x in (0, 312, 1075, 225, 0, 0)],
        [math.radians(x) for x in (0, -90, 0, -90, 90, -90)],
        offsets=[0, -math.pi / 2, 0, 0, 0, 0],
    )
    planar = dh_rows("standard", [0, 0], [0, 0], [0.4, 0.25], [0, 0])
    return [
        robot_from_dh(fanuc, name="fanuc", tool=transl(0.0, 0.0, 0.1)),
        robot_from_dh(planar, name="planar2"),
    ]


def load_robots(names: list[str] | None) -> list[Robot]:
    try:
        from app.robotfile import load_robot
    except ImportError:
        print("app.robotfile.load_robot not available: using built-in DH tables")
        robots = _fallback_robots()
    else:
        robots = []
        for path in sorted((ROOT / "robots").glob("*.yaml")):
            try:
                robots.append(load_robot(path))
            except ValueError as e:  # a scene file, or a robot the loader rejects
                print(f"skip {path.name}: {str(e).splitlines()[0][:100]}")
        if not robots:
            robots = _fallback_robots()
    if names:
        robots = [r for r in robots if r.name in names]
    return robots


def best(fn: object, repeat: int) -> float:
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()  # type: ignore[operator]
        ts.append(time.perf_counter() - t0)
    return min(ts)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=1_000_000, help="samples for the positions-only run")
    ap.add_argument("--values-n", type=int, default=200_000, help="samples for the run with all values")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--robots", nargs="*")
    args = ap.parse_args()

    robots = load_robots(args.robots)
    print(f"{'robot':<14}{'n':>3}  {'positions':>12}  {'1M-time':>8}  {'all values':>12}  {'grid':>12}  volume")
    for rob in robots:
        workspace(rob, 2000, values=VALUE_NAMES)  # warm-up (task mask, caches)
        t_pos = best(lambda rob=rob: workspace(rob, args.n), args.repeat)
        t_val = best(lambda rob=rob: workspace(rob, args.values_n, values=VALUE_NAMES), max(1, args.repeat - 1))
        t_grid = best(lambda rob=rob: workspace(rob, args.n, method="grid"), max(1, args.repeat - 1))
        stats = workspace_stats(workspace(rob, min(args.n, 200_000)))
        print(
            f"{rob.name:<14}{rob.n:>3}  {args.n / t_pos / 1e6:>8.2f} M/s  {t_pos * 1e6 / args.n:>7.3f}s"
            f"  {args.values_n / t_val / 1e6:>8.2f} M/s  {args.n / t_grid / 1e6:>8.2f} M/s"
            f"  {stats.volume_m3:.3g} ± {stats.volume_error_m3:.2g} m³ at {stats.resolution_m * 1e3:.0f} mm"
        )


if __name__ == "__main__":
    main()
