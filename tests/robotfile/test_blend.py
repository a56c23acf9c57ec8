"""MoveC arcs and blended corners in Pendant's plan: points on the circle through the three positions, a blended corner
stays within its radius and never stops, the file format's new keys, and `pendant traj` on such a program."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest

from app.cli import main
from app.kinematics import circle_through, fk
from app.robotfile import RobotFileError, load_robot
from app.robotfile.plan import PlanError, plan
from app.robotfile.program import Move, program_from_yaml, program_to_yaml

ROBOTS = Path(__file__).resolve().parents[2] / "robots"

# A Puma 560 program in a comfortable part of its workspace: the arm reaches forward, wrist bent (q5 = 45°) away
# from the wrist singularity; a, b, c are 90°-ish corners of the tool path.
PUMA = """
program: corners
robot: puma560.yaml
units: {length: mm, angle: deg}
start: a
waypoints:
  - {name: a, q: [0, 30, -150, 0, 45, 0]}
  - {name: b, q: [20, 40, -160, 0, 40, 10]}
  - {name: c, q: [35, 25, -145, 10, 50, 0]}
  - {name: d, q: [10, 20, -140, 0, 55, 0]}
moves:
  - MoveL: {to: b, duration: 2, blend: 30}
  - MoveL: {to: c, duration: 2, blend: 20}
  - MoveJ: {to: d, duration: 1.5, blend: 25}
  - MoveC: {via: a, to: b, duration: 3}
