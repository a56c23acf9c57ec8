"""IK benchmark: verified success rate, single-solve times (cold and warm) and batch throughput per robot.

For each robot, N random reachable targets T = fk(q_true) with q_true uniform inside the joint limits:
- cold: ik(robot, T) with q0=None, one call per target (--best-of k: the fastest of k): median, mean, p95, p99, max,
  and the p99 of its CPU time (time.thread_time; on a loaded machine the wall tail is mostly waiting for a core) and
  of its LM iterations;
- warm: q0 = q_true + noise (0.05 rad on revolute joints, 0.005 m on prismatic ones), moved into the limits;
- solved: ik on a target its q0 already meets (0 iterations): the per-call overhead around the compiled kernel, µs;
- batch: ik(robot, T_all) on the (N, 4, 4) stack, cold and warm (median of three runs); '1 thr/s' is the cold batch
  on one numba thread (what one core gives; the other may be busy on a shared machine);
- path: cartesian_path over 100 samples of a 5 cm straight line from a reachable pose, ms (best of 20).
Success is re-verified here, independently of the solver: fk at the returned q, the masked position / rotation error
<= tol and the joints inside their limits. Times by time.perf_counter after a warm-up (compilation) call.

Robots come from robots/<name>.yaml.

    python benchmarks/bench_ik.py [-n 1000] [--tol 1e-9] [--robots puma560 panda ...] [--best-of 3]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from app.kinematics import Robot, fk  # noqa: E402
from app.kinematics.ik import BatchIKResult, IKResult, ik, ik_batch  # noqa: E402
from app.kinematics.trajectory import cartesian_path, ctraj  # noqa: E402
from app.kinematics.transforms import rotation_log  # noqa: E402
from app.robotfile import load_robot  # noqa: E402

DEFAULT_ROBOTS = ("puma560", "panda", "stanford", "fanuc", "scara", "cartesian", "ur5", "walker_leg")


def load(name: str) -> Robot:
    """robots/<name>.yaml, or the robot file at name when it is a path (ends in .yaml or .urdf, or has a '/')."""
    path = Path(name) if "/" in name or name.endswith((".yaml", ".urdf")) else ROOT / "robots" / f"{name}.yaml"
    robot: Robot = load_robot(path)
    return robot


def sample(robot: Robot, N: int, rng: np.random.Generator) -> np.ndarray:
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi, size=(N, robot.n))


def verified(robot: Robot, q: np.ndarray, T: np.ndarray, tol: float) -> np.ndarray:
    """(N,) bool: an independent check of the solver's claims (public fk, numpy rotation log)."""
    rows = np.asarray(robot.task_mask) != 0
    Tq = fk(robot, q)
    dp = T[:, :3, 3] - Tq[:, :3, 3]
    dr = rotation_log(T[:, :3, :3] @ np.swapaxes(Tq[:, :3, :3], 1, 2))
    pe = np.linalg.norm(dp[:, rows[:3]], axis=1)
    re = np.linalg.norm(dr[:, rows[3:]], axis=1)
    inside = np.all((q >= robot.qlim[:, 0]) & (q <= robot.qlim[:, 1]), axis=1)
    return (pe <= tol) & (re <= tol) & inside


def single(
    robot: Robot, T: np.ndarray, Q0: np.ndarray | None, tol: float, best_of: int = 1
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(wall times [s], CPU times [s] (time.thread_time: what the solve cost, without the waits for a core that a
    shared machine adds to the wall tail), LM iterations (N,), q (N, n), claimed successes (N,)). best_of > 1: each
    target is solved that many times in a row (the same deterministic work) and its smallest times are kept, which
    removes most of a loaded machine's scheduling noise from the tail (the repeats find the target in the cache)."""
    times = np.full(len(T), np.inf)
    cpu = np.full(len(T), np.inf)
    iters = np.empty(len(T))
    q = np.empty((len(T), robot.n))
    claimed = np.empty(len(T), dtype=bool)
    for i in range(len(T)):
        q0 = None if Q0 is None else Q0[i]
        for _ in range(best_of):
            c0 = time.thread_time()
            t0 = time.perf_counter()
            res = ik(robot, T[i], q0=q0, tol=tol)
            times[i] = min(times[i], time.perf_counter() - t0)
            cpu[i] = min(cpu[i], time.thread_time() - c0)
        assert isinstance(res, IKResult)
        q[i], claimed[i], iters[i] = res.q, res.success, res.iterations
    return times, cpu, iters, q, claimed


def batch(robot: Robot, T: np.ndarray, Q0: np.ndarray | None, tol: float, repeats: int = 3) -> tuple[float, object]:
    """(median wall time of `repeats` batch solves [s], the last result): the machine is shared, one run is noisy."""
    times = []
    res: object = None
    for _ in range(repeats):
        t0 = time.perf_counter()
        res = ik(robot, T, q0=Q0, tol=tol)
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), res


