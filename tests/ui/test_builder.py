"""The robot builder on a real ViserServer(port=0): building the seed SCARA joint by joint gives robots/scara.yaml's
kinematics; Convert keeps fk for every DH robot in robots/; invalid edits are refused with the robot-file message and
leave the robot on screen; Save writes a file that loads identically, passes `pendant check` and appears in the
picker; a name collision asks before overwriting."""

from __future__ import annotations

import math
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.cli import main as cli_main
from app.kinematics import Robot, fk
from app.robotfile import load_robot, robot_from_yaml
from app.robotfile.draft import joint_value
from app.ui.panels.builder import BUILDER_KEY, BuilderPanel
from app.ui.panels.picker import PickerPanel
from app.ui.panels.teach import TeachPanel
from app.ui.server import PendantServer
from app.ui.session import Session
from app.ui.wsclient import WireClient

from .conftest import ROBOTS, connect, wait_until


def uid(handle: Any) -> str:
    return str(handle._impl.uuid)


def shown(session: Session) -> Robot:
    snap = session.state.snapshot()
    assert snap.scene is not None
    return snap.scene.robots[0].robot


def random_q(robot: Robot, n: int = 50, seed: int = 0) -> np.ndarray:
    lim = np.where(np.isfinite(robot.qlim), robot.qlim, np.array([-np.pi, np.pi]))
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(n, robot.n))


def assert_same_fk(a: Robot, b: Robot) -> None:
    assert a.n == b.n
    q = random_q(a)
    np.testing.assert_allclose(fk(a, q), fk(b, q), atol=1e-9)
    np.testing.assert_allclose(a.qlim, b.qlim, atol=1e-12)


def builder(session: Session) -> BuilderPanel:
    """The tab's builder panel (a new instance after every accepted edit: the tab is rebuilt)."""
    return session.panel(BuilderPanel)


def settle(session: Session) -> None:
    """Wait until the tab has rendered the newest scene (a rebuild holds the session's lock until it is done)."""
    assert wait_until(lambda: session.snapshot.scene_version == session.state.snapshot().scene_version)
    with session._lock:
        pass


def synced(b: BuilderPanel, i: int) -> bool:
    """Joint i is selected and its widgets are set: the panel sets the numbers, then the name (a value a browser sends
    before that would be overwritten by the sync)."""
    return b.doc.selected == i and b.joint_name.value == joint_value(b.doc.draft, i, "name")


def wire_set(client: WireClient, session: Session, handle: Any, value: Any, until: Callable[[], bool]) -> None:
    """Change a widget as a browser does, wait for the outcome `until` and for the tab to settle."""
    client.set_gui(uid(handle), value)
    assert wait_until(until)
    settle(session)


def test_build_the_seed_scara_joint_by_joint(server: PendantServer) -> None:
    client, session = connect(server)
    builder(session).start.value = builder(session).tr("builder.start_empty")
    assert session.snapshot.key == BUILDER_KEY and shown(session).n == 1

    def set_(name: str, value: Any) -> None:
        b = builder(session)
        handle = b.numbers[name] if name in b.numbers else getattr(b, name)
        handle.value = value
        assert builder(session).doc.notice is None, builder(session).doc.notice

    set_("name", "SCARA")
    set_("length_unit", "mm")
    set_("angle_unit", "deg")
    b = builder(session)
    b.vectors[("base", "xyz")].value = (0.0, 0.0, 305.0)
    builder(session).vectors[("tool", "xyz")].value = (0.0, 0.0, 100.0)
    # the seed's table (DESIGN.md §2), row by row: J1 R a=400; J2 R d=86 a=250 offset 90°; J3 R d=-92 α=180°;
    # J4 P qlim [0, 180] mm
    set_("a", 400.0)
    builder(session).add.value = True
    set_("d", 86.0)
    set_("a", 250.0)
    set_("offset", 90.0)
    builder(session).add.value = True
    set_("d", -92.0)
    set_("alpha", 180.0)
    builder(session).add.value = True
    set_("kind", builder(session).tr("builder.prismatic"))
    set_("qlim_high", 180.0)
    set_("qlim_low", 0.0)
    robot = shown(session)
    seed = load_robot(ROBOTS / "scara.yaml")
    assert robot.dh is not None and robot.dh.convention == "standard"
    assert [r.kind for r in robot.dh.rows] == ["revolute"] * 3 + ["prismatic"]
    assert_same_fk(robot, seed)
    # the rest of the pendant works on the robot being built: the teach panel has its four sliders
    assert len(session.panel(TeachPanel).groups[0].sliders) == 4
    client.close()


