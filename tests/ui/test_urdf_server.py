"""URDF robots on a real server: served as the operator gave them (package:// as ROS resolves it), drawn with their
own look (the wire messages carry the meshes' materials), tolerated with warnings, collision geometry on request."""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

from app.kinematics import fk, fk_frames
from app.ui.panels.picker import PickerPanel
from app.ui.panels.readout import ReadoutPanel
from app.ui.panels.teach import TeachPanel
from app.ui.panels.view import ViewPanel
from app.ui.server import PendantServer
from app.ui.session import Session
from app.ui.wsclient import WireClient

from .conftest import ROBOTS, connect, wait_until

KEY = "desk_arm/urdf/desk_arm.urdf"
DATA = Path(__file__).resolve().parents[1] / "data"
DEMO = DATA / "ros_ws" / "src" / "pendant_demo_description" / "urdf" / "demo_arm.urdf"


def _glb_colours(client: WireClient, node: str) -> np.ndarray:
    """The colours the browser shows for a scene node's GLB: each primitive's baseColorFactor, sorted, as display
    (sRGB) rgba 0..1. glTF factors are linear; sRGB = 12.92 c below 0.0031308, else 1.055 c^(1/2.4) − 0.055
    (IEC 61966-2-1), which is what three.js applies on the way to the screen."""
    import trimesh

    scene = trimesh.load_scene(io.BytesIO(client.nodes[node]["props"]["glb_data"]), file_type="glb")
    lin = np.array([g.visual.material.baseColorFactor for g in scene.geometry.values()], dtype=np.float64) / 255
    rgb = np.where(lin[:, :3] <= 0.0031308, 12.92 * lin[:, :3], 1.055 * lin[:, :3] ** (1 / 2.4) - 0.055)
    out = np.column_stack([rgb, lin[:, 3]])
    return out[np.lexsort(out.T[::-1])]


def _urdf_nodes(client: WireClient, tag: str = "/urdf") -> list[str]:
    return sorted(n for n, m in client.nodes.items() if tag in n and m["type"] == "GlbMessage")


def _demo_arm_served(s: PendantServer, key: str) -> tuple[WireClient, Session]:
    """A tab on the demo arm (tests/data/ros_ws) served under `key`: loaded without warnings, its four sliders, its
    seven visuals drawn."""
    assert s.library.wait_meshes(60)  # read on the library's own thread: a missing mesh would be listed now
    entry = s.library.get(key)
    assert entry is not None and entry.error is None and entry.warnings == ()
    client, session = connect(s)
    assert [sl.label for sl in session.panel(TeachPanel).groups[0].sliders] == [
        "shoulder_pan (R, °)", "shoulder_lift (R, °)", "elbow (R, °)", "wrist (R, °)",
    ]  # fmt: skip
    assert client.wait_for(lambda: len(_urdf_nodes(client)) == 7)
    return client, session


def test_urdf_robot_loads_draws_and_jogs() -> None:
    s = PendantServer([ROBOTS], port=0, watch=False, default=KEY)
    try:
        assert s.library.wait_meshes(60)  # read before the first tab, as a browser opened later finds them
        client, session = connect(s)
        robot = session.snapshot.scene.robots[0].robot
        assert robot.n == 6 and len(robot.joints) == 7  # a mimic finger has no coordinate of its own
        # its <visual> meshes are drawn (the STL base resolved through package://)
        assert client.wait_for(lambda: any("/urdf" in n for n in client.nodes))
        assert "/pendant/r0/f0/urdf0" in client.nodes
        client.set_gui(client.find_gui("elbow"), 30.0)
        assert wait_until(lambda: abs(session.state.snapshot().q[0][2] - np.radians(30)) < 1e-12)
        q0 = session.state.snapshot().q[0].copy()
        client.click(client.find_gui("Y"), "+")
        assert wait_until(lambda: not np.allclose(session.state.snapshot().q[0], q0))
        d = fk(robot, session.state.snapshot().q[0])[:3, 3] - fk(robot, q0)[:3, 3]
        np.testing.assert_allclose(d, [0, 0.001, 0], atol=1e-9)
        client.close()
    finally:
        s.stop()


