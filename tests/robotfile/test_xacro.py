"""xacro robot descriptions (app/robotfile/xacro_in.py): expanded as ROS's xacro expands them, $(find PKG) answered by
the same package search as package:// meshes, arguments from the sidecar, errors naming the file. Test data: the
hand-made demo package in tests/data/ros_ws, whose demo_arm.urdf.xacro is written to expand to demo_arm.urdf."""

from __future__ import annotations

import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from app.kinematics import fk_frames
from app.robotfile import load_robot, load_scene
from app.robotfile.errors import RobotFileError
from app.robotfile.urdf import read_urdf, tip_candidates
from app.robotfile.urdf_visuals import urdf_visuals
from app.robotfile.xacro_in import defines_a_robot, expand, is_urdf_source

DATA = Path(__file__).resolve().parents[1] / "data"
URDF_DIR = DATA / "ros_ws" / "src" / "pendant_demo_description" / "urdf"
DEMO = URDF_DIR / "demo_arm.urdf"
XACRO = URDF_DIR / "demo_arm.urdf.xacro"
MACROS = URDF_DIR / "inc" / "demo_arm_macro.xacro"
EXTRA = DATA / "ros_extra"
HEAD = '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="r">\n'
ONE_JOINT = (
    '<link name="base"/><link name="l1"/>'
    '<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 ${z}"/>'
    '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n'
)


def _xacro(path: Path, body: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(HEAD + body + "</robot>\n", encoding="utf-8")
    return path


def test_the_xacro_arm_is_the_urdf_arm(monkeypatch: pytest.MonkeyPatch) -> None:
    # the same joints, limits and link frames (every frame at random q, to rounding), the same drawn elements
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(EXTRA))
    a, b = read_urdf(DEMO), read_urdf(XACRO)
    assert b.warnings == () and b.robot.source == str(XACRO)
    ra, rb = a.robot, b.robot
    assert [j.name for j in rb.joints] == [j.name for j in ra.joints] and rb.name == ra.name
    np.testing.assert_array_equal(rb.qlim, ra.qlim)
    q = np.random.default_rng(3).uniform(-1.5, 1.5, size=(20, ra.n))
    np.testing.assert_allclose(fk_frames(rb, q), fk_frames(ra, q), atol=1e-12, rtol=0)
    va, vb = urdf_visuals(DEMO), urdf_visuals(XACRO)
    assert not vb.warnings and len(vb.items) == len(va.items) == 7
    for x, y in zip(va.items, vb.items):
        assert (x.frame, x.link, x.rgba, type(x.geometry)) == (y.frame, y.link, y.rgba, type(y.geometry))
        np.testing.assert_allclose(y.T_frame_visual, x.T_frame_visual, atol=1e-12, rtol=0)
        assert y.mesh == x.mesh
        assert y.line is None  # lines of an expansion would point nowhere in the user's files
    assert tip_candidates(XACRO) == tip_candidates(DEMO) == ["tool0"]
    scene = load_scene(XACRO)  # a robot file served alone
    assert scene.robots[0].robot.n == 4 and is_urdf_source(scene.robots[0].robot.source)
    assert load_robot(XACRO).n == 4


