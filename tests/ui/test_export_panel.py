"""Exports from the browser: URDF that reloads with the same kinematics, toolbox code, the robot file."""

from __future__ import annotations

import numpy as np

from app.kinematics import fk
from app.ui.server import PendantServer

from .conftest import connect, widget


def test_urdf_download_reloads_with_same_fk(server: PendantServer, tmp_path) -> None:
    import yourdfpy

    client, session = connect(server)
    robot = session.snapshot.scene.robots[0].robot
    client.set_gui(widget(client, "Export as"), "URDF (ROS, Gazebo)")
    client.click(widget(client, "Download export"))
    assert client.wait_for(lambda: "SCARA.urdf" in client.downloads)
    path = tmp_path / "SCARA.urdf"
    path.write_bytes(client.downloads["SCARA.urdf"])
    model = yourdfpy.URDF.load(str(path), load_meshes=False, build_scene_graph=True)
    q = np.array([0.3, -0.5, 0.7, 0.05])
    model.update_cfg(dict(zip(model.actuated_joint_names, q)))
    np.testing.assert_allclose(model.get_transform("tool", "world"), fk(robot, q), atol=1e-9)
    client.close()


def test_matlab_and_python_downloads(server: PendantServer) -> None:
    client, _ = connect(server)
    for label, name, needle in [
        ("MATLAB Robotics Toolbox (.m)", "SCARA.m", "SerialLink"),
        ("robotics-toolbox-python (.py)", "SCARA.py", "DHRobot"),
    ]:
        client.set_gui(widget(client, "Export as"), label)
        client.click(widget(client, "Download export"))
        assert client.wait_for(lambda n=name: n in client.downloads)
        assert needle in client.downloads[name].decode()
    client.close()
