"""`pendant check FILE...`: validate robot, scene and URDF files."""

from __future__ import annotations

import argparse
import math
import sys


def add_parser(sub: argparse._SubParsersAction, name: str) -> None:
    p = sub.add_parser(
        name,
        help="validate robot, scene, URDF and program files",
        description="Load and validate each file (robot and scene YAML, URDF, teach programs *.program.yaml, URDF "
        "sidecars *.pendant.yaml); print one line per file. A program for a robot with torque limits (tau_max) is "
        "planned and fails at the first sample past them. Exit code 1 if any file is invalid.",
    )
    p.add_argument("files", nargs="+", metavar="FILE", help="robot (.yaml), scene (.yaml), URDF (.urdf) or xacro files")
    p.set_defaults(run=run)


def _check_companion(path: str) -> str | None:
    """Validate a teach program (*.program.yaml, against its robot file) or a URDF sidecar (*.pendant.yaml, against
    its URDF); the line to print, or None when the file is neither."""
    name = path.lower()
    if name.endswith((".program.yaml", ".program.yml")):
        from app.robotfile.program import load_program

        program, robot = load_program(path)
        line = f"{path}: ok: program {program.name} for {robot.name} ({len(program.moves)} moves)"
        if robot.has_dynamics and program.moves and any(math.isfinite(x) for x in robot.tau_max):
            # the torque check plans the program (hundreds of IK solves); only a finite tau_max can be exceeded
            from app.robotfile.plan import plan
            from app.robotfile.torques import first_overload

            q0 = program.waypoint(program.start).q if program.start else robot.home
            over = first_overload(robot, plan(robot, program, q0))
            if over is not None:
                raise ValueError(f"{path}: torque limit: {over.describe(robot)}")
            line += "; joint torques within tau_max"
        return line
    if name.endswith((".pendant.yaml", ".pendant.yml")):
        from pathlib import Path

        from app.robotfile.urdf import default_tip

        stem = path[: -len(".pendant.yaml")]
        urdf = next((Path(stem + s) for s in (".urdf", ".xacro") if Path(stem + s).is_file()), Path(stem + ".urdf"))
        return f"{path}: ok: URDF sidecar, tool link {default_tip(urdf)}"
    return None


def _mesh_warnings(scene) -> list[ValueError]:
    """The meshes of the scene's URDF robots that cannot be found or read (each a RobotFileError naming file:line)."""
    from app.robotfile.urdf_visuals import urdf_visuals
    from app.robotfile.xacro_in import is_urdf_source

    out: list[ValueError] = []
    for r in scene.robots:
        source = r.robot.source
        if is_urdf_source(source):
            out += urdf_visuals(source).warnings
    return out


def run(args: argparse.Namespace) -> int:
    from app.robotfile import load_scene
    from app.robotfile.errors import RobotFileError
    from app.robotfile.xacro_in import is_urdf_source

    failed = 0
    for path in args.files:
        try:
            line = _check_companion(path)
            if line is not None:
                print(line)
                continue
            scene = load_scene(path)
        except (ValueError, OSError) as e:
            for problem in e.all if isinstance(e, RobotFileError) else (e,):  # every mistake found, in file order
                print(f"{problem}", file=sys.stderr)
            failed += 1
            continue
        robots = ", ".join(f"{r.name} ({r.robot.n} joints)" for r in scene.robots)
        warnings = [*scene.warnings, *_mesh_warnings(scene)]
        noted = f" ({len(warnings)} warning{'s' if len(warnings) > 1 else ''})" if warnings else ""
        print(f"{path}: ok: {robots}{noted}")
        for w in warnings:  # problems the file loads despite: listed, exit code unchanged
            print(f"  warning: {w}")
        for r in scene.robots:
            rows = " ".join(a for a, m in zip(("x", "y", "z", "rx", "ry", "rz"), r.robot.task_mask) if m)
            how = "derived from the Jacobian" if r.robot.task_mask_derived else "the file's ik_mask"
            print(f"  {r.name}: task rows {rows or 'none'} ({how})")
        if is_urdf_source(path):
            from app.robotfile.urdf import default_tip, tip_candidates

            candidates = ", ".join(tip_candidates(path)) or "none (no joint moves)"
            print(f"  tool link: {default_tip(path)}; candidates for --tip: {candidates}")
    return 1 if failed else 0