def test_find_goes_through_ros_package_path_and_the_ancestors(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # $(find a) is an ancestor of the file (its package.xml names it); $(find b) is found only on ROS_PACKAGE_PATH
    pkg_a = tmp_path / "ws" / "src" / "folder_a"
    (pkg_a / "urdf").mkdir(parents=True)
    (pkg_a / "package.xml").write_text("<package><name>a</name></package>")
    pkg_b = tmp_path / "elsewhere" / "b"
    (pkg_b / "urdf").mkdir(parents=True)
    (pkg_b / "package.xml").write_text("<package><name>b</name></package>")
    (pkg_b / "urdf" / "z.xacro").write_text(
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="z" value="0.25"/></robot>'
    )
    top = _xacro(
        pkg_a / "urdf" / "r.urdf.xacro",
        '<xacro:include filename="$(find b)/urdf/z.xacro"/>\n'
        '<link name="marker"><visual><geometry><mesh filename="$(find a)/m.stl"/></geometry></visual></link>\n'
        '<joint name="fix" type="fixed"><parent link="l1"/><child link="marker"/></joint>\n' + ONE_JOINT,
    )
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "elsewhere"))
    r = load_robot(top)
    np.testing.assert_allclose(fk_frames(r, np.zeros(1))[1][:3, 3], [0, 0, 0.25])
    assert f'filename="{pkg_a}/m.stl"' in expand(top).decode()
    monkeypatch.setenv("ROS_PACKAGE_PATH", "")
    with pytest.raises(RobotFileError) as e:
        load_robot(top)
    assert e.value.code == "xacro_package" and e.value.file == str(top)
    assert "$(find b): package 'b' not found" in str(e.value) and "ROS_PACKAGE_PATH" in str(e.value)


def test_arguments_come_from_the_sidecar(tmp_path: Path) -> None:
    # an argument the file uses without declaring it with a default (vendors' top files do: ur.xacro's robot_model)
    top = _xacro(tmp_path / "arm.xacro", '<xacro:property name="z" value="$(arg height)"/>\n' + ONE_JOINT)
    with pytest.raises(RobotFileError) as e:
        load_robot(top)
    assert e.value.code == "xacro_arg" and e.value.file == str(top)
    assert str(e.value).endswith(
        "xacro argument 'height' has no value where it is used (no default, or a default declared after that use, "
        "as launch files pass it); give it in arm.pendant.yaml ('xacro_args: {height: VALUE}')"
    )
    (tmp_path / "arm.pendant.yaml").write_text("xacro_args: {height: 0.4}\ntip: l1\n")
    r = load_robot(top)
    np.testing.assert_allclose(fk_frames(r, np.zeros(1))[1][:3, 3], [0, 0, 0.4])
    (tmp_path / "arm.pendant.yaml").write_text("xacro_args: [0.4]\n")
    with pytest.raises(RobotFileError, match="xacro_args"):
        load_robot(top)
    # Universal Robots' ROS 2 ur.urdf.xacro names its robot "$(arg name)" on <robot>, and declares name's default
    # inside it: xacro reads the attribute first, so the launch files pass name:=...; the sidecar does here
    late = tmp_path / "late.urdf.xacro"
    late.write_text(
        HEAD.replace('name="r"', 'name="$(arg name)"') + '<xacro:arg name="name" default="ur"/>\n'
        + '<xacro:property name="z" value="0.3"/>\n' + ONE_JOINT
        + "</robot>\n"
    )  # fmt: skip
    with pytest.raises(RobotFileError) as e:
        load_robot(late)
    assert e.value.code == "xacro_arg" and "'name'" in str(e.value) and "late.urdf.pendant.yaml" in str(e.value)
    (tmp_path / "late.urdf.pendant.yaml").write_text("xacro_args: {name: ur5e}\n")
    assert load_robot(late).name == "ur5e"


@pytest.mark.parametrize(
    ("body", "reason"),
    [
        ("<xacro:no_such_macro/>" + ONE_JOINT, "no_such_macro"),  # an undefined macro
        (ONE_JOINT.replace("${z}", "${undefined_property}"), "undefined_property"),
        ('<xacro:include filename="missing.xacro"/>' + ONE_JOINT, "missing.xacro"),
        ("<link name='a'>" + ONE_JOINT, "mismatched tag"),  # malformed XML
    ],
)
def test_what_xacro_refuses_names_the_file(tmp_path: Path, body: str, reason: str) -> None:
    top = _xacro(tmp_path / "bad.xacro", '<xacro:property name="z" value="0.1"/>' + body)
    with pytest.raises(RobotFileError) as e:
        load_robot(top)
    assert e.value.code == "xacro_error" and e.value.file == str(top)
    assert str(e.value).startswith(f"{top}: xacro could not expand this file: ") and reason in str(e.value)


