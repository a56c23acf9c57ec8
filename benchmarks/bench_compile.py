"""Compile cost of the closed-form IK kernels (issue #21): CPU seconds to compile each from an empty numba cache, and
its warm time per call.

Each row is a fresh process with NUMBA_CACHE_DIR a new empty directory and background compilation off; it compiles
one kernel for the argument types the API passes (the Puma 560's closed-form IK of one target) and reports the
process's CPU seconds for that compile (which say more than wall time on a shared machine), then the median warm
call time. `--root` may be given several times (checkouts of the source, e.g. before and after a change): the rows
then alternate between them, repeat by repeat, so that a change in the machine's load hits both alike.

`closed_form` (_ik_closed_kernels: ik_solutions and ik's closed form) calls solve_all and the numerical solver's
core, so its row includes compiling those too; its warm time is of every solution (ik_solutions' mode).

    python benchmarks/bench_compile.py [--repeats 2] [--kernels solve_all nearest_inside closed_form] [--root DIR ...]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
KERNELS = ("solve_all", "nearest_inside", "closed_form")
CALLS = 2000


def child(name: str) -> None:
    """Compile one kernel in this (fresh) process and print {"cpu_s": ..., "warm_us": ...} as JSON."""
    import time

    import numpy as np
    from numba import typeof

    from app.kinematics import _ik_analytic_kernels as K
    from app.kinematics import _ik_closed_kernels as C
    from app.kinematics import ik_analytic
    from app.kinematics.fk import fk, packed
    from app.kinematics.ik import _plan
    from app.kinematics.warm import compile_on_demand
    from app.robotfile import load_robot

    compile_on_demand(False)  # nothing compiles but the kernel measured (the rest runs as plain Python)
    robot = load_robot(Path.cwd() / "robots" / "puma560.yaml")
    q = np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0])
    T = fk(robot, q)
    pk = ik_analytic._pack(robot)
    assert pk is not None
    P, path, BT = packed(robot)
    plan = _plan(robot, None, 1e-9, 100, 0, 0)
    out = np.empty((K.MAX_ROOTS, robot.n + 3))
    w = np.array(plan.w)
    solve_args = (pk.kind, pk.G, pk.idx, pk.vec, pk.add, pk.rev, P, path, BT, w, T, q.copy(), True, out)
    if name == "solve_all":
        kernel, args = K.solve_all, solve_args
    elif name == "closed_form":
        allowed = ik_analytic.allowed(robot, None)  # an int bit set, as the API passes it
        out_all = np.empty((plan.rows, robot.n + 7))
        kernel, args = C.closed_form, (plan.F, plan.Ix, allowed, T, q.copy(), C.ALL, out_all)
    else:
        k, _ = K.solve_all(*solve_args)  # plain Python here
        rows = out[:k].copy()
        Q = np.empty((k, robot.n))
        ok = np.empty(k, dtype=np.bool_)
        kernel, args = K.nearest_inside, (rows, plan.L, q.copy(), Q, ok)
    dispatcher = kernel.dispatcher
    t0 = time.process_time()
    dispatcher.compile(tuple(typeof(a) for a in args))
    cpu = time.process_time() - t0
    dispatcher(*args)
    times = []
    for _ in range(CALLS):
        t = time.perf_counter()
        dispatcher(*args)
        times.append(time.perf_counter() - t)
    print(json.dumps({"cpu_s": cpu, "warm_us": statistics.median(times) * 1e6}))


def run(root: Path, name: str) -> dict[str, float]:
    with tempfile.TemporaryDirectory(prefix="pendant-numba-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, PYTHONPATH=str(root))
        code = f"import sys; sys.path.insert(0, {str(root)!r}); import runpy; " + (
            f"m = runpy.run_path({str(Path(__file__).resolve())!r}); m['child']({name!r})"
        )
        res = subprocess.run(
            [sys.executable, "-c", code], cwd=root, env=env, capture_output=True, text=True, check=True
        )
    result: dict[str, float] = json.loads(res.stdout.strip().splitlines()[-1])
    return result


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--kernels", nargs="+", default=list(KERNELS), choices=KERNELS)
    ap.add_argument("--root", action="append", type=Path, help="a checkout of the source (default: this one)")
    a = ap.parse_args()
    roots = a.root or [ROOT]
    print(f"{'kernel':16} {'source':40} {'compile CPU s':>14} {'warm µs/call':>13}")
    for name in a.kernels:
        for rep in range(a.repeats):
            for root in roots:
                r = run(root.resolve(), name)
                print(f"{name:16} {str(root)[-40:]:40} {r['cpu_s']:14.1f} {r['warm_us']:13.2f}  (repeat {rep + 1})")


if __name__ == "__main__":
    main()
