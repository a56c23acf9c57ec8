"""Scene files: the walker scene against the seed (DESIGN.md section 2), the scene keys, and their errors."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest

from app import fk, load_robot, load_scene
from app.kinematics.transforms import homogeneous, rotz, transl
from app.robotfile import RobotFileError, Scene

ROBOTS = Path(__file__).parents[2] / "robots"
DEG = math.pi / 180


def test_walker_scene() -> None:
    scene = load_scene(ROBOTS / "walker.yaml")
    assert scene.name == "Walker" and scene.source == str(ROBOTS / "walker.yaml")
    assert [r.name for r in scene.robots] == ["leg1", "leg2"]
    np.testing.assert_array_equal(scene.up, [0, 0, -1])  # the seed's view has z pointing down

    # Bases per the seed: transl(0, 0, -0.05)*trotz(pi/2) and transl(0, -0.2, -0.05)*trotz(pi/2); they replace
    # the leg file's own (identity) base, and the leg model is otherwise the file's.
    leg = load_robot(ROBOTS / "walker_leg.yaml")
    bases = {"leg1": transl(0, 0, -0.05), "leg2": transl(0, -0.2, -0.05)}
    for r in scene.robots:
        np.testing.assert_allclose(r.robot.base, bases[r.name] @ homogeneous(rotz(math.pi / 2)), atol=1e-15)
        assert r.robot.name == r.name
        np.testing.assert_array_equal(r.robot.tool, leg.tool)
        q = np.random.default_rng(1).uniform(-1, 1, (20, 3))
        np.testing.assert_allclose(fk(r.robot, q), r.robot.base @ np.linalg.inv(leg.base) @ fk(leg, q), atol=1e-12)
    # Start poses [0 pi/3 -pi/2.5] and [0 pi/1.8 -pi/2.5].
    np.testing.assert_allclose(scene.robot("leg1").q, [0, math.pi / 3, -math.pi / 2.5], atol=1e-15)
    np.testing.assert_allclose(scene.robot("leg2").q, [0, math.pi / 1.8, -math.pi / 2.5], atol=1e-15)

    # plotcube([0.1 0.2 -0.12], [-0.05 -0.2 0], 1, [1 1 0]): x in [-0.05, 0.05], y in [-0.2, 0], z in [-0.12, 0].
    (body,) = scene.bodies
    assert body.name == "body" and body.color == (1.0, 1.0, 0.0) and body.opacity == 1.0
    np.testing.assert_allclose(body.size, [0.1, 0.2, 0.12])
    np.testing.assert_allclose(body.T, transl(0.0, -0.1, -0.06), atol=1e-15)

    # The gait: for i = 0.01:0.02:0.4, leg1 [0, pi/3 + i, -pi/2.5 - i], leg2 [0, pi/1.8 - i, -pi/2.5 + i].
    (gait,) = scene.motions
    assert gait.name == "gait" and gait.loop == "pingpong" and gait.robots == ("leg1", "leg2")
    i = np.arange(0.01, 0.4, 0.02)
    assert len(i) == 20 and i[-1] == pytest.approx(0.39)
    seed1 = np.stack([np.zeros_like(i), math.pi / 3 + i, -math.pi / 2.5 - i], axis=1)
    seed2 = np.stack([np.zeros_like(i), math.pi / 1.8 - i, -math.pi / 2.5 + i], axis=1)
    np.testing.assert_allclose(gait.q["leg1"], seed1, atol=1e-12)
    np.testing.assert_allclose(gait.q["leg2"], seed2, atol=1e-12)
    np.testing.assert_allclose(gait.times, np.arange(20) * 0.1, atol=1e-12)
    assert gait.duration == pytest.approx(1.9)
    with pytest.raises(TypeError):
        gait.q["leg1"] = gait.q["leg2"]  # type: ignore[index]
    assert not gait.q["leg1"].flags.writeable


def test_plain_robot_is_a_scene_of_one() -> None:
    scene = load_scene(ROBOTS / "scara.yaml")
    assert isinstance(scene, Scene)
    (r,) = scene.robots
    assert r.name == "SCARA" and scene.bodies == () and scene.motions == ()
    np.testing.assert_array_equal(scene.up, [0, 0, 1])
    np.testing.assert_array_equal(r.q, r.robot.home)


def _scene(tmp_path: Path, text: str, name: str = "scene.yaml") -> Path:
    (tmp_path / "arm.yaml").write_text(
        textwrap.dedent(
            """
            name: arm
            units: {length: mm, angle: deg}
            joints:
              - {type: revolute, a: 100, qlim: [-90, 90]}
              - {type: prismatic, qlim: [0, 50]}
            """
        )
    )
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).lstrip("\n"))
    return p


def test_scene_keys(tmp_path: Path) -> None:
    p = _scene(
        tmp_path,
        """
        name: cell
        units: {length: mm, angle: deg}
        robots:
          - {file: arm.yaml, name: a, base: {xyz: [1000, 0, 0]}, q: [45, 0.01 m], color: red}
          - {file: ./arm.yaml, name: b}
        bodies:
          - {box: {size: [100, 200, 300], pose: {xyz: [0, 0, 150], rpy: [0, 0, 90]}}, opacity: 0.5, color: "#ff8000"}
          - {name: plate, box: {corner: [0, 0, 0], edges: [10, -10, 10], pose: [{tz: 5}]}}
        motions:
          - name: wave
            loop: loop
            dt: 0.5 s
            keyframes:
              - {a: [0, 0]}
              - {t: 2, b: [10, 10]}
              - {a: [-90, 50]}
          - name: scan
            sweep: {var: s, from: 0, to: 1, count: 5}
            pose:
              a: [90 * s, 50 * s]
        """,
    )
    scene = load_scene(p)
    a, b = scene.robots
    np.testing.assert_allclose(a.robot.base, transl(1.0, 0, 0))
    np.testing.assert_allclose(a.q, [45 * DEG, 0.01])
    assert a.robot.color == (1.0, 0.0, 0.0) and b.robot.color is None
    np.testing.assert_array_equal(b.q, [0, 0])
    box, plate = scene.bodies
    assert box.name == "body1" and box.opacity == 0.5 and box.color == (1.0, 128 / 255, 0.0)
    np.testing.assert_allclose(box.size, [0.1, 0.2, 0.3])
    np.testing.assert_allclose(box.T, transl(0, 0, 0.15) @ homogeneous(rotz(math.pi / 2)), atol=1e-15)
    np.testing.assert_allclose(plate.T, transl(0.005, -0.005, 0.01), atol=1e-15)
    np.testing.assert_allclose(plate.size, [0.01, 0.01, 0.01])
    wave, scan = scene.motions
    assert wave.loop == "loop" and set(wave.robots) == {"a", "b"}
    np.testing.assert_allclose(wave.times, [0, 2, 2.5])  # no t: the previous time + dt
    # A robot a keyframe leaves out holds its last value (at first, its start q).
    np.testing.assert_allclose(wave.q["a"], np.array([[0, 0], [0, 0], [-90 * DEG, 0.05]]))
    np.testing.assert_allclose(wave.q["b"], np.array([[0, 0], [10 * DEG, 0.01], [10 * DEG, 0.01]]))
    assert scan.loop == "none" and scan.robots == ("a",)
    np.testing.assert_allclose(scan.q["a"][:, 0], np.linspace(0, 90, 5) * DEG)
    np.testing.assert_allclose(scan.times, [0, 0.1, 0.2, 0.3, 0.4])


def test_sweep_variable_in_the_expression_unit(tmp_path: Path) -> None:
    # "pi/3 + i rad" reads i in radians, "60 + i" in the file's degrees: the same angles.
    p = _scene(
        tmp_path,
        """
        robots: [{file: arm.yaml}]
        motions:
          - name: m1
            sweep: {var: i, from: 0.1 rad, to: 0.3 rad, step: 0.1 rad}
            pose: {arm: [pi/6 + i rad, 0]}
          - name: m2
            sweep: {var: i, from: 0.1 rad, to: 0.3 rad, step: 0.1 rad}
            pose: {arm: [30 + i, 0]}
        """,
    )
    m1, m2 = load_scene(p).motions
    np.testing.assert_allclose(m1.q["arm"][:, 0], math.pi / 6 + np.array([0.1, 0.2, 0.3]), atol=1e-14)
    np.testing.assert_allclose(m2.q["arm"], m1.q["arm"], atol=1e-14)


HEAD = "robots: [{file: arm.yaml}]\nmotions:\n  - "  # a scene with one robot; a test appends its motion
SCENE_ERRORS = [
    ("escape with ..", "robots: [{file: ../arm.yaml}]\n", "path_escape", 1, "robots[0].file"),
    ("absolute path", "robots: [{file: /etc/arm.yaml}]\n", "path_escape", 1, "robots[0].file"),
    ("no robots", "robots: []\n", "empty_list", 1, "robots"),
    ("missing file key", "robots: [{name: x}]\n", "missing_key", 1, "robots[0]"),
    ("unknown robot key", "robots: [{file: arm.yaml, bse: {xyz: [0, 0, 1]}}]\n", "unknown_key", 1, "robots[0].bse"),
    (
        "duplicate robot names",
        "robots:\n  - {file: arm.yaml}\n  - {file: arm.yaml}\n",
        "duplicate_name",
        3,
        "robots[1].name",
    ),
    ("q outside limits", "robots: [{file: arm.yaml, q: [0, 60]}]\n", "outside_qlim", 1, "robots[0].q[1]"),
    ("q wrong length", "robots: [{file: arm.yaml, q: [0]}]\n", "wrong_length", 1, "robots[0].q"),
    ("bad up", "up: [0, 1, 1]\nrobots: [{file: arm.yaml}]\n", "bad_up", 1, "up"),
    (
        "box form",
        "robots: [{file: arm.yaml}]\nbodies: [{box: {size: [1, 1, 1], corner: [0, 0, 0]}}]\n",
        "box_form",
        2,
        "bodies[0].box",
    ),
    (
        "box size",
        "robots: [{file: arm.yaml}]\nbodies: [{box: {size: [1, -1, 1]}}]\n",
        "not_positive",
        2,
        "bodies[0].box.size[1]",
    ),
    (
        "zero edge",
        "robots: [{file: arm.yaml}]\nbodies: [{box: {corner: [0, 0, 0], edges: [1, 0, 1]}}]\n",
        "zero_edge",
        2,
        "bodies[0].box.edges[1]",
    ),
    (
        "opacity",
        "robots: [{file: arm.yaml}]\nbodies: [{box: {size: [1, 1, 1]}, opacity: 2}]\n",
        "out_of_range",
        2,
        "bodies[0].opacity",
    ),
    (
        "motion without frames",
        HEAD + "{name: m}\n",
        "motion_form",
        3,
        "motions[0]",
    ),
    (
        "motion with both forms",
        HEAD + "{name: m, keyframes: [], sweep: {}}\n",
        "motion_form",
        3,
        "motions[0]",
    ),
    (
        "unknown robot in a keyframe",
        HEAD + "name: m\n    keyframes:\n      - {arn: [0, 0]}\n",
        "unknown_robot",
        5,
        "motions[0].keyframes[0].arn",
    ),
    (
        "keyframe times not increasing",
        HEAD + "name: m\n    keyframes:\n      - {t: 1, arm: [0, 0]}\n      - {t: 1, arm: [1, 0]}\n",
        "times_order",
        6,
        "motions[0].keyframes[1].t",
    ),
    (
        "keyframe outside limits",
        HEAD + "name: m\n    keyframes:\n      - {arm: [100, 0]}\n",
        "outside_qlim",
        5,
        "motions[0].keyframes[0].arm[0]",
    ),
    (
        "motion moving nothing",
        HEAD + "name: m\n    keyframes:\n      - {t: 0}\n",
        "motion_no_robot",
        3,
        "motions[0]",
    ),
    (
        "sweep form",
        HEAD + "{name: m, sweep: {var: i, from: 0, to: 1}, pose: {arm: [i, 0]}}\n",
        "sweep_form",
        3,
        "motions[0].sweep",
    ),
    (
        "sweep going the wrong way",
        HEAD + "{name: m, sweep: {var: i, from: 0, to: 1, step: -1}, pose: {arm: [i, 0]}}\n",
        "sweep_empty",
        3,
        "motions[0].sweep.step",
    ),
    (
        "sweep too long",
        HEAD + "{name: m, sweep: {var: i, from: 0, to: 1, step: 1e-9}, pose: {arm: [i, 0]}}\n",
        "sweep_too_long",
        3,
        "motions[0].sweep.step",
    ),
    (
        "sweep variable of the wrong kind",
        HEAD + "{name: m, sweep: {var: i, from: 0 rad, to: 1 rad, step: 0.5 rad}, pose: {arm: [0, i]}}\n",
        "variable_kind",
        3,
        "motions[0].pose.arm[1]",
    ),
    (
        "unknown name in a pose",
        HEAD + "{name: m, sweep: {var: i, from: 0, to: 1, count: 2}, pose: {arm: [j, 0]}}\n",
        "unknown_variable",
        3,
        "motions[0].pose.arm[0]",
    ),
    (
        "bad loop",
        HEAD + "{name: m, loop: pingpog, keyframes: [{arm: [0, 0]}]}\n",
        "bad_choice",
        3,
        "motions[0].loop",
    ),
    ("unknown scene key", "robots: [{file: arm.yaml}]\nbody: []\n", "unknown_key", 2, "body"),
]


@pytest.mark.parametrize(
    ("text", "code", "line", "path"), [c[1:] for c in SCENE_ERRORS], ids=[c[0] for c in SCENE_ERRORS]
)
def test_scene_error(tmp_path: Path, text: str, code: str, line: int, path: str) -> None:
    p = _scene(tmp_path, text)
    with pytest.raises(RobotFileError) as exc:
        load_scene(p)
    e = exc.value
    assert (e.code, e.line, e.path) == (code, line, path), str(e)
    assert str(e).startswith(f"{p}:{line}: {path}: "), str(e)


def test_unknown_robot_suggests(tmp_path: Path) -> None:
    p = _scene(tmp_path, HEAD + "{name: m, keyframes: [{arn: [0, 0]}]}\n")
    with pytest.raises(RobotFileError, match="did you mean 'arm'"):
        load_scene(p)


def test_escape_message_and_subfolders(tmp_path: Path) -> None:
    (tmp_path / "cells").mkdir()
    p = _scene(tmp_path, "robots: [{file: ../arm.yaml}]\n", name="cells/cell.yaml")
    with pytest.raises(RobotFileError, match=r"robot file '\.\./arm\.yaml' is outside the scene's folder"):
        load_scene(p)
    (tmp_path / "cells" / "robots").mkdir()
    (tmp_path / "cells" / "robots" / "arm.yaml").write_text((tmp_path / "arm.yaml").read_text())
    p.write_text("robots: [{file: robots/arm.yaml}, {file: robots/../robots/arm.yaml, name: two}]\n")
    assert len(load_scene(p).robots) == 2


def test_errors_in_a_robot_file_name_that_file(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("joints:\n  - {type: revolute, thta: 0}\n")
    p = _scene(tmp_path, "robots: [{file: bad.yaml}]\n")
    with pytest.raises(RobotFileError) as exc:
        load_scene(p)
    assert exc.value.file == str(tmp_path / "bad.yaml") and exc.value.line == 2
    assert "did you mean 'theta'?" in str(exc.value)


def test_missing_robot_file(tmp_path: Path) -> None:
    p = _scene(tmp_path, "robots: [{file: nothere.yaml}]\n")
    with pytest.raises(RobotFileError) as exc:
        load_scene(p)
    assert exc.value.code == "file_not_found" and exc.value.file == str(tmp_path / "nothere.yaml")


def test_seed_scara_animation_as_a_sweep(tmp_path: Path) -> None:
    """The docs' example: the seed GIF's joint(:, k) = linspace(...) over 100 steps."""
    (tmp_path / "scara.yaml").write_text((ROBOTS / "scara.yaml").read_text())
    p = tmp_path / "gif.yaml"
    p.write_text(
        textwrap.dedent(
            """
            units: {length: mm, angle: deg}
            robots:
              - {file: scara.yaml, name: scara}
            motions:
              - name: seed_gif
                sweep: {var: s, from: 0, to: 1, count: 100}
                pose:
                  scara: [30 + 60*s, 45*s, 60 + 30*s, 160*s]
            """
        )
    )
    (m,) = load_scene(p).motions
    seed = np.stack(
        [
            np.linspace(math.pi / 6, math.pi / 2, 100),
            np.linspace(0, math.pi / 4, 100),
            np.linspace(math.pi / 3, math.pi / 2, 100),
            np.linspace(0, 0.160, 100),
        ],
        axis=1,
    )
    np.testing.assert_allclose(m.q["scara"], seed, atol=1e-12)
