"""Every robot-file error: its stable code, the file:line and key path in the message, and the hint."""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import pytest

from app.robotfile import HINTS, TEMPLATES, RobotFileError, load_robot, robot_from_yaml

# (id, file text, code, line, key path, a phrase the message must contain)
CASES = [
    (
        "unknown key with suggestion",
        """
        name: T
        joints:
          - {type: revolute, a: 1}
        hom: [0]
        """,
        "unknown_key",
        4,
        "hom",
        "did you mean 'home'?",
    ),
    (
        "unknown joint key",
        """
        joints:
          - {type: revolute, a: 1, qlimit: [0, 1]}
        """,
        "unknown_key",
        2,
        "joints[0].qlimit",
        "did you mean 'qlim'?",
    ),
    ("missing joints", "name: T\n", "missing_key", 1, "", "'joints'"),
    (
        "missing joint type",
        """
        joints:
          - {a: 1}
        """,
        "missing_key",
        2,
        "joints[0]",
        "'type'",
    ),
    ("empty joints", "joints: []\n", "empty_list", 1, "joints", "joint"),
    ("joints not a list", "joints: 3\n", "wrong_type", 1, "joints", "a list of joints"),
    ("top level not a mapping", "- 1\n- 2\n", "wrong_type", 1, "", "robot file"),
    (
        "wrong type: text for a length",
        """
        joints:
          - {type: revolute, a: [1, 2]}
        """,
        "wrong_type",
        2,
        "joints[0].a",
        "a number",
    ),
    (
        "wrong type: boolean for a number",
        """
        joints:
          - {type: revolute, a: true}
        """,
        "wrong_type",
        2,
        "joints[0].a",
        "boolean",
    ),
    (
        "wrong type: name",
        """
        name: [a]
        joints:
          - {type: revolute}
        """,
        "wrong_type",
        1,
        "name",
        "text",
    ),
    (
        "YAML .nan",
        """
        joints:
          - {type: revolute, a: .nan}
        """,
        "not_finite",
        2,
        "joints[0].a",
        "finite",
    ),
    (
        "YAML .inf",
        """
        joints:
          - {type: revolute, d: -.inf}
        """,
        "not_finite",
        2,
        "joints[0].d",
        "finite",
    ),
    (
        "nan as text",
        """
        joints:
          - {type: revolute, a: nan}
        """,
        "not_finite",
        2,
        "joints[0].a",
        "finite",
    ),
    (
        "overflow to inf",
        """
        joints:
          - {type: revolute, a: 1e999}
        """,
        "not_finite",
        2,
        "joints[0].a",
        "finite",
    ),
    (
        "theta on a revolute joint",
        """
        joints:
          - {type: revolute, a: 1}
          - {type: revolute, theta: 30, a: 1}
        """,
        "revolute_theta",
        3,
        "joints[1].theta",
        "theta is the joint variable of revolute joint 2; put a constant angle in offset",
    ),
    (
        "d on a prismatic joint",
        """
        joints:
          - {type: prismatic, d: 5, qlim: [0, 1]}
        """,
        "prismatic_d",
        2,
        "joints[0].d",
        "d is the joint variable of prismatic joint 1",
    ),
    (
        "prismatic without qlim",
        """
        units: {length: mm}
        joints:
          - {type: revolute, a: 1}
          - {type: revolute, a: 1}
          - {type: revolute, a: 1}
          - {type: prismatic, a: 0}
        """,
        "prismatic_needs_qlim",
        6,
        "joints[3].qlim",
        "a prismatic joint needs finite limits, e.g. qlim: [0, 180]",
    ),
    (
        "prismatic with infinite qlim",
        """
        joints:
          - {type: prismatic, qlim: [0, .inf]}
        """,
        "not_finite",
        2,
        "joints[0].qlim[1]",
        "finite",
    ),
    (
        "qlim low > high",
        """
        joints:
          - {type: revolute, qlim: [90, -90]}
        """,
        "qlim_order",
        2,
        "joints[0].qlim",
        "lower limit 90 is above the upper limit -90",
    ),
    (
        "qlim wrong length",
        """
        joints:
          - {type: revolute, qlim: [90]}
        """,
        "wrong_length",
        2,
        "joints[0].qlim",
        "2 values, got 1",
    ),
    (
        "continuous prismatic",
        """
        joints:
          - {type: prismatic, continuous: true, qlim: [0, 1]}
        """,
        "prismatic_continuous",
        2,
        "joints[0].continuous",
        "cannot be continuous",
    ),
    (
        "continuous with qlim",
        """
        joints:
          - {type: revolute, continuous: true, qlim: [0, 1]}
        """,
        "continuous_with_qlim",
        2,
        "joints[0].qlim",
        "no limits",
    ),
    (
        "home outside qlim",
        """
        joints:
          - {type: revolute, qlim: [-90, 90]}
          - {type: revolute, qlim: [-90, 90]}
        home:
          - 0
          - 120
        """,
        "outside_qlim",
        6,
        "home[1]",
        "joint 2 value 120 is outside its limits [-90, 90]",
    ),
    (
        "home wrong length",
        """
        joints:
          - {type: revolute}
        home: [0, 0]
        """,
        "wrong_length",
        3,
        "home",
        "1 values, got 2",
    ),
    (
        "pose outside qlim",
        """
        units: {length: mm}
        joints:
          - {type: prismatic, qlim: [0, 100]}
        poses:
          far: [150]
        """,
        "outside_qlim",
        5,
        "poses.far[0]",
        "value 150 is outside its limits [0, 100]",
    ),
    (
        "reserved pose name",
        """
        joints:
          - {type: revolute}
        poses:
          home: [0]
        """,
        "reserved_pose",
        4,
        "poses.home",
        "built-in",
    ),
    (
        "mixed conventions (convention key)",
        """
        convention: standard
        joints:
          - {type: revolute}
          - {type: revolute, convention: modified}
        """,
        "mixed_convention",
        4,
        "joints[1].convention",
        "joint 2 says modified DH but the robot is standard",
    ),
    (
        "mixed conventions (modified: true)",
        """
        joints:
          - {type: revolute, modified: true}
        """,
        "mixed_convention",
        2,
        "joints[0].modified",
        "says modified",
    ),
    (
        "bad convention",
        """
        convention: modifed
        joints:
          - {type: revolute}
        """,
        "bad_choice",
        1,
        "convention",
        "did you mean 'modified'?",
    ),
    (
        "bad joint type",
        """
        joints:
          - {type: rotary}
        """,
        "bad_choice",
        2,
        "joints[0].type",
        "revolute, prismatic",
    ),
    (
        "unknown length unit",
        """
        units: {length: inch}
        joints:
          - {type: revolute}
        """,
        "unknown_unit",
        1,
        "units.length",
        "unknown length unit 'inch'",
    ),
    (
        "unknown angle unit",
        """
        units: {angle: grad}
        joints:
          - {type: revolute}
        """,
        "unknown_unit",
        1,
        "units.angle",
        "unknown angle unit 'grad'",
    ),
    (
        "pi in a degree file",
        """
        joints:
          - {type: revolute, alpha: pi/2}
        """,
        "pi_without_unit",
        2,
        "joints[0].alpha",
        "write 'pi/2 rad' or 90",
    ),
    (
        "angle unit on a length",
        """
        joints:
          - {type: revolute, a: 90 deg}
        """,
        "wrong_unit_kind",
        2,
        "joints[0].a",
        "angle unit 'deg', but this value is a length",
    ),
    (
        "length unit on an angle",
        """
        joints:
          - {type: revolute, alpha: 300 mm}
        """,
        "wrong_unit_kind",
        2,
        "joints[0].alpha",
        "length unit 'mm', but this value is an angle",
    ),
    (
        "bad expression",
        """
        joints:
          - {type: revolute, a: "2 ** 3"}
        """,
        "bad_expression",
        2,
        "joints[0].a",
        "cannot read '2 ** 3' as a number",
    ),
    (
        "unknown name in expression",
        """
        joints:
          - {type: revolute, a: 2 * L1}
        """,
        "unknown_name_plain",
        2,
        "joints[0].a",
        "unknown name 'L1' in '2 * L1'; a value here is a number or arithmetic",
    ),
    (
        "transform step with two keys",
        """
        tool: [{tz: 1, rz: 90}]
        joints:
          - {type: revolute}
        """,
        "bad_step",
        1,
        "tool[0]",
        "exactly one key",
    ),
    (
        "transform step with an unknown key",
        """
        base:
          - {tz: 1}
          - {rot: 90}
        joints:
          - {type: revolute}
        """,
        "bad_step",
        3,
        "base[1]",
        "got rot",
    ),
    (
        "transform of the wrong shape",
        """
        base: 5
        joints:
          - {type: revolute}
        """,
        "bad_transform",
        1,
        "base",
        "a transform is a mapping",
    ),
    (
        "transform with an unknown key",
        """
        base: {xyz: [0, 0, 1], rpx: [0, 0, 0]}
        joints:
          - {type: revolute}
        """,
        "unknown_key",
        1,
        "base.rpx",
        "did you mean 'rpy'?",
    ),
    (
        "xyz of the wrong length",
        """
        base: {xyz: [0, 1]}
        joints:
          - {type: revolute}
        """,
        "wrong_length",
        1,
        "base.xyz",
        "3 values, got 2",
    ),
    (
        "matrix not rigid",
        """
        base:
          matrix:
            - [2, 0, 0, 0]
            - [0, 1, 0, 0]
            - [0, 0, 1, 0]
            - [0, 0, 0, 1]
        joints:
          - {type: revolute}
        """,
        "not_rigid",
        3,
        "base.matrix",
        "not orthonormal",
    ),
    (
        "matrix reflection",
        """
        base: {matrix: [[-1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}
        joints:
          - {type: revolute}
        """,
        "not_rigid",
        1,
        "base.matrix",
        "reflection",
    ),
    (
        "matrix bad last row",
        """
        base: {matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1]]}
        joints:
          - {type: revolute}
        """,
        "not_rigid",
        1,
        "base.matrix",
        "last row",
    ),
    (
        "matrix and xyz together",
        """
        base: {xyz: [0, 0, 1], matrix: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}
        joints:
          - {type: revolute}
        """,
        "transform_mixed",
        1,
        "base",
        "either",
    ),
    (
        "ik_mask length",
        """
        joints:
          - {type: revolute}
        ik_mask: [1, 1, 1]
        """,
        "wrong_length",
        3,
        "ik_mask",
        "6 values, got 3",
    ),
    (
        "ik_mask values",
        """
        joints:
          - {type: revolute}
        ik_mask: [1, 1, 1, 0, 0, 0.5]
        """,
        "not_binary",
        3,
        "ik_mask[5]",
        "0 or 1",
    ),
    (
        "duplicate joint names",
        """
        joints:
          - {name: J1, type: revolute}
          - {name: J1, type: revolute}
        """,
        "duplicate_name",
        3,
        "joints[1].name",
        "name 'J1' is used twice (first at joints[0])",
    ),
    (
        "duplicate YAML key",
        """
        name: A
        name: B
        joints:
          - {type: revolute}
        """,
        "duplicate_key",
        2,
        "name",
        "first on line 1",
    ),
    (
        "qd_max not positive",
        """
        joints:
          - {type: revolute, qd_max: 0}
        """,
        "not_positive",
        2,
        "joints[0].qd_max",
        "greater than 0",
    ),
    (
        "v_max not positive",
        """
        joints:
          - {type: revolute}
        v_max: -1
        """,
        "not_positive",
        3,
        "v_max",
        "greater than 0",
    ),
    (
        "bad colour",
        """
        joints:
          - {type: revolute}
        color: "#12345"
        """,
        "bad_color",
        3,
        "color",
        "not a colour",
    ),
    (
        "colour out of range",
        """
        joints:
          - {type: revolute}
        color: [1, 2, 0]
        """,
        "out_of_range",
        3,
        "color[1]",
        "within [0, 1]",
    ),
    (
        "YAML syntax error",
        """
        name: T
        joints:
          - {type: revolute, a: 1
        home: [0]
        """,
        "yaml_syntax",
        3,  # the line whose brace is never closed (PyYAML notices it on line 4)
        "",
        "YAML syntax error",
    ),
    (
        "YAML python tag",
        """
        name: !!python/object:os.system ls
        joints:
          - {type: revolute}
        """,
        "yaml_unsupported",
        1,
        "name",
        "not allowed",
    ),
    ("empty file", "\n# nothing\n", "empty_file", None, "", "empty"),
    (
        "scene given to load_robot",
        """
        robots:
          - {file: a.yaml}
        """,
        "scene_not_robot",
        1,
        "",
        "load_scene",
    ),
]


