"""Jogging on a real server: the gizmo drag solves IK, jog buttons move the tool by exactly the step."""

from __future__ import annotations

import numpy as np

from app.kinematics import fk
from app.kinematics.transforms import matrix_to_quat, transl, trotz
from app.ui.server import PendantServer

from .conftest import connect, wait_until


def jog_panel(session):
    return next(p for p in session.panels if type(p).__name__ == "JogPanel")


def test_jog_buttons_move_exactly_one_step(server: PendantServer) -> None:
    client, session = connect(server)
    robot = session.snapshot.scene.robots[0].robot
    q0 = session.state.snapshot().q[0].copy()
    T0 = fk(robot, q0)
    client.click(client.find_gui("X"), "+")  # 1 mm along world x (the default step)
    assert wait_until(lambda: not np.allclose(session.state.snapshot().q[0], q0))
    T1 = fk(robot, session.state.snapshot().q[0])
    np.testing.assert_allclose(T1[:3, 3] - T0[:3, 3], [0.001, 0, 0], atol=1e-9)
    # the tool frame, stepping +z by 10 mm (the SCARA's tool z points down; at home J4 sits at its lower limit 0,
    # so only +z, extending J4, is possible)
    client.set_gui(client.find_gui("Frame"), "Tool")
    client.set_gui(client.find_gui("Step (mm)"), "10")
    assert wait_until(lambda: jog_panel(session).lin_step.value == "10" and jog_panel(session)._frame() == "tool")
    q1 = session.state.snapshot().q[0].copy()
    client.click(client.find_gui("Z"), "+")
    assert wait_until(lambda: not np.allclose(session.state.snapshot().q[0], q1))
    T2 = fk(robot, session.state.snapshot().q[0])
    np.testing.assert_allclose(T2[:3, 3] - T1[:3, 3], 0.01 * T1[:3, 2], atol=1e-9)
    client.close()


def test_masked_axes_are_disabled(server: PendantServer) -> None:
    client, session = connect(server)
    panel = jog_panel(session)
    assert wait_until(lambda: not panel.axis_buttons["rx"].visible and panel.axis_buttons["rz"].visible)
    assert "Rx, Ry" in panel.status.content
    q = session.state.snapshot().q[0].copy()
    client.click(client.find_gui("Rx"), "+")  # a disabled button pressed anyway by a hostile client
    assert wait_until(lambda: "cannot move" in panel.status.content)
    np.testing.assert_array_equal(session.state.snapshot().q[0], q)
    client.close()


def test_gizmo_drag_moves_robot_to_ik_solution(server: PendantServer) -> None:
    client, session = connect(server)
    robot = session.snapshot.scene.robots[0].robot
    panel = jog_panel(session)
    client.set_gui(client.find_gui("Drag the tool"), True)
    assert client.wait_for(lambda: "/pendant/jog/gizmo" in client.nodes)
    T = transl(0.02, -0.03, -0.01) @ fk(robot, session.state.snapshot().q[0]) @ trotz(0.2)
    client.drag("/pendant/jog/gizmo", tuple(matrix_to_quat(T)), tuple(T[:3, 3]))
    assert wait_until(lambda: np.allclose(fk(robot, session.state.snapshot().q[0])[:3, 3], T[:3, 3], atol=1e-9))
    np.testing.assert_allclose(fk(robot, session.state.snapshot().q[0])[:3, :3], T[:3, :3], atol=1e-9)
    # out of reach: the robot stays inside its limits, the panel says why, the gizmo snaps back on release
    far = transl(5.0, 0, 0) @ T
    client.drag("/pendant/jog/gizmo", tuple(matrix_to_quat(far)), tuple(far[:3, 3]))
    assert wait_until(lambda: "Not reachable" in panel.status.content)
    assert robot.within_limits(session.state.snapshot().q[0])
    assert wait_until(
        lambda: np.allclose(panel.gizmo.position, fk(robot, session.state.snapshot().q[0])[:3, 3], atol=1e-6)
    )
    assert np.linalg.norm(panel.gizmo.position - far[:3, 3]) > 1.0  # snapped back from the unreachable target
    client.close()


def test_typed_target_lists_solutions_and_goes(server: PendantServer) -> None:
    client, session = connect(server)
    robot = session.snapshot.scene.robots[0].robot
    panel = jog_panel(session)
    q_goal = np.radians([40.0, -30.0, 20.0, 0.0])
    q_goal[3] = 0.08
    T = fk(robot, q_goal)
    panel.target_xyz.value = tuple(float(x) for x in T[:3, 3] * 1000)
    from app.kinematics.transforms import matrix_to_rpy

    panel.target_rpy.value = tuple(float(x) for x in np.degrees(matrix_to_rpy(T)))
    client.click(client.find_gui("Solve"))
    assert wait_until(lambda: len(panel.solutions) >= 2)  # elbow left / right
    client.click(client.find_gui("Go"))
    assert wait_until(lambda: np.allclose(fk(robot, session.state.snapshot().q[0])[:3, 3], T[:3, 3], atol=1e-6))
    client.close()
