"""`pendant ik FILE --xyz X Y Z [--rpy R P Y] [--q0 ...]`: inverse kinematics as JSON."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import add_robot_options, pick_robot
from .fk import pose_json


def add_parser(sub: argparse._SubParsersAction, name: str) -> None:
    p = sub.add_parser(
        name,
        help="solve joint values for a tool pose",
        description="Inverse kinematics (Levenberg-Marquardt with restarts; success only when the verified residual "
        "is within --tol and every joint within its limits). xyz in the file's length unit, rpy in its angle unit "
        "(R = Rz(yaw)·Ry(pitch)·Rx(roll)). Without --rpy only the position is solved. Prints JSON; exit code 1 on "
        "failure, with the nearest configuration found and the reason.",
    )
    p.add_argument("file", metavar="FILE", help="robot or scene file")
    p.add_argument("--xyz", nargs=3, type=float, required=True, metavar=("X", "Y", "Z"))
    p.add_argument("--rpy", nargs=3, type=float, metavar=("R", "P", "Y"))
    p.add_argument("--q0", nargs="+", type=float, help="start configuration in file units (default: a cold start)")
    add_robot_options(p)
    p.add_argument("--tol", type=float, default=1e-9, help="tolerance on position [m] and rotation [rad]")
    p.add_argument("--all", action="store_true", help="list the distinct solutions found (elbow, wrist flips)")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from app.kinematics import fk
    from app.kinematics.ik import IKResult, ik, ik_solutions
    from app.kinematics.transforms import pose_to_matrix

    try:
        robot, _ = pick_robot(args.file, args.robot, args.tip)
        q0 = None
        if args.q0 is not None:
            if len(args.q0) != robot.n:
                raise ValueError(f"--q0 needs {robot.n} values for {robot.name}, got {len(args.q0)}")
            q0 = robot.from_file_units(args.q0)
    except (ValueError, OSError) as e:
        print(f"pendant ik: {e}", file=sys.stderr)
        return 1
    L, A = robot.units.length_scale, robot.units.angle_scale
    xyz = np.array(args.xyz) * L
    if args.rpy is None:
        mask = robot.task_mask * np.array([1, 1, 1, 0, 0, 0])
        T = pose_to_matrix(xyz, np.zeros(3))
    else:
        mask = robot.task_mask
        T = pose_to_matrix(xyz, np.array(args.rpy) * A)
    res = ik(robot, T, q0=q0, mask=mask, tol=args.tol)
    assert isinstance(res, IKResult)  # one target, one result
    out: dict = {
        "robot": robot.name,
        "success": res.success,
        "q": robot.to_file_units(res.q).round(9).tolist(),
        "units": {"length": robot.units.length, "angle": robot.units.angle},
        "mask": mask.tolist(),
        "position_error_m": res.position_error,
        "rotation_error_rad": res.rotation_error,
        "iterations": res.iterations,
        "restarts": res.restarts_used,
        "reached": pose_json(robot, fk(robot, res.q)),
    }
    if not res.success:
        out["reason"] = res.reason
    if args.all:
        sols = ik_solutions(robot, T, q_current=q0, mask=mask, tol=args.tol)
        out["solutions"] = [robot.to_file_units(s.q).round(9).tolist() for s in sols]
    json.dump(out, sys.stdout, indent=2)
    print()
    return 0 if res.success else 1