def test_urdf_errors_of_an_expansion_name_the_element_not_a_line(tmp_path: Path) -> None:
    top = _xacro(
        tmp_path / "r.xacro",
        '<xacro:property name="z" value="0.1"/>' + ONE_JOINT.replace('"1" velocity', '"x" velocity'),
    )
    with pytest.raises(RobotFileError) as e:
        load_robot(top)
    assert e.value.file == str(top) and e.value.line is None and "<joint name='j1'>" in str(e.value)


def test_an_edited_include_is_expanded_again(tmp_path: Path) -> None:
    inc = tmp_path / "z.xacro"
    inc.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="z" value="0.1"/></robot>')
    top = _xacro(tmp_path / "r.xacro", '<xacro:include filename="z.xacro"/>' + ONE_JOINT)
    first = expand(top)
    assert expand(top) is first  # cached while no file it read changed
    time.sleep(0.01)
    inc.write_text('<robot xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:property name="z" value="0.35"/></robot>')
    np.testing.assert_allclose(fk_frames(load_robot(top), np.zeros(1))[1][:3, 3], [0, 0, 0.35])


def test_expansions_from_many_threads_are_each_whole(tmp_path: Path) -> None:
    # xacro keeps its state in module globals: expansions on several threads (tabs loading robots) must not mix
    tops = [
        _xacro(tmp_path / f"r{k}.xacro", f'<xacro:property name="z" value="{0.1 * (k + 1)}"/>' + ONE_JOINT)
        for k in range(6)
    ]
    got: dict[int, float] = {}

    def work(k: int) -> None:
        for _ in range(5):
            got[k] = float(fk_frames(load_robot(tops[k]), np.zeros(1))[1][2, 3])

    threads = [threading.Thread(target=work, args=(k,)) for k in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert got == pytest.approx({k: 0.1 * (k + 1) for k in range(6)})


def test_a_macro_file_is_not_a_robot(tmp_path: Path) -> None:
    assert defines_a_robot(XACRO) and not defines_a_robot(MACROS)
    assert defines_a_robot(_xacro(tmp_path / "plain.xacro", ONE_JOINT.replace("${z}", "0")))
    assert defines_a_robot(tmp_path / "missing.xacro")  # listed, so that its error is shown
    # the answer is kept per file state (the watcher lists folders four times a second) and follows an edit
    edited = _xacro(tmp_path / "edited.xacro", ONE_JOINT.replace("${z}", "0"))
    assert defines_a_robot(edited)
    edited.write_text(HEAD + '<xacro:macro name="m"><link name="a"/></xacro:macro>\n</robot>\n', encoding="utf-8")
    assert not defines_a_robot(edited)


def test_without_the_xacro_package_the_error_says_how_to_get_it(tmp_path: Path) -> None:
    # in a child interpreter: the xacro import fails there, not in this process's modules
    top = _xacro(tmp_path / "r.xacro", '<xacro:property name="z" value="0.1"/>' + ONE_JOINT)
    code = (
        "import sys; sys.modules['xacro'] = None\n"
        "from app.robotfile import load_robot\n"
        "from app.robotfile.errors import RobotFileError\n"
        "try:\n    load_robot(sys.argv[1])\n"
        "except RobotFileError as e:\n    print(e.code, e)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code, str(top)], capture_output=True, text=True, timeout=120, check=True
    )
    assert out.stdout.strip() == f"xacro_unavailable {top}: xacro files need the 'xacro' package: pip install xacro"


def test_pendant_check_reads_a_xacro(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(EXTRA))
    out = subprocess.run(
        [sys.executable, "-m", "app", "check", str(XACRO)], capture_output=True, text=True, timeout=120, check=False
    )
    assert out.returncode == 0, out.stderr
    assert f"{XACRO}: ok: pendant_demo_arm (4 joints)" in out.stdout and "tool link: tool0" in out.stdout
    assert "warning" not in out.stdout
