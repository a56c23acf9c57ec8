"""URDF meshes: where they are found (ROS's package:// rule, file://, relative; uploads confined), how they look
(materials, MTL, vertex colours, plain STL), and the warnings for what is missing. Test data: tests/data (hand-made,
see tests/data/make_meshes.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.robotfile import load_scene
from app.robotfile.errors import RobotFileError
from app.robotfile.packages import PackageFinder
from app.robotfile.urdf import find_urdf, read_urdf
from app.robotfile.urdf_visuals import Primitive, urdf_visuals

DATA = Path(__file__).resolve().parents[1] / "data"
WS = DATA / "ros_ws" / "src"
DEMO = WS / "pendant_demo_description" / "urdf" / "demo_arm.urdf"
EXTRA = DATA / "ros_extra"


def _write_stl(path: Path) -> None:
    import trimesh

    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(trimesh.creation.box(extents=[0.1, 0.2, 0.3]).export(file_type="stl"))


def _urdf(path: Path, body: str, name: str = "arm") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(
        f'<?xml version="1.0"?>\n<robot name="{name}">\n{body}\n<link name="l1"/>\n'
        '<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>\n</robot>\n'
    )
    return path


def _mesh_link(filename: str) -> str:
    return f'<link name="base"><visual><geometry><mesh filename="{filename}"/></geometry></visual></link>'


# --- where meshes are ---------------------------------------------------------------------------------------------
def test_package_found_through_ros_package_path_then_ancestors(tmp_path: Path) -> None:
    urdf = tmp_path / "ws" / "src" / "desc" / "urdf" / "r.urdf"
    urdf.parent.mkdir(parents=True)
    (tmp_path / "ws" / "src" / "desc" / "package.xml").write_text("<package><name>robot_description</name></package>")
    (tmp_path / "ws" / "src" / "robot_meshes").mkdir()
    (tmp_path / "elsewhere" / "deep" / "tools_pkg").mkdir(parents=True)
    (tmp_path / "elsewhere" / "deep" / "tools_pkg" / "package.xml").write_text("<package>\n<name> tools </name>")
    (tmp_path / "other" / "robot_description").mkdir(parents=True)
    finder = PackageFinder(urdf, ros_package_path=(tmp_path / "elsewhere",))
    # the folder whose package.xml says <name>robot_description</name> (its folder is named desc)
    assert finder.resolve("package://robot_description/meshes/a.stl") == tmp_path / "ws/src/desc/meshes/a.stl"
    # a sibling package of the workspace (an ancestor holds a folder of that name)
    assert finder.resolve("package://robot_meshes/b.stl") == tmp_path / "ws/src/robot_meshes/b.stl"
    # ROS_PACKAGE_PATH is crawled: a package.xml naming the package, two folders down
    assert finder.resolve("package://tools/c.stl") == tmp_path / "elsewhere/deep/tools_pkg/c.stl"
    # ROS_PACKAGE_PATH comes first, as in ROS
    first = PackageFinder(urdf, ros_package_path=(tmp_path / "other",))
    assert first.resolve("package://robot_description/a.stl") == tmp_path / "other/robot_description/a.stl"
    with pytest.raises(LookupError):
        finder.resolve("package://nowhere/x.stl")
    # file:// is absolute; a plain path is relative to the URDF's folder
    assert finder.resolve(f"file://{tmp_path}/x%20y.stl") == tmp_path / "x y.stl"
    assert finder.resolve("../meshes/d.stl") == tmp_path / "ws/src/desc/meshes/d.stl"


def test_environment_variable_is_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", f"{tmp_path / 'missing'}:{EXTRA}")
    finder = PackageFinder(DEMO)
    assert finder.resolve("package://pendant_demo_tools/meshes/probe.ply") == EXTRA / "tools/meshes/probe.ply"
    assert str(EXTRA) in finder.searched()


@pytest.mark.parametrize(
    "filename",
    ["package://pkg/../secret.stl", "../../secret.stl", "file:///etc/passwd", "/etc/passwd"],
)
def test_upload_mesh_outside_its_directory_is_refused(tmp_path: Path, filename: str) -> None:
    _write_stl(tmp_path / "secret.stl")
    path = _urdf(tmp_path / "pkg" / "urdf" / "arm.urdf", _mesh_link(filename))  # uploaded into tmp_path/pkg
    read_urdf(path)  # the kinematics never reads meshes
    with pytest.raises(RobotFileError, match="outside the upload's directory") as err:
        urdf_visuals(path, root=tmp_path / "pkg")
    assert err.value.code == "urdf_mesh_escape" and err.value.line == 3
    # The same file given by the operator is trusted: the mesh is read where it is (or is a warning).
    trusted = urdf_visuals(path)
    if filename.endswith("secret.stl"):
        assert [v.link for v in trusted.items] == ["base"] and not trusted.warnings
    else:
        assert not trusted.items and trusted.warnings[0].code in ("urdf_mesh_bad", "urdf_mesh_missing")


def test_upload_package_resolution_stays_inside(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(EXTRA))  # never consulted for an upload
    _write_stl(tmp_path / "up" / "robot_description" / "meshes" / "a.stl")
    urdf = _urdf(tmp_path / "up" / "robot_description" / "urdf" / "r.urdf", _mesh_link("package://x/meshes/a.stl"))
    # an unknown package falls back to the URDF's parent's parent (pkg/urdf/ beside pkg/meshes/)
    assert urdf_visuals(urdf, root=tmp_path / "up").items[0].mesh == tmp_path / "up/robot_description/meshes/a.stl"
    finder = PackageFinder(urdf, root=tmp_path / "up")
    assert finder.package("pendant_demo_tools") is None  # ROS_PACKAGE_PATH names it, but an upload does not look there
    assert finder.resolve("package://pendant_demo_tools/p.ply") == tmp_path / "up/robot_description/p.ply"
    with pytest.raises(ValueError):
        finder.resolve("package://robot_description/../../outside.stl")


def test_missing_mesh_is_a_warning_with_file_and_line(tmp_path: Path) -> None:
    path = _urdf(tmp_path / "arm.urdf", _mesh_link("nope.stl"))
    found = urdf_visuals(path)
    assert not found.items
    (w,) = found.warnings
    assert w.code == "urdf_mesh_missing" and w.line == 3 and w.file == str(path)
    assert str(w).startswith(f"{path}:3: <link name='base'>: mesh 'nope.stl' not found")
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"solid nothing here\n")
    (w,) = urdf_visuals(_urdf(tmp_path / "b.urdf", _mesh_link("bad.stl"))).warnings
    assert w.code == "urdf_mesh_bad" and "drawn without it" in str(w)


def test_collada_with_bytes_after_its_end_is_drawn_with_a_warning(tmp_path: Path) -> None:
    # KUKA's LBR iiwa base_link.dae (ROS-Industrial kuka_experimental) ends in 998 NULs and a stray fragment of the
    # file after </COLLADA>; RViz draws it. Here the demo package's base.dae gets the same kind of tail.
    clean = WS / "pendant_demo_description" / "meshes" / "visual" / "base.dae"
    tail = b"\0" * 998 + b"        </polylist>\n      </mesh>\n"
    (tmp_path / "base.dae").write_bytes(clean.read_bytes() + tail)
    (tmp_path / "whole.dae").write_bytes(clean.read_bytes())
    got = urdf_visuals(_urdf(tmp_path / "a.urdf", _mesh_link("base.dae")))
    want = urdf_visuals(_urdf(tmp_path / "b.urdf", _mesh_link("whole.dae")))
    assert not want.warnings
    (w,) = got.warnings
    extra = len(tail) + 1  # the clean file's own newline after the tag, too
    assert w.code == "urdf_mesh_repaired" and w.line == 3 and w.params["extra"] == extra
    assert f"mesh 'base.dae': {extra} bytes after its closing </COLLADA> were not read" in str(w)
    (item,), (ref,) = got.items, want.items
    assert isinstance(item.geometry, tuple) and isinstance(ref.geometry, tuple)
    for a, b in zip(item.geometry, ref.geometry, strict=True):  # the same parts, sizes and materials
        np.testing.assert_array_equal(a.mesh.vertices, b.mesh.vertices)
        assert a.own_look and a.mesh.visual.material.baseColorFactor.tolist() == (
            b.mesh.visual.material.baseColorFactor.tolist()
        )
    (coll,) = urdf_visuals(
        _urdf(tmp_path / "c.urdf", _mesh_link("base.dae").replace("visual", "collision")), collision=True
    ).items
    assert len(coll.geometry.faces) == sum(len(p.mesh.faces) for p in ref.geometry)
    # a file broken before its end is still a file that cannot be read
    (tmp_path / "cut.dae").write_bytes(clean.read_bytes()[:-200] + tail)
    (w,) = urdf_visuals(_urdf(tmp_path / "d.urdf", _mesh_link("cut.dae"))).warnings
    assert w.code == "urdf_mesh_bad"


def test_a_robot_without_links_says_so(tmp_path: Path) -> None:
    empty = tmp_path / "empty.urdf"
    empty.write_text('<?xml version="1.0"?>\n<robot name="nothing"/>\n')
    with pytest.raises(RobotFileError) as e:
        read_urdf(empty)
    assert e.value.code == "urdf_no_links" and e.value.file == str(empty)
    # a xacro file of macros only (what a robot's xacro includes) expands to an empty <robot>
    macros = tmp_path / "arm_macro.xacro"
    macros.write_text(
        '<?xml version="1.0"?>\n<robot xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
        '  <xacro:macro name="arm" params="prefix"><link name="${prefix}base"/></xacro:macro>\n</robot>\n'
    )
    with pytest.raises(RobotFileError) as e:
        read_urdf(macros)
    assert e.value.code == "urdf_xacro_macros" and "open the robot's own .xacro" in str(e.value)


# --- the hand-made package ------------------------------------------------------------------------------------------
def test_demo_package_meshes_resolve_and_keep_their_look(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(EXTRA))
    found = urdf_visuals(DEMO)
    assert not found.warnings
    by_link = {v.link: v for v in found.items}
    assert by_link["gripper_link"].mesh == WS / "pendant_demo_gripper" / "meshes" / "gripper.stl"  # sibling package
    assert by_link["probe_link"].mesh == EXTRA / "tools" / "meshes" / "probe.ply"  # through ROS_PACKAGE_PATH
    base = by_link["base_link"].geometry
    assert isinstance(base, tuple)
    # base.dae is written in millimetres (<unit meter="0.001">): the foot is 150 mm wide, drawn 0.15 m wide
    foot = max(base, key=lambda p: p.mesh.extents[0])
    np.testing.assert_allclose(foot.mesh.extents, [0.15, 0.15, 0.02], atol=1e-6)
    # the COLLADA materials, as make_meshes.py wrote them (DARK foot, GREY column): rgba 0..255 after rounding
    colours = sorted(tuple(p.mesh.visual.material.baseColorFactor) for p in base)
    assert colours == [(51, 54, 59, 255), (199, 201, 204, 255)]
    # the OBJ's MTL: Kd 0.16 0.42 0.75 for the cap
    forearm = by_link["forearm_link"].geometry
    assert isinstance(forearm, tuple) and all(p.own_look for p in forearm)
    kd = [np.asarray(p.mesh.visual.material.main_color[:3], dtype=np.float64) / 255 for p in forearm]
    assert any(np.allclose(c, [0.16, 0.42, 0.75], atol=0.5 / 255) for c in kd)
    # a plain STL has no look of its own: the URDF material (orange) paints it; the PLY has vertex colours
    gripper_parts, probe_parts = by_link["gripper_link"].geometry, by_link["probe_link"].geometry
    assert isinstance(gripper_parts, tuple) and isinstance(probe_parts, tuple)
    (gripper,), (probe,) = gripper_parts, probe_parts
    assert not gripper.own_look and by_link["gripper_link"].rgba == (0.95, 0.55, 0.15, 1.0)
    assert probe.own_look and probe.mesh.visual.kind == "vertex"
    assert by_link["wrist_link"].geometry == Primitive("cylinder", (0.03, 0.06))
    # collision elements: STL meshes as one trimesh each (for collision checking), primitives exactly
    coll = {v.link: v.geometry for v in urdf_visuals(DEMO, collision=True).items}
    assert coll["shoulder_link"] == Primitive("cylinder", (0.055, 0.09))
    assert set(coll) == {"base_link", "shoulder_link", "upper_arm_link", "forearm_link"}
    meshes = [g for k, g in coll.items() if k != "shoulder_link"]
    assert all(not isinstance(g, (tuple, Primitive)) and len(g.faces) > 0 for g in meshes)
    assert find_urdf(WS / "pendant_demo_description") == DEMO


def test_without_ros_package_path_the_missing_package_is_a_warning(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ROS_PACKAGE_PATH", raising=False)
    found = urdf_visuals(DEMO)
    (w,) = found.warnings
    assert w.code == "urdf_package_missing" and w.params["package"] == "pendant_demo_tools"
    assert w.line == 36 and "probe_link" in str(w)  # the <visual> line of probe_link in demo_arm.urdf
    assert "probe_link" not in {v.link for v in found.items} and len(found.items) == 6


# --- tolerance ------------------------------------------------------------------------------------------------------
def test_robot_without_name_or_movable_joint_loads_with_warnings() -> None:
    path = DATA / "urdf" / "camera_mount.urdf"
    robot, warnings = read_urdf(path)
    assert robot.name == "camera_mount" and robot.n == 0 and robot.joints == ()
    assert [(w.code, w.line) for w in warnings] == [("urdf_no_name", 5)]
    scene = load_scene(path)
    assert [str(w) for w in scene.warnings] == [str(w) for w in warnings]
    # no tool link is moved: the tool is the root link; the meshes that exist are drawn, the missing one warned about
    found = urdf_visuals(path)
    assert [v.link for v in found.items] == ["table", "post"]
    assert [(w.code, w.line) for w in found.warnings] == [("urdf_mesh_missing", 14)]


def test_mimic_of_a_missing_joint_is_a_warning_and_the_joint_moves_alone() -> None:
    robot, warnings = read_urdf(DATA / "urdf" / "gripper_mimic.urdf")
    (w,) = warnings
    assert w.code == "urdf_mimic_missing" and w.line == 22 and "finger_joint_master" in str(w)
    assert robot.joint_names == ("palm_joint", "right_joint")  # right_joint owns a coordinate
    left = next(j for j in robot.joints if j.name == "left_joint")
    assert left.mimic is not None and left.mimic.joint == 0 and left.mimic.multiplier == 0.5


def test_unused_ros_blocks_are_ignored_silently(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(EXTRA))
    text = DEMO.read_text()
    assert all(tag in text for tag in ("<gazebo", "<transmission", "<ros2_control", "<dynamics"))
    robot, warnings = read_urdf(DEMO)
    assert warnings == () and robot.joint_names == ("shoulder_pan", "shoulder_lift", "elbow", "wrist")
    assert read_urdf(DATA / "urdf" / "camera_mount.urdf").warnings[0].code == "urdf_no_name"  # <sensor>: no warning


def test_mesh_trimesh_cannot_encode_is_a_warning_and_the_rest_is_drawn(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import trimesh

    from app.ui.meshes import MeshCache

    _write_stl(tmp_path / "a.stl")
    body = (
        '<link name="base"><visual><geometry><mesh filename="a.stl"/></geometry></visual>'
        '<visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>'
    )
    path = _urdf(tmp_path / "arm.urdf", body)
    real = trimesh.Scene.export

    def export(self: trimesh.Scene, *args: object, **kwargs: object) -> object:
        if any(len(g.vertices) == 8 and not np.allclose(g.extents, 0.1) for g in self.geometry.values()):
            raise ValueError("material cannot be written")  # the STL box (0.1 x 0.2 x 0.3), not the 0.1 cube
        return real(self, *args, **kwargs)

    monkeypatch.setattr(trimesh.Scene, "export", export)
    drawn = MeshCache().robot(path, (0.5, 0.5, 0.5))
    assert len(drawn.meshes) == 1  # the primitive box is still drawn
    (w,) = drawn.warnings
    assert w.code == "urdf_mesh_bad" and w.line == 3 and w.file == str(path.resolve())
    assert "material cannot be written" in str(w) and "<link name='base'>" in str(w)