def solved_us(robot: Robot, T: np.ndarray, q: np.ndarray, tol: float, k: int = 200) -> float:
    """Median µs of ik on targets whose q0 is already the answer."""
    times = np.empty(k)
    for i in range(k):
        j = i % len(T)
        t0 = time.perf_counter()
        ik(robot, T[j], q0=q[j], tol=tol)
        times[i] = time.perf_counter() - t0
    return float(np.median(times)) * 1e6


def path_ms(robot: Robot, T: np.ndarray, q: np.ndarray, tol: float) -> tuple[float, bool]:
    """(best ms of cartesian_path over 100 samples of a 5 cm line, whether it succeeded): the first target whose line
    solves, else the last one tried."""
    ok = False
    for j in range(min(len(T), 10)):
        T1 = T[j].copy()
        T1[:3, 3] += (0.03, 0.03, -0.028)
        P = ctraj(T[j], T1, 100)
        ok = cartesian_path(robot, P, q[j], tol=tol).success
        if ok:
            break
    best = np.inf
    for _ in range(20):
        t0 = time.perf_counter()
        cartesian_path(robot, P, q[j], tol=tol)
        best = min(best, time.perf_counter() - t0)
    return best * 1e3, ok


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-n", type=int, default=1000, help="targets per robot")
    ap.add_argument("--tol", type=float, default=1e-9)
    ap.add_argument("--robots", nargs="*", default=list(DEFAULT_ROBOTS))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--best-of", type=int, default=1, help="cold solves per target, the fastest kept (see single)")
    args = ap.parse_args()
    N, tol = args.n, args.tol
    best = f"; cold times the fastest of {args.best_of} solves per target" if args.best_of > 1 else ""
    load_now = os.getloadavg()[0]
    print(f"{N} random reachable targets per robot, tol {tol:g} (verified); times in ms{best}; load {load_now:.2f}")
    print("('!' after a path time: no 5 cm line from the first 10 targets solved; the time is of a path that stops)")
    head = (
        f"{'robot':<18}{'mask':<8}{'cold ok':>9}{'warm ok':>9}{'cold med':>10}{'cold mean':>10}{'cold p95':>10}"
        f"{'cold p99':>10}{'cold max':>10}{'cpu p99':>10}{'it p99':>8}"
        f"{'warm med':>10}{'warm p95':>10}{'solved µs':>10}{'batch/s':>10}{'1 thr/s':>10}{'warm b/s':>10}"
        f"{'path ms':>9}{'false ok':>9}"
    )
    print(head)
    for name in args.robots:
        robot = load(name)
        rng = np.random.default_rng(args.seed)
        q_true = sample(robot, N, rng)
        T = fk(robot, q_true)
        noise = np.where(robot.is_revolute, 0.05, 0.005) * rng.standard_normal((N, robot.n))
        Q0 = np.clip(q_true + noise, robot.qlim[:, 0], robot.qlim[:, 1])
        ik(robot, T[0])  # compile / load the kernels
        ik_batch(robot, T[:4])
        tc, uc, ic, qc, cc = single(robot, T, None, tol, args.best_of)
        tw, _, _, qw, cw = single(robot, T, Q0, tol)
        t_solved = solved_us(robot, T, q_true, tol)
        t_path, path_ok = path_ms(robot, T, q_true, tol)
        vc, vw = verified(robot, qc, T, tol), verified(robot, qw, T, tol)
        tb, b = batch(robot, T, None, tol)
        tbw, bw = batch(robot, T, Q0, tol)
        threads = numba.get_num_threads()
        numba.set_num_threads(1)
        tb1, b1 = batch(robot, T, None, tol)
        numba.set_num_threads(threads)
        assert isinstance(b, BatchIKResult) and isinstance(bw, BatchIKResult) and isinstance(b1, BatchIKResult)
        vb, vbw, vb1 = (verified(robot, x.q, T, tol) for x in (b, bw, b1))
        claims = [(cc, vc), (cw, vw), (b.success, vb), (bw.success, vbw), (b1.success, vb1)]
        false_ok = int(sum(np.sum(c & ~v) for c, v in claims))  # claimed successes the re-check refutes
        mask = "".join("xyzXYZ"[i] if m else "-" for i, m in enumerate(np.asarray(robot.task_mask) != 0))
        print(
            f"{robot.name[:17]:<18}{mask:<8}{100 * vc.mean():>8.2f}%{100 * vw.mean():>8.2f}%"
            f"{1e3 * np.median(tc):>10.3f}{1e3 * np.mean(tc):>10.3f}{1e3 * np.percentile(tc, 95):>10.3f}"
            f"{1e3 * np.percentile(tc, 99):>10.3f}{1e3 * np.max(tc):>10.3f}{1e3 * np.percentile(uc, 99):>10.3f}"
            f"{np.percentile(ic, 99):>8.0f}"
            f"{1e3 * np.median(tw):>10.3f}{1e3 * np.percentile(tw, 95):>10.3f}{t_solved:>10.1f}"
            f"{vb.sum() / tb:>10.0f}{vb1.sum() / tb1:>10.0f}{vbw.sum() / tbw:>10.0f}"
            f"{t_path:>8.2f}{'' if path_ok else '!':1}{false_ok:>9d}"
        )


if __name__ == "__main__":
    main()
