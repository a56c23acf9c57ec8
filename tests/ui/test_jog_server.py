"""Jogging on a real server: the gizmo drag solves IK, jog buttons move the tool by exactly the step."""

from __future__ import annotations

import numpy as np
import pytest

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


def test_a_new_drag_is_not_ended_by_the_last_ones_release(server: PendantServer) -> None:
    """CI, 2026-12-17: a drag's pose was lost when the previous drag's release (handled on a worker) snapped the gizmo
    back onto the tool after the next drag had started. Here the release is held back by a busy solver, as on a
    loaded machine: the next drag must keep its pose and stay a drag until its own release."""
    client, session = connect(server)
    robot = session.snapshot.scene.robots[0].robot
    panel = jog_panel(session)
    client.set_gui(client.find_gui("Drag the tool"), True)
    assert client.wait_for(lambda: "/pendant/jog/gizmo" in client.nodes)
    T0 = fk(robot, session.state.snapshot().q[0])
    T1 = transl(0.02, 0, 0) @ T0
    T2 = transl(0.0, 0.03, 0) @ T0
    panel._busy.acquire()  # a solve in progress: what arrives now waits
    try:
        client.drag("/pendant/jog/gizmo", tuple(matrix_to_quat(T1)), tuple(T1[:3, 3]))
        assert wait_until(lambda: panel._release_pending)
        client.drag_start("/pendant/jog/gizmo")
        assert wait_until(lambda: not panel._release_pending and panel.dragging)
        panel._place_gizmo()  # a render's snap while the drag holds the gizmo: refused
        np.testing.assert_allclose(panel.gizmo.position, T1[:3, 3], atol=1e-12)
    finally:
        panel._busy.release()
    client.drag_update("/pendant/jog/gizmo", tuple(matrix_to_quat(T2)), tuple(T2[:3, 3]))
    assert wait_until(lambda: np.allclose(fk(robot, session.state.snapshot().q[0])[:3, 3], T2[:3, 3], atol=1e-9))
    assert panel.dragging  # still dragging: the first drag's release was dropped by the second's start
    np.testing.assert_allclose(panel.gizmo.position, T2[:3, 3], atol=1e-12)
    client.drag_end("/pendant/jog/gizmo")
    assert wait_until(lambda: not panel.dragging)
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


def test_solutions_show_labels_joint_values_units_and_the_limit_breakers(tmp_path) -> None:
    """Issue #18 item 10 / #21 on a real server: every Puma solution of a target with its configuration label, its
    joint values in degrees and its distance with a unit; the solutions past a limit listed apart with the joint
    named; Go moves to the chosen one; ghosts are one translucent robot per solution; the readout names the
    configuration."""
    import re

    from app.kinematics import configuration, ik_solutions
    from app.kinematics.transforms import matrix_to_rpy

    from .conftest import ROBOTS

    s = PendantServer([ROBOTS], port=0, watch=False, default="puma560.yaml")
    try:
        client, session = connect(s)
        robot = session.snapshot.scene.robots[0].robot
        panel = jog_panel(session)
        q_goal = np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0])
        T = fk(robot, q_goal)
        panel.target_xyz.value = tuple(float(x) for x in T[:3, 3])  # the Puma's file is in metres
        panel.target_rpy.value = tuple(float(x) for x in np.degrees(matrix_to_rpy(T)))
        client.click(client.find_gui("Solve"))
        assert wait_until(lambda: len(panel.solutions) >= 2)
        q_home = np.asarray(robot.home)
        expected = ik_solutions(robot, panel._target(), q_current=q_home)
        assert [x.config for x in panel.solutions] == [x.config for x in expected]
        # the dropdown: one option a solution, label and distance with its unit
        options = panel.view.pick.options
        assert len(options) == len(expected.solutions)
        first = expected.solutions[0]
        dq = np.degrees(np.linalg.norm(first.q - q_home))
        assert options[0] == f"#1 {first.config} · Δ {dq:.2f}°"
        # the table: every solution's joint values in degrees, then the ones past a limit with the joint named
        table = panel.view.table.content
        for k, x in enumerate(expected.solutions):
            assert f"#{k + 1} {x.config}" in table
            assert ", ".join(f"{v:.2f}°" for v in np.degrees(x.q)) in table
        assert expected.outside_limits and f"Outside the joint limits ({len(expected.outside_limits)}):" in table
        for x in expected.outside_limits:  # "q4 at -144.4°, limit -110°": the table has "q4 at -144.39°, ..."
            joint = x.limit.split(" at ")[0]
            assert re.search(rf"{joint} at -?\d+\.\d\d°, limit -?\d+\.\d\d°", table)
        # ghosts: one translucent mesh a solution, gone when the toggle is off
        panel.view.ghosts.value = True
        meshes = [h for h in panel.view._ghost_handles if type(h).__name__ == "MeshHandle"]
        assert len(meshes) == len(expected.solutions)
        assert all(h.opacity == pytest.approx(0.3) for h in meshes)
        panel.view.ghosts.value = False
        assert not panel.view._ghost_handles
        # Go to the last solution; the readout then names its configuration
        last = options[-1]
        panel.view.pick.value = last
        client.click(client.find_gui("Go"))
        goal = expected.solutions[-1].q
        assert wait_until(lambda: np.allclose(session.state.snapshot().q[0], goal, atol=1e-9))
        label = configuration(robot, goal).label
        assert client.wait_for(
            lambda: any(
                f"<td>configuration</td><td>{label}</td>" in str(p.get("content", "")) for p in client.gui.values()
            )
        )
        client.close()
    finally:
        s.stop()
