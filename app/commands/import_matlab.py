"""`pendant import-matlab SCRIPT.m [-o robot.yaml]`: a Robotics Toolbox for MATLAB script -> Pendant robot file(s)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def add_parser(sub: argparse._SubParsersAction, name: str) -> None:
    p = sub.add_parser(
        name,
        help="read a MATLAB Robotics Toolbox script (Link/SerialLink) into a robot file",
        description="Read the robot definitions of a Robotics Toolbox for MATLAB script (never running it) and print "
        "the robot file YAML, or write it with -o. A script with several robots becomes a scene file plus one robot "
        "file per robot (OUT_<robot>.yaml beside OUT). Statements that are not imported are listed on stderr.",
    )
    p.add_argument("script", metavar="SCRIPT", help="the MATLAB script (.m)")
    p.add_argument("-o", "--output", metavar="OUT", help="write the robot (or scene) file here, atomically")
    p.add_argument("-q", "--quiet", action="store_true", help="do not list the skipped statements")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from app.robotfile.matlab import import_matlab_file
    from app.robotfile.writer import atomic_write_text

    try:
        result = import_matlab_file(args.script)
    except (ValueError, OSError) as e:
        print(f"pendant import-matlab: {e}", file=sys.stderr)
        return 1
    if not args.quiet:
        for s in result.skipped:
            print(f"{result.source}:{s.line}: skipped: {_clip(s.text)}  ({s.reason})", file=sys.stderr)
    for w in result.warnings:
        print(f"warning: {w}", file=sys.stderr)
    main = Path(args.output).name if args.output else Path(args.script).with_suffix(".yaml").name
    files = result.files(main)
    if not args.output:
        if len(files) == 1:
            sys.stdout.write(files[0][1])
        else:
            for fname, text in files:
                sys.stdout.write(f"# ---- file: {fname}\n{text}")
        return 0
    folder = Path(args.output).parent
    try:
        for fname, text in files:
            atomic_write_text(folder / fname, text)
            print(f"wrote {folder / fname}", file=sys.stderr)
    except OSError as e:
        print(f"pendant import-matlab: {e}", file=sys.stderr)
        return 1
    return 0


def _clip(text: str, n: int = 80) -> str:
    return text if len(text) <= n else text[: n - 1] + "…"
