"""A URDF robot from robots/ in the browser: it loads in the picker, draws its meshes, jogs and solves IK."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np

from app.kinematics import fk
from app.ui.server import PendantServer

from .conftest import ROBOTS, connect, wait_until

KEY = "desk_arm/urdf/desk_arm.urdf"


def test_urdf_robot_loads_draws_and_jogs() -> None:
    s = PendantServer([ROBOTS], port=0, watch=False, default=KEY)
    try:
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


def test_urdf_mesh_outside_served_folder_is_an_error(tmp_path: Path) -> None:
    shutil.copytree(ROBOTS / "desk_arm", tmp_path / "served" / "desk_arm")
    urdf = tmp_path / "served" / "desk_arm" / "urdf" / "desk_arm.urdf"
    (tmp_path / "secret.stl").write_bytes((ROBOTS / "desk_arm" / "meshes" / "base.stl").read_bytes())
    urdf.write_text(urdf.read_text().replace("package://desk_arm/meshes/base.stl", "../../../secret.stl"))
    s = PendantServer([tmp_path / "served"], port=0, watch=False)
    try:
        entry = s.library.get("desk_arm/urdf/desk_arm.urdf")
        assert entry is not None and entry.scene is None
        assert "secret.stl" in str(entry.error) and "outside" in str(entry.error)
    finally:
        s.stop()