def test_wire_add_joint_and_select(server: PendantServer) -> None:
    client, session = connect(server)
    before = shown(session)
    b = builder(session)
    assert client.wait_for(lambda: uid(b.add) in client.gui)
    client.click(uid(b.add))
    assert wait_until(lambda: shown(session).n == before.n + 1)
    settle(session)
    b = builder(session)
    assert b.doc.selected == 1 and b.joint.value == "J2"
    # the picker says the robot on screen is no file (rather than naming one)
    assert session.panel(PickerPanel).dropdown.value == "(robot being built, not saved)"
    assert client.wait_for(lambda: uid(b.joint) in client.gui)
    wire_set(client, session, b.joint, "J4", lambda: synced(builder(session), 3))
    assert builder(session).numbers["d"].value == pytest.approx(-92.0)
    assert builder(session).doc.selected == 3  # the seed's J3, now the fourth joint
    client.set_gui(uid(b.joint), "J99")  # not an option: put back
    client.set_gui(uid(b.numbers["a"]), 1.5)  # (a later message, so the one before has been handled)
    assert wait_until(lambda: builder(session).doc.draft["joints"][3]["a"] == 1.5)
    settle(session)
    assert builder(session).joint.value == "J4"
    client.close()


def test_conversion_keeps_fk_for_every_dh_robot(server: PendantServer) -> None:
    client, session = connect(server)
    checked = []
    for key in server.library.keys():
        entry = server.library.get(key)
        assert entry is not None
        if entry.scene is None or entry.scene.robots[0].robot.dh is None:
            continue  # URDF robots have no DH table to convert
        server.select(session, entry)
        assert wait_until(lambda key=key: session.snapshot.key == key)
        settle(session)
        original = entry.scene.robots[0].robot
        assert original.dh is not None
        builder(session).convert.value = True
        converted = shown(session)
        assert converted.dh is not None and converted.dh.convention != original.dh.convention
        assert_same_fk(converted, original)
        assert "std" in builder(session).tables.content and "mod" in builder(session).tables.content
        builder(session).convert.value = True  # and back
        back = shown(session)
        assert back.dh is not None and back.dh.convention == original.dh.convention
        assert_same_fk(back, original)
        checked.append(key)
    assert {"scara.yaml", "fanuc.yaml", "cartesian.yaml", "puma560.yaml"} <= set(checked)
    client.close()


def test_invalid_edits_are_refused_and_leave_the_robot(server: PendantServer) -> None:
    client, session = connect(server)
    b = builder(session)
    assert client.wait_for(lambda: uid(b.joint) in client.gui)
    wire_set(client, session, b.joint, "J4", lambda: synced(b, 3))  # the prismatic joint, qlim [0, 180] mm
    snap = session.state.snapshot()
    wire_set(
        client,
        session,
        b.numbers["qlim_low"],
        200.0,
        # the panel sets the text, then shows it: wait for both (checking `visible` right after the text raced)
        lambda: "the lower limit 200 is above the upper limit 180" in b.notice.content and b.notice.visible,
    )
    after = session.state.snapshot()
    assert after.scene is snap.scene and after.scene_version == snap.scene_version  # nothing new shown
    assert wait_until(lambda: b.numbers["qlim_low"].value == 0.0)  # the box shows the draft again
    assert b.doc.draft["joints"][3]["qlim"] == [0.0, 180.0]

    wire_set(client, session, b.joint, "J1", lambda: synced(b, 0))
    # θ of a revolute joint: the file loader's message
    wire_set(
        client,
        session,
        b.numbers["theta"],
        5.0,
        lambda: "theta is the joint variable of revolute joint 1" in b.notice.content,
    )
    assert session.state.snapshot().scene is snap.scene
    assert b.doc.draft["joints"][0]["theta"] == 0.0

    for bad in (float("nan"), "x", 1e300):  # not a number, or beyond any sensible value: put back
        b.numbers["a"].value = 400.0
        client.set_gui(uid(b.numbers["a"]), bad)
        assert wait_until(lambda: b.numbers["a"].value == 400.0)
    assert session.state.snapshot().scene is snap.scene

    b.remove.value = True  # removing joints down to one is fine, the last one cannot go
    for _ in range(3):
        builder(session).remove.value = True
    b = builder(session)
    assert shown(session).n == 1
    b.remove.value = True
    assert shown(session).n == 1
    client.close()