def test_serve_one_urdf_file_draws_its_package_meshes_with_their_colours(monkeypatch: pytest.MonkeyPatch) -> None:
    """`pendant serve demo_arm.urdf`: the URDF alone is served; its meshes come from its own package, a sibling package
    and ROS_PACKAGE_PATH, all outside anything served."""
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA / "ros_extra"))
    s = PendantServer([DEMO], port=0, watch=False)
    try:
        client, session = _demo_arm_served(s, "demo_arm.urdf")
        base, shoulder = "/pendant/r0/f0/urdf0", "/pendant/r0/f0/f1/urdf1"
        # base.dae's two COLLADA materials (make_meshes.py: DARK 0.2 0.21 0.23, GREY 0.78 0.79 0.8), as shown (8-bit
        # linear factors: within 0.01)
        np.testing.assert_allclose(
            _glb_colours(client, base), [[0.2, 0.21, 0.23, 1], [0.78, 0.79, 0.8, 1]], atol=0.01, rtol=0
        )
        blue_grey = [[0.16, 0.42, 0.75, 1], [0.78, 0.79, 0.8, 1]]  # BLUE cap, GREY body
        np.testing.assert_allclose(_glb_colours(client, shoulder), blue_grey, atol=0.01, rtol=0)
        # the plain STL gripper takes its link's URDF <material> orange (0.95 0.55 0.15)
        gripper = next(n for n in _urdf_nodes(client) if n.endswith("urdf5"))
        np.testing.assert_allclose(_glb_colours(client, gripper), [[0.95, 0.55, 0.15, 1]], atol=0.01, rtol=0)
        # each mesh was encoded once: a second tab receives the very same bytes
        other, _ = connect(s)
        assert other.wait_for(lambda: base in other.nodes)
        assert other.nodes[base]["props"]["glb_data"] == client.nodes[base]["props"]["glb_data"]
        blue = (0.0, 0.45, 0.70)
        assert s.library.meshes.robot(str(DEMO), blue) is s.library.meshes.robot(str(DEMO), blue)
        # the drawn forearm mesh sits at the forearm frame that fk puts there
        client.set_gui(client.find_gui("shoulder_lift"), 40.0)
        robot = session.snapshot.scene.robots[0].robot
        assert wait_until(lambda: session.state.snapshot().q[0][1] == pytest.approx(np.radians(40)))
        forearm = fk_frames(robot, session.state.snapshot().q[0])[3][:3, 3]
        np.testing.assert_allclose(forearm, [0.3 * np.sin(np.radians(40)), 0, 0.17 + 0.3 * np.cos(np.radians(40))])
        assert client.wait_drawn("/pendant/r0/f0/f1/f2/f3", forearm)  # the forearm mesh's parent node
        assert "/pendant/r0/f0/f1/f2/f3/urdf3" in client.nodes  # at its parent's origin (its <visual> has none)
        client.close()
        other.close()
    finally:
        s.stop()


def test_collision_geometry_is_hidden_until_the_view_shows_it(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA / "ros_extra"))
    s = PendantServer([DEMO], port=0, watch=False)
    try:
        assert s.library.wait_meshes(60)  # read before the first tab, as a browser opened later finds them
        client, session = connect(s)
        assert client.wait_for(lambda: len(_urdf_nodes(client)) == 7)
        assert not _urdf_nodes(client, "/collision")  # not drawn, not even sent, by default
        client.set_gui(client.find_gui("Collision geometry"), True)
        assert client.wait_for(lambda: len(_urdf_nodes(client, "/collision")) == 4)
        assert session.toggles.collision and session.panel(ViewPanel).boxes["collision"].value
        node = _urdf_nodes(client, "/collision")[0]
        assert all(c[3] < 1 for c in _glb_colours(client, node))  # translucent
        client.close()
    finally:
        s.stop()


def test_mesh_outside_the_served_folder_is_the_operators(tmp_path: Path) -> None:
    """A served file is trusted: a mesh beside the served folder is drawn; a missing one is a warning, not an error."""
    shutil.copytree(ROBOTS / "desk_arm", tmp_path / "served" / "desk_arm")
    urdf = tmp_path / "served" / "desk_arm" / "urdf" / "desk_arm.urdf"
    (tmp_path / "shared_meshes").mkdir()
    (tmp_path / "shared_meshes" / "base.stl").write_bytes((ROBOTS / "desk_arm" / "meshes" / "base.stl").read_bytes())
    text = urdf.read_text()
    urdf.write_text(text.replace("package://desk_arm/meshes/base.stl", "../../../shared_meshes/base.stl"))
    s = PendantServer([tmp_path / "served"], port=0, watch=False)
    try:
        assert s.library.wait_meshes(60)
        entry = s.library.get(KEY)
        assert entry is not None and entry.scene is not None and entry.warnings == ()
        drawn = s.library.meshes.robot(str(urdf), (0.5, 0.5, 0.5))
        assert drawn.meshes[0].link == "base_link"
        urdf.write_text(text.replace("package://desk_arm/meshes/base.stl", "package://desk_arm/meshes/gone.stl"))
        s.library.scan()
        assert s.library.wait_meshes(60)  # the missing mesh joins the warnings once the reader has looked for it
        entry = s.library.get(KEY)
        assert entry is not None and entry.scene is not None and entry.error is None
        (w,) = entry.warnings
        assert w.code == "urdf_mesh_missing" and w.line == 12 and "gone.stl" in str(w)
    finally:
        s.stop()


