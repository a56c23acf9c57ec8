"""Closed-form IK beside robotics-toolbox-python (issue #21): per-call times (median, mean, p99, max) and verified
success on random reachable targets at 1e-9 m / 1e-9 rad.

For each robot, N targets T = fk(q) with q uniform inside the limits; every answer is re-checked by Pendant's fk
(compare_toolboxes.verified: masked errors <= 1e-9 and inside the limits), so no solver's own claim counts.
- Pendant ik: a cold solve (q0=None; the closed form where the geometry has one, else Levenberg-Marquardt with
  restarts), one call per target; success = verified.
- Pendant ik warm: q0 = the true q + 0.05 rad (5 mm on a prismatic joint) noise inside the limits, the default method
  (the closed form where there is one) and method="numerical" (Levenberg-Marquardt) timed alternately, target by
  target, so that the machine's load hits both alike.
- Pendant ik_solutions: every solution of the target, one call per target; success = the q the target came from is
  among them (1e-9), and every solution verified. "+ read" times the call and reading every Solution object (they
  are built on first access: ik_analytic.SolutionRows). Every row's calls run back to back, the checks after the
  timed loop: checking each answer between two calls (numpy's fk on its solutions) evicts the solver's code and data
  from the CPU caches and tripled the median per call (2026-12-18, Puma: 23 -> 82 µs), a cost of the benchmark.
- rtb ETS.ik_LM (C++, tol ½·1e-18 on ½|e|², so |e| <= 1e-9, joint limits on), cold (no q0).
- rtb Puma560().ikine_a (its own model; closed form for one configuration), on the Puma only: its configuration
  'lun'... is the one of the true q (each of the 8 is timed alike); success = its answer verified by its own fkine.
This file sits beside compare_toolboxes.py (which would pass 700 lines with it) and reuses its helpers.

    python benchmarks/bench_ik_solutions.py [-n 10000] [--robots puma560 fanuc ...]
"""

from __future__ import annotations

import argparse
import datetime
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from compare_toolboxes import RTB_TOL, TOL, load, rtb_robot, sample_q, verified

from app.kinematics import configuration, fk, ik, ik_solutions

ROBOTS = ("puma560", "fanuc", "stanford", "panda", "scara", "cartesian")


def stats(t: np.ndarray) -> str:
    """median / mean / p99 / max of per-call times [s], in ms."""
    ms = t * 1e3
    return f"{np.median(ms):8.4f} {ms.mean():8.4f} {np.percentile(ms, 99):8.4f} {ms.max():8.3f}"


def row(label: str, ok: np.ndarray, t: np.ndarray) -> None:
    print(f"  {label:34} {100 * ok.mean():8.3f}% {int((~ok).sum()):5d}  {stats(t)}")


def bench(name: str, N: int, rng: np.random.Generator) -> None:
    robot = load(name)
    mask = np.array(robot.task_mask, dtype=float)  # a writable copy: rtb's C++ binding refuses a read-only one
    q_true = sample_q(robot, N, rng)
    T = fk(robot, q_true)
    print(f"{robot.name} ({name}), {N} targets; columns: verified success, failures, ms median / mean / p99 / max")
    ik(robot, T[0])  # compiled kernels loaded (the numerical solver's too, or its first call would count the load)
    ik(robot, T[0], q0=robot.home, method="numerical")
    out = np.empty((N, robot.n))
    t = np.empty(N)
    for k in range(N):
        t0 = time.perf_counter()
        res = ik(robot, T[k])
        t[k] = time.perf_counter() - t0
        out[k] = res.q
    row("Pendant ik (cold)", verified(robot, out, T), t)
    noise = np.where(robot.is_revolute, 0.05, 0.005) * rng.standard_normal((N, robot.n))
    Q0 = np.clip(q_true + noise, robot.qlim[:, 0], robot.qlim[:, 1])
    out_num = np.empty((N, robot.n))
    t_num = np.empty(N)
    for k in range(N):
        t0 = time.perf_counter()
        res = ik(robot, T[k], q0=Q0[k])
        t1 = time.perf_counter()
        res_num = ik(robot, T[k], q0=Q0[k], method="numerical")
        t_num[k] = time.perf_counter() - t1
        t[k] = t1 - t0
        out[k], out_num[k] = res.q, res_num.q
    row(f"Pendant ik (warm, {res.method})", verified(robot, out, T), t)
    row("Pendant ik (warm, numerical)", verified(robot, out_num, T), t_num)
    sols = ik_solutions(robot, T[0])
    if sols.method == "closed form":
        ok = np.empty(N, dtype=bool)
        counts = np.empty(N, dtype=int)
        results = []
        for k in range(N):  # calls back to back, as the toolbox's rows below; checked after the timed loop
            t0 = time.perf_counter()
            sols = ik_solutions(robot, T[k], q_current=q_true[k])
            t[k] = time.perf_counter() - t0
            results.append(sols)
        for k, sols in enumerate(results):
            qs = np.array([s.q for s in sols]).reshape(-1, robot.n)
            counts[k] = len(qs)
            found = len(qs) and np.min(np.max(np.abs(qs - q_true[k]), axis=1)) <= TOL
            ok[k] = bool(found) and bool(verified(robot, qs, np.repeat(T[k][None], len(qs), axis=0)).all())
        row(f"Pendant ik_solutions (mean {counts.mean():.2f})", ok, t)
        for k in range(N):
            t0 = time.perf_counter()
            sols = ik_solutions(robot, T[k], q_current=q_true[k])
            for s in (*sols, *sols.outside_limits):
                s.config  # noqa: B018 - reading each Solution builds it
            t[k] = time.perf_counter() - t0
        row("Pendant ik_solutions + read", ok, t)
    try:
        import roboticstoolbox as rtb
    except ImportError:
        print("  (robotics-toolbox-python not installed: pip install -e '.[bench]')")
        return
    if robot.dh is not None:
        ets = rtb_robot(robot).ets()
        ets.ik_LM(T[0], tol=RTB_TOL, mask=mask)
        for k in range(N):
            t0 = time.perf_counter()
            sol = ets.ik_LM(T[k], tol=RTB_TOL, mask=mask)  # joint limits on: rtb's default
            t[k] = time.perf_counter() - t0
            out[k] = sol[0]
        row("rtb ETS.ik_LM (cold, C++)", verified(robot, out, T), t)
    if name == "puma560":
        puma = rtb.models.DH.Puma560()
        ok = np.empty(N, dtype=bool)
        for k in range(N):
            c = configuration(robot, q_true[k])  # the toolbox's letters mean ours (test_ik_analytic)
            cfg = ("r" if c.shoulder > 0 else "l") + ("u" if c.elbow > 0 else "d") + ("n" if c.wrist > 0 else "f")
            Tk = puma.fkine(q_true[k])
            t0 = time.perf_counter()
            sol = puma.ikine_a(Tk, config=cfg)
            t[k] = time.perf_counter() - t0
            err = np.max(np.abs(puma.fkine(sol.q).A - Tk.A)) if np.all(np.isfinite(sol.q)) else np.inf
            ok[k] = bool(sol.success) and err <= 1e-9
        row("rtb Puma560.ikine_a (its config)", ok, t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-n", type=int, default=10_000)
    ap.add_argument("--robots", nargs="+", default=list(ROBOTS))
    ap.add_argument("--seed", type=int, default=21)
    a = ap.parse_args()
    print(f"bench_ik_solutions.py, {datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC, tol {TOL:g}")
    rng = np.random.default_rng(a.seed)
    for name in a.robots:
        bench(name, a.n, rng)


if __name__ == "__main__":
    main()
