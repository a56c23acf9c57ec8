"""`pendant fk FILE Q...`: forward kinematics as JSON."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from . import add_robot_options, pick_robot


def add_parser(sub: argparse._SubParsersAction, name: str) -> None:
    p = sub.add_parser(
        name,
        help="print the tool pose for joint values",
        description="Forward kinematics: T = base · A1(q1) … An(qn) · tool. Q in the file's units (e.g. deg, mm). "
        "Prints JSON: T (4×4, metres), xyz (file length unit), rpy (file angle unit; R = Rz·Ry·Rx), quat_wxyz.",
    )
    p.add_argument("file", metavar="FILE", help="robot or scene file")
    p.add_argument("q", nargs="*", type=float, metavar="Q", help="joint values in the file's units (default: home)")
    add_robot_options(p)
    p.add_argument("--frames", action="store_true", help="also print every link frame (base, 1..n, tool)")
    p.set_defaults(run=run)


def pose_json(robot, T: np.ndarray) -> dict:
    """A pose as the CLI prints it: T in metres, xyz in file length units, rpy in file angle units, quaternion."""
    from app.kinematics.transforms import matrix_to_quat, matrix_to_rpy

    return {
        "T": np.round(T, 12).tolist(),
        "xyz": (T[:3, 3] / robot.units.length_scale).round(9).tolist(),
        "rpy": (matrix_to_rpy(T) / robot.units.angle_scale).round(9).tolist(),
        "quat_wxyz": matrix_to_quat(T).round(12).tolist(),
    }


def run(args: argparse.Namespace) -> int:
    from app.kinematics import fk, fk_frames

    try:
        robot, q_file = pick_robot(args.file, args.robot, args.tip)
        if args.q:
            if len(args.q) != robot.n:
                raise ValueError(f"{robot.name} has {robot.n} joints; got {len(args.q)} values")
            q_file = np.array(args.q)
    except (ValueError, OSError) as e:
        print(f"pendant fk: {e}", file=sys.stderr)
        return 1
    q = robot.from_file_units(q_file)
    out = {
        "robot": robot.name,
        "units": {"length": robot.units.length, "angle": robot.units.angle},
        "q": list(map(float, q_file)),
        **pose_json(robot, fk(robot, q)),
    }
    if not robot.within_limits(q):
        out["warning"] = "q is outside the joint limits"
    if args.frames:
        names = ["base", *[j.name for j in robot.joints], "tool"]
        out["frames"] = [{"name": n, **pose_json(robot, F)} for n, F in zip(names, fk_frames(robot, q))]
    json.dump(out, sys.stdout, indent=2)
    print()
    return 0
