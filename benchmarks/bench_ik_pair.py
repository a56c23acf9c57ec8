"""Cold IK solve times of two source trees, paired target by target: a before/after on a shared, noisy machine.

bench_ik.py run alternately in two trees compares runs seconds apart, and a loaded VM's speed drifts by tens of per
cent between them (the same tree's median moved 0.035 -> 0.055 ms within a minute, 2026-12-17). Here one worker
process per tree loads the same robot and the same N random reachable targets (T = fk(q), q uniform inside the
limits, seeded); the driver hands target i to both workers in turn (the order alternating with i), each solves it
cold (`ik(robot, T, method=...)`, q0 None; --method numerical skips a closed form) `--best-of` times in a row and
reports its fastest wall time, success and LM iterations. Both trees then see the machine in the same state for each
target. Printed per tree: median, mean, p95, p99, max [ms], the share of targets each tree claims solved
(bench_ik.py re-verifies answers independently), the LM-iteration p99, and the median of the per-target time ratio
new / base.

    python benchmarks/bench_ik_pair.py --base /path/to/old/tree [--new .] [-n 2000] [--best-of 3] [--robots ...]
        [--method numerical]

Both trees need their kernels compiled (`python -m app warm-up` in each), or the first solves run as Python.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def worker(tree: str, name: str, N: int, best_of: int, seed: int, method: str) -> None:
    """Serve target indices from stdin (one a line, -1 ends): 'fastest_seconds success iterations' for each."""
    sys.path.insert(0, tree)
    sys.path.insert(0, str(Path(tree) / "benchmarks"))
    from bench_ik import load, sample

    from app.kinematics import fk
    from app.kinematics.ik import IKResult, ik

    robot = load(name)
    T = fk(robot, sample(robot, N, np.random.default_rng(seed)))
    ik(robot, T[0])  # compile / load the kernels
    print("ready", flush=True)
    for line in sys.stdin:
        i = int(line)
        if i < 0:
            break
        fastest = np.inf
        for _ in range(best_of):
            t0 = time.perf_counter()
            res = ik(robot, T[i], method=method)
            fastest = min(fastest, time.perf_counter() - t0)
        assert isinstance(res, IKResult)
        print(f"{fastest!r} {int(res.success)} {res.iterations}", flush=True)


def stats(t: np.ndarray) -> str:
    ms = 1e3 * t
    p95, p99 = np.percentile(ms, [95, 99])
    return f"{np.median(ms):>8.3f}{ms.mean():>8.3f}{p95:>8.3f}{p99:>8.3f}{ms.max():>8.3f}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, help="the tree to compare against (a checkout of the old code)")
    ap.add_argument("--new", default=str(ROOT), help="the other tree (default: this one)")
    ap.add_argument("-n", type=int, default=2000, help="targets per robot")
    ap.add_argument("--best-of", type=int, default=3, help="solves per target and tree, the fastest kept")
    ap.add_argument("--robots", nargs="*", default=["stanford", "ur5", "panda"])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--method", default="auto", help="ik's method: auto, or numerical (the Puma, FANUC without the closed form)"
    )
    ap.add_argument("--worker", nargs=2, metavar=("TREE", "ROBOT"), help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.worker[0], args.worker[1], args.n, args.best_of, args.seed, args.method)
        return
    N = args.n
    trees = (str(Path(args.base).resolve()), str(Path(args.new).resolve()))
    print(
        f"cold ik (method={args.method}), {N} targets per robot, fastest of {args.best_of} per target, "
        "trees alternating per target"
    )
    print(f"base {trees[0]}\nnew  {trees[1]}")
    print(f"{time.strftime('%Y-%m-%dT%H:%M:%S')}  load {os.getloadavg()[0]:.2f} (at start)")
    print(f"{'robot':<10}{'tree':<6}{'med':>8}{'mean':>8}{'p95':>8}{'p99':>8}{'max':>8}{'ok':>9}{'it p99':>8}")
    for name in args.robots:
        procs = []
        for tree in trees:
            cmd = [sys.executable, __file__, "--worker", tree, name, "-n", str(N), "--best-of", str(args.best_of)]
            cmd += ["--seed", str(args.seed), "--method", args.method, "--base", trees[0]]
            p = subprocess.Popen(cmd, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True, bufsize=1)
            procs.append(p)
        for p in procs:
            assert p.stdout is not None and p.stdout.readline().strip() == "ready"
        t = np.empty((2, N))
        ok = np.empty((2, N))
        it = np.empty((2, N))
        for i in range(N):
            for j in (0, 1) if i % 2 == 0 else (1, 0):
                p = procs[j]
                assert p.stdin is not None and p.stdout is not None
                p.stdin.write(f"{i}\n")
                p.stdin.flush()
                a, s, n_it = p.stdout.readline().split()
                t[j, i], ok[j, i], it[j, i] = float(a), int(s), int(n_it)
        for p in procs:
            assert p.stdin is not None
            p.stdin.write("-1\n")
            p.stdin.flush()
            p.wait()
        for j, label in enumerate(("base", "new")):
            print(f"{name:<10}{label:<6}{stats(t[j])}{100 * ok[j].mean():>8.2f}%{np.percentile(it[j], 99):>8.0f}")
        print(f"{'':<10}new / base per target, median ratio {np.median(t[1] / t[0]):.3f}")
    print(f"load {os.getloadavg()[0]:.2f} (at end)")


if __name__ == "__main__":
    main()