"""


@pytest.fixture(scope="module")
def puma():
    return load_robot(ROBOTS / "puma560.yaml")


@pytest.fixture(scope="module")
def corners(puma):
    program = program_from_yaml(PUMA, puma, "corners.program.yaml")
    return program, plan(puma, program, program.waypoint("a").q)


def test_circle_through_a_hand_worked_triangle() -> None:
    # (1, 0, 0), (0, 1, 0), (-1, 0, 0): the unit circle about the origin in the xy plane, counter-clockwise about +z;
    # the via point is a quarter of the way round a half turn, so at half the sweep.
    c = circle_through([1, 0, 0], [0, 1, 0], [-1, 0, 0])
    assert np.allclose(c.centre, 0, atol=1e-15) and c.radius == pytest.approx(1.0)
    assert np.allclose(c.normal, [0, 0, 1]) and c.sweep == pytest.approx(math.pi) and c.via_fraction == 0.5
    # through (0, -1, 0) instead the arc runs the other way round: clockwise about +z is counter-clockwise about -z
    c = circle_through([1, 0, 0], [0, -1, 0], [-1, 0, 0])
    assert np.allclose(c.normal, [0, 0, -1]) and c.sweep == pytest.approx(math.pi)
    # three quarters of a circle: (1, 0, 0) -> (-1, 0, 0) -> (0, -1, 0), counter-clockwise, sweep 270°
    c = circle_through([1, 0, 0], [-1, 0, 0], [0, -1, 0])
    assert c.sweep == pytest.approx(1.5 * math.pi) and c.via_fraction == pytest.approx(2 / 3)
    with pytest.raises(ValueError, match="one line"):
        circle_through([0, 0, 0], [1, 1, 1], [2, 2, 2])


def test_movec_samples_lie_on_the_circle_through_the_three_positions(puma, corners) -> None:
    program, traj = corners
    seg = traj.segments[3]
    P = fk(puma, traj.q[seg.i0 : seg.i1 + 1])[:, :3, 3]
    p0, pv, p1 = (fk(puma, program.waypoint(n).q)[:3, 3] for n in ("d", "a", "b"))
    # the circle from the three positions by the perpendicular-bisector construction, independent of circle_through:
    # the centre x solves n · x = n · p0, 2 (pv − p0) · x = |pv|² − |p0|², 2 (p1 − p0) · x = |p1|² − |p0|²
    n = np.cross(pv - p0, p1 - p0)
    A = np.array([n, 2 * (pv - p0), 2 * (p1 - p0)])
    b = np.array([n @ p0, pv @ pv - p0 @ p0, p1 @ p1 - p0 @ p0])
    centre = np.linalg.solve(A, b)
    radius = np.linalg.norm(p0 - centre)
    after = P[traj.t[seg.i0 : seg.i1 + 1] >= traj.segments[2].t1 - 1e-9]  # past the blend from the MoveJ
    assert np.abs(np.linalg.norm(after - centre, axis=1) - radius).max() < 1e-6
    assert np.abs((after - centre) @ (n / np.linalg.norm(n))).max() < 1e-6  # in the circle's plane
    assert np.linalg.norm(P[-1] - p1) < 1e-9  # it ends at the target
    # and it passes through the via position (the closest sample is within one sample's travel)
    step = np.linalg.norm(np.diff(after, axis=0), axis=1).max()
    assert np.linalg.norm(after - pv, axis=1).min() < step


def test_blended_corners_stay_within_their_radius_and_never_stop(puma, corners) -> None:
    program, traj = corners
    P = fk(puma, traj.q)[:, :3, 3]
    speed = np.linalg.norm(np.gradient(P, traj.t, axis=0), axis=1)
    for A, B in zip(traj.segments[:3], traj.segments[1:], strict=True):
        move = program.moves[A.index]
        assert B.t0 < A.t1  # the next move starts before this one ends: the two overlap
        window = (traj.t >= B.t0 - 1e-9) & (traj.t <= A.t1 + 1e-9)
        corner = fk(puma, program.waypoint(A.to).q)[:3, 3]
        dist = np.linalg.norm(P[window] - corner, axis=1)
        assert dist.max() <= move.blend + 1e-9  # within the radius
        assert dist.min() > 1e-4  # the corner is cut: the tool does not pass through it
        assert speed[window].min() > 0.01 * speed.max()  # no stop
    # outside the windows the moves run as taught: MoveL samples lie on the line from a to b
    a, b = (fk(puma, program.waypoint(n).q)[:3, 3] for n in ("a", "b"))
    s0, s1 = traj.segments[0], traj.segments[1]
    line = P[(traj.t >= s0.t0) & (traj.t <= s1.t0)]
    u = (b - a) / np.linalg.norm(b - a)
    off = (line - a) - np.outer((line - a) @ u, u)
    assert np.abs(off).max() < 1e-6
    # a blended program is shorter than the same program stopping at every corner
    stopping = program_from_yaml(
        PUMA.replace(", blend: 30", "").replace(", blend: 20", "").replace(", blend: 25", ""), puma, "x.program.yaml"
    )
    assert plan(puma, stopping, stopping.waypoint("a").q).duration > traj.duration + 0.3
    assert np.all(np.diff(traj.t) > 0)


def test_plan_keeps_its_output_shape(puma, corners) -> None:
    _program, traj = corners
    M = traj.t.shape[0]
    assert traj.q.shape == traj.qd.shape == traj.qdd.shape == (M, puma.n)
    assert [s.index for s in traj.segments] == [0, 1, 2, 3]
    assert traj.segments[0].i0 == 0 and traj.segments[-1].i1 == M - 1
    assert np.all(np.isfinite(traj.qd)) and np.all(np.isfinite(traj.qdd))
    assert np.abs(traj.qd[-1]).max() == 0.0  # it ends at rest


def test_file_format_round_trips_movec_and_blend(puma, corners) -> None:
    program, _ = corners
    text = program_to_yaml(program, puma)
    assert "MoveC: {via: a, to: b" in text and "blend: 30}" in text  # in the program's unit, mm
    again = program_from_yaml(text, puma, "again.program.yaml")
    assert again.moves == program.moves


@pytest.mark.parametrize(
    ("move", "message"),
    [
        ("- MoveC: {to: b, duration: 2}", "via"),
        ("- MoveC: {via: b, to: b, duration: 2}", "must differ"),
        ("- MoveL: {to: b, duration: 2, blend: 10, dwell: 1}", "not both"),
        ("- MoveL: {to: b, duration: 2, blend: -1}", "blend radius"),
        ("- MoveJ: {to: b, duration: 2, blend: 'x'}", "blend"),
        ("- MoveC: {via: q, to: b, duration: 2}", "no waypoint named 'q'"),
    ],
)
def test_bad_moves_name_the_line(puma, move: str, message: str) -> None:
    text = PUMA.split("moves:")[0] + "moves:\n  " + move + "\n"
    with pytest.raises(RobotFileError, match=message) as info:
        program_from_yaml(text, puma, "bad.program.yaml")
    assert "bad.program.yaml:" in str(info.value)


def test_move_checks_its_fields() -> None:
    with pytest.raises(ValueError, match="via"):
        Move("MoveC", "b", duration=1.0)
    with pytest.raises(ValueError, match="via"):
        Move("MoveL", "b", duration=1.0, via="a")
    with pytest.raises(ValueError, match="not both"):
        Move("MoveL", "b", duration=1.0, blend=0.01, dwell=1.0)


def test_movec_through_a_point_on_the_line_is_a_plan_error(puma) -> None:
    text = """