def test_units_change_keeps_the_robot(server: PendantServer) -> None:
    client, session = connect(server)
    before = shown(session)
    builder(session).length_unit.value = "m"
    b = builder(session)
    assert b.doc.draft["joints"][0]["a"] == pytest.approx(0.4)
    assert shown(session).units.length == "m"
    assert_same_fk(shown(session), before)
    b.angle_unit.value = "rad"
    assert builder(session).doc.draft["joints"][2]["alpha"] == pytest.approx(math.pi)
    assert_same_fk(shown(session), before)
    client.close()


def test_language_switch_keeps_the_draft(server: PendantServer) -> None:
    client, session = connect(server)
    builder(session).numbers["a"].value = 123.0
    doc = builder(session).doc
    session.set_language("zh")
    b = builder(session)
    assert b.doc is doc and b.numbers["a"].value == 123.0
    assert b.add.label == "添加关节"
    b.numbers["theta"].value = 5.0
    assert "旋转" in b.notice.content or "theta" in b.notice.content  # the loader's error in Chinese
    client.close()


@pytest.fixture
def robots_copy(tmp_path: Path) -> Path:
    folder = tmp_path / "robots"
    folder.mkdir()
    for name in ("scara.yaml", "fanuc.yaml"):
        shutil.copy(ROBOTS / name, folder / name)
    return folder


def test_save_writes_a_file_that_loads_identically(robots_copy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    server = PendantServer([robots_copy], port=0, watch=False, default="scara.yaml")
    try:
        client, session = connect(server)
        builder(session).numbers["a"].value = 300.0
        builder(session).file.value = "../My arm!.yaml"  # no folders, no odd characters
        robot = shown(session)
        b = builder(session)
        b.save.value = True
        path = robots_copy / "My_arm.yaml"
        assert path.is_file()
        assert not list(robots_copy.glob(".*.tmp")) and not (robots_copy.parent / "My_arm.yaml").exists()
        assert_same_fk(load_robot(path), robot)
        capsys.readouterr()
        assert cli_main(["check", str(path)]) == 0
        assert "ok" in capsys.readouterr().out
        # it is in the library and the tab now shows (and edits) the saved file
        assert "My_arm.yaml" in server.library.keys()
        assert wait_until(lambda: session.snapshot.key == "My_arm.yaml")
        assert "My_arm.yaml" in session.panel(PickerPanel).options.values()
        b = builder(session)
        assert b.doc.source_key == "My_arm.yaml" and "My_arm.yaml" in b.notice.content
        # download: the same text
        b.download.value = True
        assert client.wait_for(lambda: "My_arm.yaml" in client.downloads)
        assert_same_fk(robot_from_yaml(client.downloads["My_arm.yaml"].decode()), robot)
        client.close()
    finally:
        server.stop()


def test_name_collision_asks_before_overwriting(robots_copy: Path) -> None:
    server = PendantServer([robots_copy], port=0, watch=False, default="scara.yaml")
    try:
        client, session = connect(server)
        original = (robots_copy / "fanuc.yaml").read_text()
        builder(session).numbers["a"].value = 300.0
        b = builder(session)
        b.file.value = "fanuc"
        b.save.value = True
        assert (robots_copy / "fanuc.yaml").read_text() == original  # refused: it asks first
        assert "fanuc.yaml exists" in b.notice.content and b.save.label == "Save — overwrite?"
        b.file.value = "fanuc2"  # another name ends the question
        assert b.save.label == "Save"
        b.file.value = "fanuc"
        b.save.value = True
        assert (robots_copy / "fanuc.yaml").read_text() == original
        b.save.value = True  # confirmed
        saved = load_robot(robots_copy / "fanuc.yaml")
        assert saved.n == 4 and saved.dh is not None and saved.dh.rows[0].a == pytest.approx(0.3)
        assert wait_until(lambda: session.snapshot.key == "fanuc.yaml")
        assert_same_fk(shown(session), saved)
        client.close()
    finally:
        server.stop()


def test_start_again_from_the_file(server: PendantServer) -> None:
    client, session = connect(server)
    builder(session).numbers["a"].value = 123.0
    assert session.snapshot.key == BUILDER_KEY
    b = builder(session)
    b.start.value = b.tr("builder.start_file")  # throw the edits away: the file again
    assert session.snapshot.key == "scara.yaml"
    b = builder(session)
    assert b.doc.draft["joints"][0]["a"] == 400.0 and b.doc.notice is None
    assert b.doc.expanded  # the builder stays open
    client.close()
