"""Pendant beside robotics-toolbox-python and pinocchio: speed and agreement on the same robots, in one run.

For each robot (Puma 560, Panda, Stanford and the seed SCARA, FANUC and Cartesian arms, from robots/<name>.yaml) the
same chain is built in each peer from Pendant's own model:

- robotics-toolbox-python ("rtb"): a DHRobot of RevoluteDH/PrismaticDH (standard) or RevoluteMDH/PrismaticMDH (modified)
  rows from Pendant's DH table (SI: theta, d, a, alpha, offset, qlim), with Pendant's base and tool. Two rtb columns:
  `DHRobot` (its Python methods: fkine) and `ETS` (robot.ets(), its C++ core: eval, ik_LM).
- pinocchio ("pin"): the model parsed from Pendant's URDF export (app.robotfile.urdf_export.robot_to_urdf, joint
  values equal Pendant q), the tool as the URDF frame "tool"; FK = forwardKinematics + updateFramePlacements,
  from Python.

Measured (time.perf_counter, after a warm-up call, medians of --repeat runs; numpy RNGs seeded from --seed):
- FK 1 config [µs]: one (n,) configuration, one call, the tool pose read out as a numpy 4x4 (Pendant and rtb return
  one; pinocchio's data.oMf[tool].homogeneous); a second row times pinocchio's two calls alone.
- FK batch [configs/s]: Pendant fk on (N, n) (float64 (N, 4, 4)); rtb fkine / ets().eval on the (N, n) array;
  pinocchio in a Python loop (it has no batch call). Also Pendant's float32 positions path (fk_positions).
- IK: targets T = fk(q_true) with q_true uniform inside the limits; "cold" = each solver's default start (Pendant: home,
  then seeded restarts; rtb: its own unseeded random starts in C++), "warm" = q_true + 0.05 rad / 5 mm, clipped into
  the limits, for both. rtb ik_LM's tol bounds E = ½ eᵀWe (the masked squared error / 2), so tol = ½·1e-18 is what makes
  |e| <= 1e-9; every answer of every solver is re-verified with Pendant's fk: masked position error <= 1e-9 m, masked
  rotation error <= 1e-9 rad, joints inside the limits. Reported: verified success %, the solver's own claimed success %
  (where it differs), median, mean, p99 and max time per solve (all targets), and batch throughput (Pendant ik on the
  (N, 4, 4) stack; rtb has no batch IK: N / its loop time). Pinocchio ships no IK solver and is not in these rows.
- workspace [samples/s]: Pendant workspace(robot, N, seed) (float32 tool positions) vs uniform samples inside the limits
  pushed through rtb ets().eval / pinocchio's loop, keeping the tool position.
- jtraj / ctraj [µs per call, 100 steps]: app.jtraj vs rtb.jtraj, app.ctraj vs rtb.ctraj (SE3 ends built beforehand).
- path = ctraj + IK [ms, 50 samples]: Pendant cartesian_path vs a loop of warm-started rtb ik_LM on the same poses.
- dynamics (robots with mass properties: Puma 560, Stanford): rne 1 config [µs] and batch [configs/s] (random q, qd,
  qdd inside the limits), gravload and inertia 1 config [µs]: Pendant rne / gravload / inertia vs rtb DHRobot.rne
  (its C frne; the batch is its own loop over the rows), gravload, inertia, and pinocchio rnea /
  computeGeneralizedGravity / crba on the URDF export (<inertial> from Pendant's links; pinocchio knows no motor
  inertia or friction, so its agreement is checked against Pendant with Jm, B and Tc zeroed).

Ratios are Pendant speed ÷ peer speed (peer time ÷ Pendant time): > 1 means Pendant is faster.

Agreement checks (reported as OK or DISAGREE, with the worst case): FK on --n-check random q (all entries of the 4x4
tool pose, metres) for rtb DHRobot.fkine, rtb ETS.eval and pinocchio, at 1e-9; jtraj q/qd/qdd and ctraj poses against
rtb at 1e-9; rtb DHRobot.ik_LM's claimed solutions verified by Pendant's fk; rne against rtb DHRobot.rne (motor
inertia and friction included) and pinocchio rnea (without them), relative 1e-9.

A missing peer is skipped with a message. Needs the optional extra: pip install -e '.[bench]'.

    python benchmarks/compare_toolboxes.py [--robots puma560 panda ...] [--n-fk 100000] [--n-ik 200] [--repeat 5]
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import app  # noqa: E402
from app.kinematics import Robot, fk, fk_positions, ik, ik_batch  # noqa: E402
from app.kinematics.trajectory import cartesian_path  # noqa: E402
from app.kinematics.transforms import rotation_log  # noqa: E402
from app.robotfile.urdf_export import robot_to_urdf  # noqa: E402

DEFAULT_ROBOTS = ("puma560", "panda", "stanford", "scara", "fanuc", "cartesian")
TOL = 1e-9  # the verified IK tolerance [m | rad] and the FK / trajectory agreement bound
RTB_TOL = 0.5 * TOL**2  # rtb's tol is on E = ½|e|²: this makes |e| <= 1e-9 (checked anyway)
WARM_NOISE_REV = 0.05  # [rad]
WARM_NOISE_PRI = 0.005  # [m]

# --- peers (optional) -----------------------------------------------------------------------------------------------
try:
    import roboticstoolbox as rtb
    from spatialmath import SE3

    RTB_ERROR = ""
except Exception as e:  # ImportError, or a build that fails on import (e.g. numpy ABI)
    rtb = None
    RTB_ERROR = f"{type(e).__name__}: {e}"
try:
    import pinocchio as pin

    PIN_ERROR = ""
except Exception as e:
    pin = None
    PIN_ERROR = f"{type(e).__name__}: {e}"


# --- timing -----------------------------------------------------------------------------------------------------------
def per_call(f: Callable[[], object], number: int, repeat: int) -> float:
    """Median over `repeat` runs of the time of one call [s], each run timing `number` calls (after one warm-up)."""
    f()
    runs = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        runs.append((time.perf_counter() - t0) / number)
    return statistics.median(runs)


def calls_for(f: Callable[[], object], budget_s: float = 0.05) -> int:
    """How many calls of f fit in about budget_s (at least 1), measured once after a warm-up."""
    f()
    t0 = time.perf_counter()
    f()
    dt = max(time.perf_counter() - t0, 1e-7)
    return max(1, int(budget_s / dt))


def timed(f: Callable[[], object], repeat: int, budget_s: float = 0.05) -> float:
    return per_call(f, calls_for(f, budget_s), repeat)


def per_solve_ms(times: np.ndarray) -> dict[str, float]:
    """Median, mean, p99 and max of per-solve times [s], in ms (the tail is the cold start's restarts)."""
    ms = 1e3 * times
    return {
        "median": float(np.median(ms)),
        "mean": float(ms.mean()),
        "p99": float(np.percentile(ms, 99)),
        "max": float(ms.max()),
    }


# --- robots in each peer ---------------------------------------------------------------------------------------------
def load(name: str) -> Robot:
    robot: Robot = app.load_robot(ROOT / "robots" / f"{name}.yaml")
    return robot


def rtb_robot(robot: Robot) -> Any:
    """The same arm as an rtb DHRobot, row by row from Pendant's DH table (SI)."""
    assert robot.dh is not None
    modified = robot.dh.convention == "modified"
    links = []
    for row in robot.dh.rows:
        qlim = np.array(row.qlim, dtype=float)
        if row.kind == "revolute":
            cls = rtb.RevoluteMDH if modified else rtb.RevoluteDH
            links.append(cls(d=row.d, a=row.a, alpha=row.alpha, offset=row.offset, qlim=qlim, **rtb_dynamics(row)))
        else:
            cls = rtb.PrismaticMDH if modified else rtb.PrismaticDH
            links.append(
                cls(theta=row.theta, a=row.a, alpha=row.alpha, offset=row.offset, qlim=qlim, **rtb_dynamics(row))
            )
    return rtb.DHRobot(
        links, name=robot.name, base=SE3(np.array(robot.base), check=False), tool=SE3(np.array(robot.tool), check=False)
    )


def rtb_dynamics(row: Any) -> dict[str, Any]:
    """The toolbox Link's dynamic parameters of a DH row (m, r, I, Jm, G, B, Tc), empty when it has none."""
    d = row.dyn
    if d is None:
        return {}
    return {"m": d.mass, "r": d.com, "I": np.array(d.inertia), "Jm": d.Jm, "G": d.G, "B": d.B, "Tc": list(d.Tc)}


def without_drive(robot: Robot) -> Robot:
    """The robot with motor inertia and friction zeroed (what pinocchio models)."""
    joints = tuple(
        dataclasses.replace(j, dyn=j.dyn.replace(Jm=0.0, B=0.0, Tc=(0.0, 0.0))) if j.dyn is not None else j
        for j in robot.joints
    )
    return robot.replace(joints=joints)


class PinModel:
    """A pinocchio model of the robot from Pendant's URDF export; pose(q) is the world pose of the frame "tool"."""

    def __init__(self, robot: Robot) -> None:
        self.model = pin.buildModelFromXML(robot_to_urdf(robot, geometry=False))
        self.data = self.model.createData()
        self.frame = self.model.getFrameId("tool")
        if self.model.nq != robot.n:
            raise RuntimeError(f"{robot.name}: pinocchio model has nq={self.model.nq}, Pendant n={robot.n}")

    def fk(self, q: np.ndarray) -> Any:
        pin.forwardKinematics(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        return self.data.oMf[self.frame]

    def pose(self, q: np.ndarray) -> np.ndarray:
        return np.array(self.fk(q).homogeneous)

    def batch_positions(self, Q: np.ndarray) -> np.ndarray:
        out = np.empty((Q.shape[0], 3))
        model, data, frame = self.model, self.data, self.frame
        for k in range(Q.shape[0]):
            pin.forwardKinematics(model, data, Q[k])
            pin.updateFramePlacements(model, data)
            out[k] = data.oMf[frame].translation
        return out

    def batch_poses(self, Q: np.ndarray) -> np.ndarray:
        out = np.empty((Q.shape[0], 4, 4))
        model, data, frame = self.model, self.data, self.frame
        for k in range(Q.shape[0]):
            pin.forwardKinematics(model, data, Q[k])
            pin.updateFramePlacements(model, data)
            out[k] = data.oMf[frame].homogeneous
        return out


# --- helpers ----------------------------------------------------------------------------------------------------------
def sample_q(robot: Robot, N: int, rng: np.random.Generator) -> np.ndarray:
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    return rng.uniform(lo, hi, size=(N, robot.n))


def warm_starts(robot: Robot, q_true: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    noise = np.where(robot.is_revolute, WARM_NOISE_REV, WARM_NOISE_PRI)
    q0 = q_true + rng.uniform(-1.0, 1.0, q_true.shape) * noise
    return np.clip(q0, robot.qlim[:, 0], robot.qlim[:, 1])


def verified(robot: Robot, q: np.ndarray, T: np.ndarray, tol: float = TOL) -> np.ndarray:
    """(N,) bool, independent of any solver: Pendant fk at q, masked position / rotation error <= tol, inside limits."""
    rows = np.asarray(robot.task_mask) != 0
    q = np.atleast_2d(q)
    T = T.reshape(-1, 4, 4)
    Tq = fk(robot, q)
    dp = T[:, :3, 3] - Tq[:, :3, 3]
    dr = rotation_log(T[:, :3, :3] @ np.swapaxes(Tq[:, :3, :3], 1, 2))
    pe = np.linalg.norm(dp[:, rows[:3]], axis=1)
    re = np.linalg.norm(dr[:, rows[3:]], axis=1)
    inside = np.all((q >= robot.qlim[:, 0]) & (q <= robot.qlim[:, 1]), axis=1)
    ok: np.ndarray = (pe <= tol) & (re <= tol) & inside & np.all(np.isfinite(q), axis=1)
    return ok


class Table:
    """Rows of (measure, unit, kind, {column: value}); kind "time" (lower is better) or "rate" (higher is better)."""

    COLUMNS = ("Pendant", "rtb DHRobot", "rtb ETS", "pinocchio")

    def __init__(self) -> None:
        self.rows: list[tuple[str, str, str, dict[str, Any]]] = []

    def add(self, measure: str, unit: str, kind: str, **values: Any) -> None:
        self.rows.append((measure, unit, kind, values))

    @staticmethod
    def fmt(v: Any) -> str:
        if v is None:
            return "—"
        if isinstance(v, str):
            return v
        a = abs(v)
        if a >= 1e6:
            return f"{v / 1e6:.2f} M"
        if a >= 1e4:
            return f"{v / 1e3:.0f} k"
        if a >= 100:
            return f"{v:.0f}"
        if a >= 10:
            return f"{v:.1f}"
        if a >= 1:
            return f"{v:.2f}"
        return f"{v:.3f}"

    def render(self) -> str:
        head = f"  {'measure':<30} {'unit':<10}" + "".join(f"{c:>14}" for c in self.COLUMNS)
        head += "".join(f"{'÷' + c.split()[-1]:>11}" for c in self.COLUMNS[1:])
        lines = [head, "  " + "-" * (len(head) - 2)]
        for measure, unit, kind, vals in self.rows:
            cells = [self.fmt(vals.get(k)) for k in ("pendant", "dhrobot", "ets", "pin")]
            line = f"  {measure:<30} {unit:<10}" + "".join(f"{c:>14}" for c in cells)
            p = vals.get("pendant")
            for k in ("dhrobot", "ets", "pin"):
                v = vals.get(k)
                if (
                    kind in ("time", "rate")
                    and isinstance(p, (int, float))
                    and isinstance(v, (int, float))
                    and p > 0
                    and v > 0
                ):
                    r = v / p if kind == "time" else p / v
                    line += f"{r:>10.2f}×" if r < 100 else f"{r:>10.0f}×"
                else:
                    line += f"{'':>11}"
            lines.append(line)
        return "\n".join(lines)


# --- one robot -------------------------------------------------------------------------------------------------------
def bench_robot(name: str, args: argparse.Namespace, disagreements: list[str]) -> str:
    robot = load(name)
    n = robot.n
    conv = robot.dh.convention if robot.dh is not None else "URDF"
    out = [f"\n{robot.name} ({name}.yaml: {n} joints, {conv} DH, IK mask {robot.task_mask.astype(int).tolist()})"]
    rng = np.random.default_rng(args.seed)
    mask = np.array(robot.task_mask, dtype=float)  # a writable copy: rtb's C++ binding refuses a read-only mask
    R = args.repeat

    dh: Any = None  # rtb DHRobot
    ets: Any = None  # its ETS (C++)
    pm: PinModel | None = None
    if rtb is not None:
        if robot.dh is None:
            out.append("  rtb: skipped (robot has no DH table)")
        else:
            dh = rtb_robot(robot)
            ets = dh.ets()
    if pin is not None:
        try:
            pm = PinModel(robot)
        except Exception as e:
            out.append(f"  pinocchio: skipped ({type(e).__name__}: {e})")

    # --- agreement ---
    Qc = sample_q(robot, args.n_check, rng)
    Tp = fk(robot, Qc)
    checks = []

    def agree(what: str, other: np.ndarray, bound: float = TOL) -> None:
        err = np.abs(other - Tp).reshape(len(Qc), -1).max(axis=1)
        k = int(np.argmax(err))
        status = "OK" if err[k] <= bound else "DISAGREE"
        checks.append(f"{what} {status} (max |ΔT| {err[k]:.1e} m)")
        if status != "OK":
            disagreements.append(
                f"{robot.name}: {what} differs from Pendant fk by {err[k]:.3e} "
                f"at q = {np.array2string(Qc[k], precision=6)}"
            )

    if dh is not None:
        agree("rtb DHRobot.fkine", np.asarray(dh.fkine(Qc).A))
        agree("rtb ETS.eval", ets.eval(Qc))
    if pm is not None:
        agree("pinocchio", pm.batch_poses(Qc))

    # --- FK ---
    t = Table()
    q1 = Qc[0].copy()
    single: dict[str, Any] = {"pendant": 1e6 * timed(lambda: fk(robot, q1), R)}
    if dh is not None:
        single["dhrobot"] = 1e6 * timed(lambda: dh.fkine(q1), R)
        single["ets"] = 1e6 * timed(lambda: ets.eval(q1), R)
    calls_only: dict[str, Any] = {}
    if pm is not None:
        # pre-bound; what Pendant and rtb return is a numpy 4x4, so the first row reads pinocchio's placement out as
        # one too (the "forwardKinematics plus reading the placement"); the second row is the two calls alone
        fkin, upd, model, data, frame = pin.forwardKinematics, pin.updateFramePlacements, pm.model, pm.data, pm.frame
        single["pin"] = 1e6 * timed(lambda: (fkin(model, data, q1), upd(model, data), data.oMf[frame].homogeneous), R)
        calls_only = {
            "pendant": 1e6 * timed(lambda: fk(robot, q1), R),
            "pin": 1e6 * timed(lambda: (fkin(model, data, q1), upd(model, data)), R),
        }
    t.add("FK, 1 config, 4×4 read", "µs", "time", **single)
    if calls_only:
        t.add("FK, 1 config, pin calls only", "µs", "time", **calls_only)

    N = args.n_fk
    Q = sample_q(robot, N, rng)
    batch: dict[str, Any] = {"pendant": N / timed(lambda: fk(robot, Q), R, 0.0)}
    Qs = Q[: max(1, N // 50)]  # the slow per-config peers get fewer configurations
    if dh is not None:
        batch["dhrobot"] = len(Qs) / timed(lambda: dh.fkine(Qs), R, 0.0)
        batch["ets"] = N / timed(lambda: ets.eval(Q), R, 0.0)
    if pm is not None:
        Qp = Q[: max(1, N // 5)]
        batch["pin"] = len(Qp) / timed(lambda: pm.batch_poses(Qp), R, 0.0)
    t.add(f"FK batch (N={N})", "configs/s", "rate", **batch)
    Q32 = Q.astype(np.float32)
    t.add(
        "FK batch, positions float32", "configs/s", "rate", pendant=N / timed(lambda: fk_positions(robot, Q32), R, 0.0)
    )

    # --- IK ---
    K = args.n_ik
    q_true = sample_q(robot, K, rng)
    T_targets = fk(robot, q_true)
    q_warm = warm_starts(robot, q_true, rng)
    ik(robot, T_targets[0], tol=TOL)  # warm-up (compiled kernels)
    ik_batch(robot, T_targets[:4], tol=TOL)
    if ets is not None:
        ets.ik_LM(T_targets[0], tol=RTB_TOL, mask=mask)

    for label, starts in (("cold", None), ("warm", q_warm)):
        qs_p = np.empty((K, n))
        times_p = np.empty(K)
        for k in range(K):
            q0 = None if starts is None else starts[k]
            t0 = time.perf_counter()
            res = ik(robot, T_targets[k], q0=q0, tol=TOL)
            times_p[k] = time.perf_counter() - t0
            qs_p[k] = res.q
        ok_p = verified(robot, qs_p, T_targets)
        row_ok: dict[str, Any] = {"pendant": f"{100 * ok_p.mean():.2f}%"}
        stats_p = per_solve_ms(times_p)
        tb = []
        for _ in range(R):
            t0 = time.perf_counter()
            ik_batch(robot, T_targets, q0=starts, tol=TOL)
            tb.append(time.perf_counter() - t0)
        row_b: dict[str, Any] = {"pendant": K / statistics.median(tb)}
        threads = numba.get_num_threads()
        numba.set_num_threads(1)  # what one core gives (the other may be busy on a shared machine)
        try:
            tb1 = []
            for _ in range(R):
                t0 = time.perf_counter()
                ik_batch(robot, T_targets, q0=starts, tol=TOL)
                tb1.append(time.perf_counter() - t0)
        finally:
            numba.set_num_threads(threads)
        row_b1: dict[str, Any] = {"pendant": K / statistics.median(tb1)}
        if ets is not None:
            qs_r = np.empty((K, n))
            claimed = np.empty(K, dtype=bool)
            times_r = np.empty(K)
            for k in range(K):
                q0 = None if starts is None else starts[k]
                t0 = time.perf_counter()
                sol = ets.ik_LM(T_targets[k], q0=q0, tol=RTB_TOL, mask=mask)
                times_r[k] = time.perf_counter() - t0
                qs_r[k] = sol.q
                claimed[k] = sol.success
            ok_r = verified(robot, qs_r, T_targets)
            row_ok["ets"] = f"{100 * ok_r.mean():.2f}%" + (
                f" ({100 * claimed.mean():.0f}% cl.)" if (claimed != ok_r).any() else ""
            )
            stats_r = per_solve_ms(times_r)
            row_b["ets"] = K / float(times_r.sum())
            row_b1["ets"] = row_b["ets"]
        t.add(f"IK {label}: verified success", f"of {K}", "info", **row_ok)
        for stat, v in stats_p.items():
            t.add(
                f"IK {label}: {stat} per solve",
                "ms",
                "time",
                pendant=v,
                **({} if ets is None else {"ets": stats_r[stat]}),
            )
        t.add(f"IK {label}: batch ({threads} threads)", "solves/s", "rate", **row_b)
        t.add(f"IK {label}: batch (1 thread)", "solves/s", "rate", **row_b1)

    # rtb's DHRobot.ik_LM (the robot-level method users call): are its claimed successes real?
    if dh is not None:
        k_dh = min(K, 20)
        sols = [dh.ik_LM(T_targets[k], q0=q_warm[k], tol=RTB_TOL, mask=mask) for k in range(k_dh)]
        claimed_dh = np.array([s.success for s in sols])
        ok_dh = verified(robot, np.array([s.q for s in sols]), T_targets[:k_dh])
        bad = claimed_dh & ~ok_dh
        if bad.any():
            k = int(np.argmax(bad))
            err = np.abs(fk(robot, sols[k].q) - T_targets[k]).max()
            checks.append(
                f"rtb DHRobot.ik_LM WRONG ({int(bad.sum())}/{k_dh} claimed successes miss by up to {err:.2e})"
            )
            disagreements.append(
                f"{robot.name}: rtb DHRobot.ik_LM claims success on {int(bad.sum())} of {k_dh} warm-started targets "
                f"whose answers Pendant's fk puts {err:.3e} (max |ΔT|) away from the target; ETS.ik_LM on the same "
                "targets is right (see docs/benchmarks.md)"
            )
        else:
            checks.append(f"rtb DHRobot.ik_LM OK ({int(claimed_dh.sum())}/{k_dh} claimed, all verified)")

    # --- workspace ---
    W = args.n_ws
    ws: dict[str, Any] = {"pendant": W / timed(lambda: app.workspace(robot, W, seed=args.seed), R, 0.0)}
    lo = np.where(np.isfinite(robot.qlim[:, 0]), robot.qlim[:, 0], -np.pi)
    hi = np.where(np.isfinite(robot.qlim[:, 1]), robot.qlim[:, 1], np.pi)

    def rtb_ws(Nw: int) -> np.ndarray:
        q = np.random.default_rng(args.seed).uniform(lo, hi, size=(Nw, n))
        return np.asarray(ets.eval(q)[:, :3, 3])

    if ets is not None:
        ws["ets"] = W / timed(lambda: rtb_ws(W), R, 0.0)
    if pm is not None:
        Wp = max(1, W // 5)
        ws["pin"] = Wp / timed(
            lambda: pm.batch_positions(np.random.default_rng(args.seed).uniform(lo, hi, size=(Wp, n))), R, 0.0
        )
    t.add(f"workspace (N={W})", "samples/s", "rate", **ws)

    # --- trajectories ---
    qa, qb = sample_q(robot, 2, rng)
    M = 100
    jt: dict[str, Any] = {"pendant": 1e6 * timed(lambda: app.jtraj(qa, qb, M), R)}
    Ta, Tb = fk(robot, qa), fk(robot, qb)
    ct: dict[str, Any] = {"pendant": 1e6 * timed(lambda: app.ctraj(Ta, Tb, M), R)}
    if rtb is not None:
        jt["ets"] = 1e6 * timed(lambda: rtb.jtraj(qa, qb, M), R)
        SA, SB = SE3(Ta, check=False), SE3(Tb, check=False)
        ct["ets"] = 1e6 * timed(lambda: rtb.ctraj(SA, SB, M), R)
        # agreement of the generators themselves
        qp, qdp, qddp = app.jtraj(qa, qb, M)
        tr = rtb.jtraj(qa, qb, M)
        ej = max(np.abs(qp - tr.q).max(), np.abs(qdp - tr.qd).max(), np.abs(qddp - tr.qdd).max())
        ec = float(np.abs(app.ctraj(Ta, Tb, M) - np.asarray(rtb.ctraj(SA, SB, M).A)).max())
        for what, worst in (("rtb.jtraj (q, qd, qdd)", ej), ("rtb.ctraj (poses)", ec)):
            checks.append(f"{what} {'OK' if worst <= TOL else 'DISAGREE'} (max {worst:.1e})")
            if worst > TOL:
                disagreements.append(f"{robot.name}: {what} differs from Pendant's by {worst:.3e}")
    t.add(f"jtraj ({M} steps)", "µs", "time", **jt)
    t.add(f"ctraj ({M} poses)", "µs", "time", **ct)

    # ctraj + IK along the line: a short move from qa towards a nearby configuration, 50 samples
    qc = np.clip(qa + np.where(robot.is_revolute, 0.3, 0.03), robot.qlim[:, 0], robot.qlim[:, 1])
    Tline = app.ctraj(fk(robot, qa), fk(robot, qc), 50)
    path_t = []
    for _ in range(R):
        t0 = time.perf_counter()
        pr = cartesian_path(robot, Tline, qa, tol=TOL)
        path_t.append(time.perf_counter() - t0)
    p_ok = pr.success and bool(verified(robot, pr.q, Tline).all())
    row_path: dict[str, Any] = {"pendant": 1e3 * statistics.median(path_t)}
    row_path_ok: dict[str, Any] = {"pendant": "all 50" if p_ok else f"{len(pr.q)}/50"}
    if ets is not None:

        def rtb_path() -> np.ndarray:
            qs = np.empty((len(Tline), n))
            qp = qa
            for k in range(len(Tline)):
                qp = ets.ik_LM(Tline[k], q0=qp, tol=RTB_TOL, mask=mask).q
                qs[k] = qp
            return qs

        rtb_path()
        rt = []
        for _ in range(R):
            t0 = time.perf_counter()
            qs_line = rtb_path()
            rt.append(time.perf_counter() - t0)
        okl = verified(robot, qs_line, Tline)
        jumps = np.abs(np.diff(np.vstack([qa, qs_line]), axis=0)).max(axis=1) > math.radians(20)
        row_path["ets"] = 1e3 * statistics.median(rt)
        n_jumps = int(jumps.sum())  # joint steps > 20° between samples: the solver switched branch
        row_path_ok["ets"] = f"{int(okl.sum())}/50" + (f", {n_jumps} jump{'s' * (n_jumps > 1)}" if n_jumps else "")
    t.add("path: ctraj + IK, 50 poses", "ms", "time", **row_path)
    t.add("path: verified samples", "", "info", **row_path_ok)
    if robot.has_dynamics:
        dynamics_rows(robot, dh, pm, t, args, rng, checks, disagreements)

    out.append(t.render())
    out.append("  checks: " + "; ".join(checks) if checks else "  checks: (no peer)")
    return "\n".join(out)


def dynamics_rows(
    robot: Robot,
    dh: Any,
    pm: PinModel | None,
    t: Table,
    args: argparse.Namespace,
    rng: np.random.Generator,
    checks: list[str],
    disagreements: list[str],
) -> None:
    """rne, gravload and inertia rows, and their agreement with rtb (full model) and pinocchio (no drive)."""
    R = args.repeat
    n = robot.n
    N = args.n_dyn
    Q = sample_q(robot, N, rng)
    QD, QDD = rng.uniform(-1.0, 1.0, (2, N, n))
    q1, qd1, qdd1 = Q[0].copy(), QD[0].copy(), QDD[0].copy()
    bare = without_drive(robot)
    pmodel = pdata = None
    if pm is not None:  # the export carries the links' inertials; pinocchio ignores the drive
        pmodel = pin.buildModelFromXML(robot_to_urdf(bare, geometry=False))
        pdata = pmodel.createData()
    one: dict[str, Any] = {"pendant": 1e6 * timed(lambda: app.rne(robot, q1, qd1, qdd1), R)}
    grav: dict[str, Any] = {"pendant": 1e6 * timed(lambda: app.gravload(robot, q1), R)}
    mass: dict[str, Any] = {"pendant": 1e6 * timed(lambda: app.inertia(robot, q1), R)}
    batch: dict[str, Any] = {"pendant": N / timed(lambda: app.rne(robot, Q, QD, QDD), R, 0.0)}
    Qs, QDs, QDDs = Q[: max(1, N // 20)], QD[: max(1, N // 20)], QDD[: max(1, N // 20)]
    worst: list[tuple[str, float]] = []
    if dh is not None:
        one["dhrobot"] = 1e6 * timed(lambda: dh.rne(q1, qd1, qdd1), R)
        grav["dhrobot"] = 1e6 * timed(lambda: dh.gravload(q1), R)
        mass["dhrobot"] = 1e6 * timed(lambda: dh.inertia(q1), R)
        batch["dhrobot"] = len(Qs) / timed(lambda: dh.rne(Qs, QDs, QDDs), R, 0.0)
        ours, theirs = app.rne(robot, Qs, QDs, QDDs), dh.rne(Qs, QDs, QDDs)
        worst.append(("rtb DHRobot.rne", float(np.max(np.abs(ours - theirs) / (1.0 + np.abs(theirs))))))
    if pmodel is not None:
        rnea, ggrav, crba = pin.rnea, pin.computeGeneralizedGravity, pin.crba
        one["pin"] = 1e6 * timed(lambda: rnea(pmodel, pdata, q1, qd1, qdd1), R)
        grav["pin"] = 1e6 * timed(lambda: ggrav(pmodel, pdata, q1), R)
        mass["pin"] = 1e6 * timed(lambda: crba(pmodel, pdata, q1), R)

        def pin_batch() -> np.ndarray:
            out = np.empty((len(Qs), n))
            for k in range(len(Qs)):
                out[k] = rnea(pmodel, pdata, Qs[k], QDs[k], QDDs[k])
            return out

        batch["pin"] = len(Qs) / timed(pin_batch, R, 0.0)
        theirs = pin_batch()
        ours = app.rne(bare, Qs, QDs, QDDs)
        worst.append(("pinocchio rnea", float(np.max(np.abs(ours - theirs) / (1.0 + np.abs(theirs))))))
    t.add("rne, 1 config", "µs", "time", **one)
    t.add(f"rne batch (N={N})", "configs/s", "rate", **batch)
    t.add("gravload, 1 config", "µs", "time", **grav)
    t.add("inertia M(q), 1 config", "µs", "time", **mass)
    for what, err in worst:
        checks.append(f"{what} {'OK' if err <= TOL else 'DISAGREE'} (max rel {err:.1e})")
        if err > TOL:
            disagreements.append(f"{robot.name}: {what} differs from Pendant rne by {err:.3e} (relative)")


def machine() -> str:
    cpu = "?"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    vers = [f"python {platform.python_version()}", f"numpy {np.__version__}", f"numba {numba.__version__}"]
    vers.append(f"roboticstoolbox-python {rtb.__version__}" if rtb is not None else "rtb missing")
    vers.append(f"pinocchio {pin.__version__}" if pin is not None else "pinocchio missing")
    load = "load average {:.2f} {:.2f} {:.2f}".format(*os.getloadavg())
    return (
        f"{datetime.datetime.now().isoformat(timespec='minutes')}  {platform.node()}  nproc {os.cpu_count()}  {cpu}\n"
        f"{', '.join(vers)}, numba threads {numba.get_num_threads()}\n{load} (at start)"
    )


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--robots", nargs="+", default=list(DEFAULT_ROBOTS))
    p.add_argument("--n-fk", type=int, default=100_000, help="configurations for batch FK")
    p.add_argument("--n-ik", type=int, default=200, help="IK targets per robot")
    p.add_argument("--n-ws", type=int, default=200_000, help="workspace samples")
    p.add_argument("--n-dyn", type=int, default=100_000, help="configurations for batch rne")
    p.add_argument("--n-check", type=int, default=1000, help="random q for the FK agreement check")
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args(argv)

    print(__doc__.splitlines()[0])
    print(machine())
    if rtb is None:
        print(f"robotics-toolbox-python: missing, skipped ({RTB_ERROR}); pip install -e '.[bench]'")
    if pin is None:
        print(f"pinocchio: missing, skipped ({PIN_ERROR}); pip install -e '.[bench]' (PyPI package 'pin')")
    print("Ratios ÷X = Pendant speed / X's speed (> 1: Pendant faster). IK success verified by Pendant's fk at 1e-9.")
    disagreements: list[str] = []
    for name in args.robots:
        print(bench_robot(name, args, disagreements), flush=True)
    print("\nload average {:.2f} {:.2f} {:.2f} (at end)".format(*os.getloadavg()))
    if disagreements:
        print("\nDISAGREEMENTS:")
        for d in disagreements:
            print("  - " + d)
    else:
        print("\nNo disagreements: FK, jtraj and ctraj agree with every peer to 1e-9.")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