def test_tolerated_files_show_their_warnings_in_the_picker() -> None:
    s = PendantServer([DATA / "urdf"], port=0, watch=False, default="camera_mount.urdf")
    try:
        assert s.library.wait_meshes(60)  # the missing camera mesh is one of the warnings
        client, session = connect(s)
        picker = session.panel(PickerPanel)
        # beside the file in the picker
        assert {"camera_mount.urdf (warnings: 2)", "gripper_mimic.urdf (warnings: 1)"} <= set(picker.options)
        # and in the Robot folder, whole (file:line and the complete text)
        assert wait_until(lambda: picker.warnings.visible)
        text = picker.warnings.content
        assert "camera_mount.urdf:5: &lt;robot&gt;" in text and "using the file name &#x27;camera_mount&#x27;" in text
        assert "camera_mount.urdf:14" in text and "drawn without it" in text and "overflow-wrap:anywhere" in text
        # no movable joint: the model is drawn, no sliders, the readout lists the frames
        assert session.snapshot.scene.robots[0].robot.n == 0
        with pytest.raises(LookupError):
            session.panel(TeachPanel)
        assert client.wait_for(lambda: len(_urdf_nodes(client)) == 2)  # table and post; the camera mesh is missing
        readout = session.panel(ReadoutPanel)
        assert readout.folder is not None
        contents = [str(client.gui[u].get("content", "")) for u in client.gui]
        frames = next(c for c in contents if "pendant-readout" in c and "camera_link" in c)
        assert "post" in frames and "table" in frames
        # the Chinese tab says the same in Chinese
        session.set_language("zh")
        zh = session.panel(PickerPanel)
        assert "camera_mount.urdf（警告：2）" in zh.options
        assert wait_until(lambda: "使用文件名" in zh.warnings.content)
        client.close()
    finally:
        s.stop()


def test_mimic_of_a_missing_joint_gets_its_own_slider() -> None:
    s = PendantServer([DATA / "urdf"], port=0, watch=False, default="gripper_mimic.urdf")
    try:
        assert s.library.wait_meshes(60)  # read before the first tab, as a browser opened later finds them
        client, session = connect(s)
        labels = [sl.label for sl in session.panel(TeachPanel).groups[0].sliders]
        assert labels == ["palm_joint (P, m)", "right_joint (P, m)"]
        assert wait_until(lambda: "finger_joint_master" in session.panel(PickerPanel).warnings.content)
        client.close()
    finally:
        s.stop()


def test_a_xacro_package_is_served_as_it_is(monkeypatch: pytest.MonkeyPatch) -> None:
    """`pendant serve pendant_demo_description/`: the picker lists the arm's URDF and its xacro (expanded on the server,
    $(find) through the same package search as the meshes), not the macro file the xacro includes; the xacro arm
    draws the same meshes as the URDF one."""
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(DATA / "ros_extra"))
    s = PendantServer([DEMO.parent.parent], port=0, watch=False, default="urdf/demo_arm.urdf.xacro")
    try:
        assert s.library.keys() == ["urdf/demo_arm.urdf", "urdf/demo_arm.urdf.xacro"]
        client, session = _demo_arm_served(s, "urdf/demo_arm.urdf.xacro")
        blue_grey = [[0.16, 0.42, 0.75, 1], [0.78, 0.79, 0.8, 1]]  # shoulder.dae's own materials
        np.testing.assert_allclose(_glb_colours(client, "/pendant/r0/f0/f1/urdf1"), blue_grey, atol=0.01, rtol=0)
        client.set_gui(client.find_gui("shoulder_lift"), 40.0)
        robot = session.snapshot.scene.robots[0].robot
        assert wait_until(lambda: session.state.snapshot().q[0][1] == pytest.approx(np.radians(40)))
        forearm = fk_frames(robot, session.state.snapshot().q[0])[3][:3, 3]
        np.testing.assert_allclose(forearm, [0.3 * np.sin(np.radians(40)), 0, 0.17 + 0.3 * np.cos(np.radians(40))])
        assert client.wait_drawn("/pendant/r0/f0/f1/f2/f3", forearm)
        client.close()
    finally:
        s.stop()
