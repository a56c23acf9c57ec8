"""`pendant export FILE (--urdf OUT | --matlab OUT | --python OUT)`: a robot as URDF or toolbox code."""

from __future__ import annotations

import argparse
import sys

from . import add_robot_options


def add_parser(sub: argparse._SubParsersAction, name: str) -> None:
    p = sub.add_parser(
        name,
        help="export a robot as URDF, MATLAB (Robotics Toolbox 10) or Python (robotics-toolbox-python) code",
        description="Write the robot of a robot or scene file as URDF, as Robotics Toolbox for MATLAB Link/SerialLink "
        "code, or as a robotics-toolbox-python DHRobot script. Files are written atomically.",
    )
    p.add_argument("file", metavar="FILE", help="robot or scene file")
    fmt = p.add_mutually_exclusive_group(required=True)
    fmt.add_argument("--urdf", metavar="OUT", help="write URDF")
    fmt.add_argument("--matlab", metavar="OUT", help="write MATLAB code (.m)")
    fmt.add_argument("--python", metavar="OUT", help="write Python code (.py)")
    add_robot_options(p)
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from app.robotfile.writer import atomic_write_text

    from . import pick_robot

    try:
        robot, _q = pick_robot(args.file, args.robot, args.tip)
        if args.urdf:
            from app.robotfile.urdf import export_urdf

            out = export_urdf(robot, args.urdf)
        else:
            from app.robotfile.matlab_export import robot_to_matlab, robot_to_python

            text = robot_to_matlab(robot) if args.matlab else robot_to_python(robot)
            out = atomic_write_text(args.matlab or args.python, text)
    except (ValueError, OSError) as e:
        print(f"pendant export: {e}", file=sys.stderr)
        return 1
    print(f"wrote {out}", file=sys.stderr)
    return 0