program: flat
robot: puma560.yaml
units: {length: mm, angle: deg}
start: a
waypoints:
  - {name: a, q: [0, 30, -150, 0, 45, 0]}
moves:
  - MoveC: {via: a, to: a, duration: 2}
"""
    with pytest.raises(RobotFileError, match="must differ"):
        program_from_yaml(text, puma, "flat.program.yaml")
    program = program_from_yaml(
        text.replace("via: a, to: a", "via: a, to: b").replace(
            "  - {name: a, q: [0, 30, -150, 0, 45, 0]}",
            "  - {name: a, q: [0, 30, -150, 0, 45, 0]}\n  - {name: b, q: [0, 30, -150, 0, 45, 10]}",
        ),
        puma,
        "flat.program.yaml",
    )
    # a and b differ only in q6: the same tool position, so start, via and target coincide: no circle
    with pytest.raises(PlanError, match="one line"):
        plan(puma, program, program.waypoint("a").q)


def test_traj_command_writes_the_blended_program(tmp_path, puma, corners) -> None:
    (tmp_path / "puma560.yaml").write_text((ROBOTS / "puma560.yaml").read_text())
    prog = tmp_path / "corners.program.yaml"
    prog.write_text(PUMA)
    out = tmp_path / "c.csv"
    assert main(["traj", str(tmp_path / "puma560.yaml"), str(prog), "--csv", str(out)]) == 0
    rows = list(csv.reader(out.read_text().splitlines()))
    _program, traj = corners
    assert len(rows) == traj.t.shape[0] + 1
    assert float(rows[-1][0]) == pytest.approx(traj.duration)
    xyz = np.array([[float(v) for v in r[19:22]] for r in rows[1:]])  # x y z columns, in the robot file's metres
    assert np.allclose(xyz, fk(puma, traj.q)[:, :3, 3], atol=1e-8)


def test_blended_plan_solves_an_unblended_move_once_and_the_same(monkeypatch) -> None:
    # The seed Puma program (robots/puma560_seed.program.yaml): its MoveC (move 5) blends with neither neighbour, so
    # the blended pass samples it at the times and from the start the unblended pass did and reuses that IK path.
    # The plan must be bit for bit the one that solves it again.
    from app.robotfile import blend
    from app.robotfile.program import load_program

    program, robot = load_program(ROBOTS / "puma560_seed.program.yaml")
    q0 = program.waypoint("qn").q
    solved: list[int] = []  # the moves the blended pass solves by IK
    real = blend.solve_path

    def counting(robot, program, motion, *rest):
        solved.append(motion.index)
        return real(robot, program, motion, *rest)

    monkeypatch.setattr(blend, "solve_path", counting)
    reused = plan(robot, program, q0)
    assert program.moves[4].kind == "MoveC" and 4 not in solved and solved
    solved.clear()
    monkeypatch.setattr(blend.SolvedPath, "matches", lambda self, t, q0: False)
    again = plan(robot, program, q0)
    assert 4 in solved
    for name in ("t", "q", "qd", "qdd"):
        assert getattr(reused, name).tobytes() == getattr(again, name).tobytes()
    assert reused.segments == again.segments and reused.markers == again.markers
