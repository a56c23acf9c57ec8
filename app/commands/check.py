"""`pendant check FILE...`: validate robot, scene and URDF files."""

from __future__ import annotations

import argparse
import sys


def add_parser(sub: argparse._SubParsersAction, name: str) -> None:  # type: ignore[type-arg]
    p = sub.add_parser(
        name,
        help="validate robot and scene files",
        description="Load and validate each file; print one line per file. Exit code 1 if any file is invalid.",
    )
    p.add_argument("files", nargs="+", metavar="FILE", help="robot (.yaml), scene (.yaml) or URDF (.urdf) files")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from app.robotfile import load_scene

    failed = 0
    for path in args.files:
        try:
            scene = load_scene(path)
        except (ValueError, OSError) as e:
            print(f"{e}", file=sys.stderr)
            failed += 1
            continue
        robots = ", ".join(f"{r.name} ({r.robot.n} joints)" for r in scene.robots)
        print(f"{path}: ok: {robots}")
        if str(path).lower().endswith(".urdf"):
            from app.robotfile.urdf import default_tip, tip_candidates

            print(f"  tool link: {default_tip(path)}; candidates for --tip: {', '.join(tip_candidates(path))}")
    return 1 if failed else 0