def _write(tmp_path: Path, text: str, name: str = "robot.yaml") -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text).lstrip("\n"))
    return p


@pytest.mark.parametrize(("text", "code", "line", "path", "phrase"), [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_error(tmp_path: Path, text: str, code: str, line: int | None, path: str, phrase: str) -> None:
    p = _write(tmp_path, text)
    with pytest.raises(RobotFileError) as exc:
        load_robot(p)
    e = exc.value
    assert e.code == code, str(e)
    assert e.line == line, str(e)
    assert e.path == path, str(e)
    msg = str(e)
    location = f"{p}:{line}: " if line is not None else f"{p}: "
    assert msg.startswith(location), msg
    if path:
        assert f": {path}: " in msg, msg
    assert phrase in msg, msg
    assert isinstance(e, ValueError)


def test_every_code_is_tested_or_scene_only() -> None:
    """Each English template is exercised here or in the scene/loader tests (a new code needs a test)."""
    tested_here = {c[2] for c in CASES}
    elsewhere = {  # covered in test_scene.py / below
        "file_not_found",
        "file_unreadable",
        "not_utf8",
        "unknown_suffix",
        "urdf_unavailable",
        "unit_on_plain",
        "variable_kind",
        "path_escape",
        "unknown_robot",
        "bad_up",
        "box_form",
        "zero_edge",
        "motion_form",
        "sweep_form",
        "sweep_empty",
        "sweep_too_long",
        "times_order",
        "motion_no_robot",
        "controller_signs",  # test_controller_map.py
        "unknown_variable",  # test_scene.py: only a scene's sweep has variables
    }
    try:  # the URDF reader registers its own codes (and tests them in test_urdf.py)
        from app.robotfile.urdf import URDF_TEMPLATES
    except ImportError:
        URDF_TEMPLATES = {}
    try:  # so does the MATLAB importer (tested in test_matlab.py)
        from app.robotfile.matlab import MATLAB_TEMPLATES
    except ImportError:
        MATLAB_TEMPLATES = {}
    try:  # and the teach-program reader (tested in test_program.py)
        from app.robotfile.program import PROGRAM_TEMPLATES
    except ImportError:
        PROGRAM_TEMPLATES = {}
    from app.robotfile.collision import COLLISION_TEMPLATES  # the collision keys (tested in test_collision_keys.py)
    from app.robotfile.dynamics import DYNAMICS_TEMPLATES  # the dynamics keys (tested in test_dynamics_keys.py)
    from app.robotfile.urdf_dynamics import URDF_DYNAMICS_TEMPLATES  # URDF <inertial> (test_urdf_dynamics.py)
    from app.robotfile.xacro_in import XACRO_TEMPLATES  # xacro expansion (test_xacro.py)

    ours = set(TEMPLATES) - set(URDF_TEMPLATES) - set(MATLAB_TEMPLATES) - set(PROGRAM_TEMPLATES)
    ours -= set(COLLISION_TEMPLATES) | set(DYNAMICS_TEMPLATES) | set(URDF_DYNAMICS_TEMPLATES) | set(XACRO_TEMPLATES)
    assert ours <= tested_here | elsewhere, ours - tested_here - elsewhere


def test_style_example(tmp_path: Path) -> None:
    """The exact message STYLE.md gives as the example."""
    robots = tmp_path / "robots"
    robots.mkdir()
    text = (Path(__file__).parents[2] / "robots" / "scara.yaml").read_text()
    text = text.replace(
        "{name: J4, type: prismatic, theta: 0, a: 0, alpha: 0, qlim: [0, 180]}", "{name: J4, type: prismatic}"
    )
    (robots / "scara.yaml").write_text(text)
    line = text.splitlines().index("  - {name: J4, type: prismatic}") + 1
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        with pytest.raises(RobotFileError) as exc:
            load_robot("robots/scara.yaml")
    finally:
        os.chdir(cwd)
    assert str(exc.value) == (
        f"robots/scara.yaml:{line}: joints[3].qlim: a prismatic joint needs finite limits, e.g. qlim: [0, 180]"
    )


def test_file_not_found(tmp_path: Path) -> None:
    with pytest.raises(RobotFileError) as exc:
        load_robot(tmp_path / "missing.yaml")
    assert exc.value.code == "file_not_found"
    assert str(exc.value).startswith(f"{tmp_path / 'missing.yaml'}: no such file")


def test_file_unreadable(tmp_path: Path) -> None:
    d = tmp_path / "folder.yaml"
    d.mkdir()
    with pytest.raises(RobotFileError) as exc:
        load_robot(d)
    assert exc.value.code == "file_unreadable"


def test_not_utf8(tmp_path: Path) -> None:
    p = tmp_path / "latin.yaml"
    p.write_bytes("name: Grüße\n".encode("latin-1"))
    with pytest.raises(RobotFileError) as exc:
        load_robot(p)
    assert exc.value.code == "not_utf8"


def test_unknown_suffix(tmp_path: Path) -> None:
    with pytest.raises(RobotFileError) as exc:
        load_robot(tmp_path / "robot.json")
    assert exc.value.code == "unknown_suffix"
    assert ".yaml, .yml, .urdf" in str(exc.value)


def test_urdf_unavailable(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    import app.robotfile

    # An installation without the URDF module: None in sys.modules makes its import fail with ModuleNotFoundError.
    monkeypatch.setitem(sys.modules, "app.robotfile.urdf", None)
    monkeypatch.delattr(app.robotfile, "urdf", raising=False)
    with pytest.raises(RobotFileError) as exc:
        load_robot(tmp_path / "arm.urdf")
    assert exc.value.code == "urdf_unavailable"


def test_unit_on_plain_number(tmp_path: Path) -> None:
    p = _write(tmp_path, "joints:\n  - {type: revolute}\ncolor: [1 mm, 0, 0]\n")
    with pytest.raises(RobotFileError) as exc:
        load_robot(p)
    assert exc.value.code == "unit_on_plain" and exc.value.path == "color[0]"


def test_params_carry_the_message() -> None:
    """The translator renders from code + params (+ hint): the English text is exactly that rendering."""
    try:
        robot_from_yaml("joints:\n  - {type: revolute, alpha: pi/2}\n", file="x.yaml")
    except RobotFileError as e:
        d = e.to_dict()
        assert d["code"] == "pi_without_unit" and d["hint"] == "pi_fix"
        assert d["params"] == {"text": "pi/2", "degrees": "90"}
        english = TEMPLATES[d["code"]].format(**d["params"]) + "; " + HINTS[d["hint"]].format(**d["params"])
        assert d["message"] == english
        assert d["line"] == 2 and d["file"] == "x.yaml" and d["path"] == "joints[0].alpha"
    else:
        raise AssertionError("no error")


def test_accepted_forms() -> None:
    """Values the checks must not refuse: zero theta/d, units overriding the file's, pi with rad, limits inclusive."""
    r = robot_from_yaml(
        textwrap.dedent(
            """
            units: {length: mm, angle: deg}
            joints:
              - {type: revolute, theta: 0, d: 0.1 m, alpha: pi/2 rad, qlim: ["-pi rad", 180]}
              - {type: prismatic, d: 0, theta: "90 deg", qlim: [0, 30 cm]}
              - {type: revolute, continuous: true, modified: false, convention: standard}
            home: [180, 300, 1000]
            """
        )
    )
    assert r.dh is not None
    assert r.dh.rows[0].d == pytest.approx(0.1) and r.dh.rows[0].alpha == pytest.approx(1.5707963267948966)
    assert r.qlim[1, 1] == pytest.approx(0.3)
    assert r.home is not None and r.home[1] == pytest.approx(0.3)  # on the limit: inclusive
    assert r.qlim[2, 0] == -float("inf") and r.joints[2].continuous
