"""Forward kinematics speed for every robot in robots/: single configuration [µs] and batch [configurations/s].

    python benchmarks/bench_kinematics.py [--batch 1000000] [--repeats 5]

Prints, per robot: joints, single fk (compiled kernel) median µs, single jacobian µs, batch fk float64 (4 × 4 poses)
and the float32 positions-only path in millions of configurations per second (best of the repeats), and fk_frames.
The batch paths run on one thread, so the "cpu" columns (the same runs timed by time.thread_time, the CPU time this
thread got) show what an idle machine would give when other jobs hold the cores; on an idle machine wall ≈ cpu.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np

from app.kinematics import fk, fk_frames, fk_positions, jacobian
from app.robotfile import load_scene

ROBOTS = Path(__file__).resolve().parents[1] / "robots"


def per_call_us(fn, arg, calls: int = 20000) -> float:  # type: ignore[no-untyped-def]
    fn(arg)
    times = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn(arg)
        times.append((time.perf_counter() - t0) / calls)
    return float(np.median(times)) * 1e6


def rate(fn, arg, repeats: int) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """(wall, cpu) millions of configurations per second, each the best of the repeats."""
    fn(arg[:1000])
    runs = [_timed(fn, arg) for _ in range(repeats)]
    return len(arg) / min(w for w, _ in runs) / 1e6, len(arg) / min(c for _, c in runs) / 1e6


def _timed(fn, arg) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    t0, c0 = time.perf_counter(), time.thread_time()
    fn(arg)
    return time.perf_counter() - t0, time.thread_time() - c0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--batch", type=int, default=1_000_000)
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.2f}; numpy {np.__version__}")
    print(
        f"{'robot':<22} {'n':>2} {'fk µs':>7} {'jac µs':>7} {'fk64 M/s':>9} {'(cpu)':>6} {'pos32 M/s':>10} {'(cpu)':>6}"
        f" {'frames M/s':>11}"
    )
    rng = np.random.default_rng(0)
    for path in sorted(ROBOTS.rglob("*.yaml")) + sorted(ROBOTS.rglob("*.urdf")):
        if path.name.endswith((".program.yaml", ".pendant.yaml")):
            continue
        scene = load_scene(path)
        for sr in scene.robots if len(scene.robots) == 1 else []:
            r = sr.robot
            lim = np.where(np.isfinite(r.qlim), r.qlim, np.array([-np.pi, np.pi]))
            Q = rng.uniform(lim[:, 0], lim[:, 1], (args.batch, r.n))
            single = per_call_us(lambda q, r=r: fk(r, q), Q[0])
            jac = per_call_us(lambda q, r=r: jacobian(r, q), Q[0])
            b64 = rate(lambda q, r=r: fk(r, q), Q, args.repeats)
            p32 = rate(lambda q, r=r: fk_positions(r, q), Q, args.repeats)
            frames = rate(lambda q, r=r: fk_frames(r, q), Q[: args.batch // 10], args.repeats)[0]
            print(
                f"{r.name:<22} {r.n:>2} {single:7.2f} {jac:7.2f} {b64[0]:9.2f} {b64[1]:6.2f}"
                f" {p32[0]:10.2f} {p32[1]:6.2f} {frames:11.2f}"
            )


if __name__ == "__main__":
    main()
