"""Inverse kinematics: solve, verify, list the alternative solutions, and fail honestly when a target is out of reach.

MATLAB (Robotics Toolbox 10):  q = robot.ikine(T)   or   q = robot.ikunc(T)
Pendant:                       res = app.ik(robot, T)   ->  res.q, res.success, res.position_error, res.reason

Success means the residual was recomputed by forward kinematics at the returned q and is within tol (position [m] and
rotation [rad]), and every joint is inside its limits.

Run: python examples/02_inverse_kinematics.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import app
from app.kinematics import BatchIKResult
from app.kinematics.transforms import pose_to_matrix

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def show(robot: app.Robot, res: app.IKResult) -> str:
    q = np.round(robot.to_file_units(res.q) + 0.0, 3)
    return f"q = {q}  position error {res.position_error:.1e} m, rotation error {res.rotation_error:.1e} rad"


def main() -> None:
    # A 6-axis arm, full pose (FANUC from the seed tutorial: modified DH, mm).
    fanuc = app.load_robot(ROBOTS / "fanuc.yaml")
    q_true = fanuc.from_file_units([20, -30, 40, 10, 30, -15])
    T = app.fk(fanuc, q_true)
    res = app.ik(fanuc, T)  # cold start: from home, then seeded random restarts
    assert isinstance(res, app.IKResult)
    print(
        f"{fanuc.name}, cold start: success={res.success} after {res.iterations} iterations, "
        f"{res.restarts_used} restarts"
    )
    print("  " + show(fanuc, res))
    print(f"  verified again: |p - p_target| = {np.linalg.norm(app.fk(fanuc, res.q)[:3, 3] - T[:3, 3]):.1e} m")

    # Warm start from a nearby configuration: what jogging and paths do.
    warm = app.ik(fanuc, T, q0=q_true + 0.05)
    assert isinstance(warm, app.IKResult)
    print(f"  warm start: {warm.iterations} iterations, {show(fanuc, warm)}")

    # The distinct solutions of the same pose (shoulder, elbow, wrist flips), nearest to q_current first.
    sols = app.ik_solutions(fanuc, T, q_current=q_true)
    print(f"  {len(sols)} distinct solutions:")
    for s in sols:
        print(f"    {np.round(fanuc.to_file_units(s.q) + 0.0, 2)}")

    # A 4-axis SCARA cannot tilt its tool: its file sets ik_mask [1, 1, 1, 0, 0, 1] (x y z and yaw).
    scara = app.load_robot(ROBOTS / "scara.yaml")
    print(f"{scara.name}: task rows x y z rx ry rz = {scara.task_mask}")
    target = pose_to_matrix([0.40, 0.30, 0.15], np.radians([180, 0, 30]))  # tool pointing down, yawed 30°
    res = app.ik(scara, target)
    assert isinstance(res, app.IKResult)
    print(f"  reach (400, 300, 150) mm, yaw 30°: success={res.success}, {show(scara, res)}")

    # Out of reach: the tool is 199 mm high with J4 at 0 and J4 only moves it down. Pendant says why and how far.
    high = pose_to_matrix([0.40, 0.30, 0.25], np.radians([180, 0, 30]))
    res = app.ik(scara, high, restarts=5)
    assert isinstance(res, app.IKResult)
    print(f"  reach z = 250 mm: success={res.success}: {res.reason}")

    # A batch of targets: (N, 4, 4) -> BatchIKResult, each row as if solved alone.
    rng = np.random.default_rng(1)
    qs = rng.uniform(fanuc.qlim[:, 0], fanuc.qlim[:, 1], size=(200, fanuc.n))
    batch = app.ik(fanuc, app.fk(fanuc, qs))
    assert isinstance(batch, BatchIKResult)
    print(
        f"{fanuc.name}, 200 random reachable targets, cold: {batch.success_rate:.0%} solved "
        f"(worst position error {np.max(batch.position_error):.1e} m)"
    )


if __name__ == "__main__":
    main()
