"""Torques along a program: the τ columns of the CSV, the first sample past tau_max, and the CLI's reports."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from app.cli import main
from app.kinematics.dynamics import rne
from app.robotfile import load_robot
from app.robotfile.plan import plan, trajectory_csv
from app.robotfile.program import program_from_yaml
from app.robotfile.torques import first_overload

ROBOTS = Path(__file__).parents[2] / "robots"
PROGRAM = """\
program: lift
robot: puma560.yaml
units: {length: m, angle: deg}
start: a
waypoints:
  - {name: a, q: [0, 90, -90, 0, 0, 0]}
  - {name: b, q: [0, 45, -180, 0, 45, 0]}
  - {name: c, q: [0, 0, -90, 0, 0, 0]}
moves:
  - MoveJ: {to: b, duration: 1}
  - MoveJ: {to: c, duration: 1}
"""


def limited(tmp_path: Path, tau2: float) -> Path:
    """puma560.yaml with tau_max on joint 2 only, beside the program."""
    text = (ROBOTS / "puma560.yaml").read_text()
    text = text.replace("G: 107.815,", f"G: 107.815, tau_max: {tau2},")
    (tmp_path / "puma560.yaml").write_text(text)
    (tmp_path / "lift.program.yaml").write_text(PROGRAM)
    return tmp_path


def test_first_overload_is_the_earliest_sample(tmp_path: Path) -> None:
    folder = limited(tmp_path, 40.0)
    robot = load_robot(folder / "puma560.yaml")
    program = program_from_yaml(PROGRAM, robot, "lift.program.yaml", robot_file="puma560.yaml")
    traj = plan(robot, program, program.waypoint("a").q)
    tau = rne(robot, traj.q, traj.qd, traj.qdd)
    over = first_overload(robot, traj)
    assert over is not None and over.joint == 1 and over.joint_name == "q2"
    k = int(np.flatnonzero(np.abs(tau[:, 1]) > 40.0)[0])  # by hand: the first row past the limit
    assert over.time == traj.t[k] and over.value == tau[k, 1] and over.limit == 40.0
    seg = next(s for s in traj.segments if s.i0 <= k <= s.i1)
    assert over.move == seg.index + 1
    assert "joint q2 needs" in over.describe(robot) and "beyond its tau_max 40 N·m" in over.describe(robot)
    # a generous limit is never reached
    (tmp_path / "roomy").mkdir()
    roomy = load_robot(limited(tmp_path / "roomy", 500.0) / "puma560.yaml")
    assert first_overload(roomy, traj) is None


def test_csv_has_torque_columns() -> None:
    robot = load_robot(ROBOTS / "puma560.yaml")
    program = program_from_yaml(PROGRAM, robot, "lift.program.yaml", robot_file="puma560.yaml")
    traj = plan(robot, program, program.waypoint("a").q, steps=20)
    lines = trajectory_csv(robot, traj).splitlines()
    header = lines[0].split(",")
    assert header[-6:] == [f"tau_q{j}_Nm" for j in range(1, 7)]
    values = np.array([[float(v) for v in line.split(",")[-6:]] for line in lines[1:]])
    np.testing.assert_allclose(values, rne(robot, traj.q, traj.qd, traj.qdd), rtol=1e-8, atol=1e-8)
    scara = load_robot(ROBOTS / "scara.yaml")  # no dynamics: no τ columns
    seed = program_from_yaml(
        (ROBOTS / "scara_seed.program.yaml").read_text(), scara, "seed.program.yaml", robot_file="scara.yaml"
    )
    assert "tau_" not in trajectory_csv(scara, plan(scara, seed, seed.waypoint("seed_start").q)).splitlines()[0]


def test_cli_reports(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = limited(tmp_path, 40.0)
    out = tmp_path / "lift.csv"
    assert main(["traj", str(folder / "puma560.yaml"), str(folder / "lift.program.yaml"), "--csv", str(out)]) == 0
    err = capsys.readouterr().err
    assert "torque limit: move " in err and "joint q2 needs" in err
    assert "tau_q2_Nm" in out.read_text().splitlines()[0]
    assert main(["check", str(folder / "lift.program.yaml")]) == 1
    assert "torque limit: move" in capsys.readouterr().err
    shutil.copy(ROBOTS / "puma560.yaml", folder / "puma560.yaml")  # no tau_max: nothing to report
    assert main(["check", str(folder / "lift.program.yaml")]) == 0
    assert "ok: program lift" in capsys.readouterr().out


def test_check_plans_only_where_a_torque_limit_can_be_exceeded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A program is planned (hundreds of IK solves, seconds on a first start) only for the torque check, so never for a
    robot without a finite tau_max: the seed Puma has dynamics and no limits."""
    import app.robotfile.plan as plan_module

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("check planned a program it cannot find past a torque limit")

    monkeypatch.setattr(plan_module, "plan", refuse)
    folder = limited(tmp_path, 40.0)
    shutil.copy(ROBOTS / "puma560.yaml", folder / "puma560.yaml")  # dynamics, no tau_max
    assert main(["check", str(folder / "lift.program.yaml")]) == 0
    assert "ok: program lift" in capsys.readouterr().out
    assert main(["check", str(ROBOTS / "puma560_seed.program.yaml")]) == 0
