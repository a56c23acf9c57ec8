"""Cartesian jogging: ±X ±Y ±Z ±Rx ±Ry ±Rz steps in the world, base or tool frame, press-and-hold at the robot's
v_max / w_max scaled by a speed override, a drag gizmo on the tool, a typed target with its alternative solutions,
and the singularity warning. All motion comes from app.kinematics.jog and app.kinematics.ik.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Sequence

import numpy as np
import viser

from app.kinematics import Robot, fk
from app.kinematics.ik import IKResult, ik, ik_solutions
from app.kinematics.ik_analytic import Solution
from app.kinematics.jog import AXES, FRAMES, WARN_RATIO, cartesian_step, follow, manipulability_ratio, movable_axes
from app.kinematics.transforms import homogeneous, matrix_to_quat, matrix_to_rpy, quat_to_matrix, rpy_to_matrix

from ..scene import PALETTE
from ..state import Snapshot
from .base import ANGLE_DIGITS, LENGTH_DIGITS, Panel, finite_in, option_key, show
from .solutions import SolutionsView

LINEAR_STEPS_MM = ("0.1", "1", "10")
ANGULAR_STEPS_DEG = ("0.1", "1", "10")
HOLD_HZ = 20.0
AXIS_LABELS = ("X", "Y", "Z", "Rx", "Ry", "Rz")


class JogPanel(Panel):
    needs_joints = True

    def build(self, snap: Snapshot) -> None:
        self.robots: list[Robot] = [] if snap.scene is None else [sr.robot for sr in snap.scene.robots]
        if not self.robots or self.session.read_only:
            self.robots = []
            return
        tr, gui = self.tr, self.gui
        self._busy = threading.Lock()
        # the drag's flags, the snap of the gizmo onto the tool and the read of a dragged pose: a snap from a worker
        # (a render's refresh, an earlier drag's release) must never land between viser storing the pose a browser
        # sent and the callback reading it, nor end a drag that has started since
        self._drag_lock = threading.Lock()
        self._last_hold = 0.0
        self.message = ""
        self.dragging = False
        self._target_pose: np.ndarray | None = None
        self._release_pending = False
        with self.add_folder(tr("jog.title")):
            self.robot_options = {sr.name: i for i, sr in enumerate(snap.scene.robots)} if snap.scene else {}
            self.robot_pick: viser.GuiDropdownHandle | None = None
            if len(self.robots) > 1:
                self.robot_pick = gui.add_dropdown(tr("jog.robot"), list(self.robot_options))
                self.robot_pick.on_update(lambda e: self.session.render())
            self.frame_options = {tr(f"jog.frame.{f}"): f for f in FRAMES}
            self.frame = gui.add_dropdown(tr("jog.frame"), list(self.frame_options), hint=tr("jog.frame_hint"))
            self.frame.on_update(lambda e: self.session.render())
            self.lin_step = gui.add_dropdown(tr("jog.linear_step"), LINEAR_STEPS_MM, initial_value="1")
            self.ang_step = gui.add_dropdown(tr("jog.angular_step"), ANGULAR_STEPS_DEG, initial_value="1")
            self.speed = gui.add_slider(
                tr("jog.speed"), min=1, max=100, step=1, initial_value=25, hint=tr("jog.speed_hint")
            )
            self.axis_buttons: dict[str, viser.GuiButtonGroupHandle] = {}
            for axis, label in zip(AXES, AXIS_LABELS):
                b = gui.add_button_group(label, ["−", "+"])
                b.on_click(lambda e, axis=axis: self._on_step(axis, e.target.value))
                self.axis_buttons[axis] = b
            self.hold_options = dict(zip(AXIS_LABELS, AXES))
            self.hold_axis = gui.add_dropdown(tr("jog.hold_axis"), AXIS_LABELS, hint=tr("jog.hold_hint"))
            minus = gui.add_button(tr("jog.hold_minus"))
            plus = gui.add_button(tr("jog.hold_plus"))
            minus.on_hold(lambda e: self._on_hold(-1.0), callback_hz=HOLD_HZ)
            plus.on_hold(lambda e: self._on_hold(+1.0), callback_hz=HOLD_HZ)
            self.status = gui.add_markdown("")
            self.drag = gui.add_checkbox(tr("jog.gizmo"), False, hint=tr("jog.gizmo_hint"))
            self.drag.on_update(lambda e: self._show_gizmo())
            with self.add_folder(tr("jog.target"), expand_by_default=False):
                r = self.robots[0]
                # steps (and so the decimals shown and typed) as base.LENGTH_DIGITS / ANGLE_DIGITS: viser took
                # a step of 1 from the zeros, which rounded every typed value to a whole mm and degree
                d = LENGTH_DIGITS.get(r.units.length, 4)
                self.target_xyz = gui.add_vector3(
                    tr("jog.target_xyz", unit=r.units.length), (0.0, 0.0, 0.0), step=10.0**-d
                )
                self.target_rpy = gui.add_vector3(
                    tr("jog.target_rpy"), (0.0, 0.0, 0.0), step=10.0 ** -ANGLE_DIGITS["deg"]
                )
                gui.add_button(tr("jog.target_here")).on_click(lambda e: self._fill_target())
                gui.add_button(tr("jog.solve")).on_click(lambda e: self._solve())
                self.view = SolutionsView(self)
                self.view.go.on_click(lambda e: self._go())
        self.gizmo: viser.TransformControlsHandle | None = None
        self._fill_target()

    # --- helpers ------------------------------------------------------------------------------------------------
    @property
    def index(self) -> int:
        if self.robot_pick is None:
            return 0
        return self.robot_options.get(self.robot_pick.value, 0)

    def _frame(self) -> str:
        return option_key(self.frame.value, self.frame_options) or "world"

    def _amount(self, axis: str, sign: float) -> float:
        """Step size in SI: mm -> m for x y z, degrees -> rad for rotations."""
        if axis in ("x", "y", "z"):
            step = float(self.lin_step.value) if self.lin_step.value in LINEAR_STEPS_MM else 1.0
            return sign * step * 1e-3
        step = float(self.ang_step.value) if self.ang_step.value in ANGULAR_STEPS_DEG else 1.0
        return sign * np.radians(step)

    @property
    def solutions(self) -> Sequence[Solution]:
        """The last Solve's solutions inside the limits, nearest the q it was solved from first."""
        return self.view.solutions if self.robots else ()

    def _q(self) -> np.ndarray:
        return np.array(self.session.state.snapshot().q[self.index])

    def _apply(self, code: str, reason: str, q: np.ndarray | None) -> None:
        self.message = "" if not code else self.tr(f"jog.fail.{code}", reason=reason)
        if q is not None:
            if not self.session.set_q(self.index, q) and self.session.refusal:  # it would end in contact
                self.message = "⛔ " + self.session.refusal
                self._place_gizmo()  # put the gizmo back on the tool
                self.session.render()
        else:
            self.session.render()

    # --- steps ----------------------------------------------------------------------------------------------------
    def _on_step(self, axis: str, value: object) -> None:
        if value not in ("−", "+"):
            return
        self._step(axis, self._amount(axis, 1.0 if value == "+" else -1.0))

    def _step(self, axis: str, amount: float) -> None:
        """One step from the current q. Steps are serialised: every click counts, in order."""
        with self._busy:
            robot = self.robots[self.index]
            res = cartesian_step(robot, self._q(), self._frame(), axis, amount)  # type: ignore[arg-type]
            self._apply(res.code, res.reason, res.q if res.success else None)

    def _on_hold(self, sign: float) -> None:
        """One tick of press-and-hold: move v · dt (or w · dt) with dt the wall-clock time since the last tick."""
        axis = option_key(self.hold_axis.value, self.hold_options)
        if axis is None:
            return
        now = time.monotonic()
        dt = min(now - self._last_hold, 2.0 / HOLD_HZ)
        self._last_hold = now
        if dt <= 0 or self._busy.locked():  # a tick while the last one is still solving: skip it (dt covers it)
            return
        pct = finite_in(self.speed.value, 1, 100) or 25.0
        robot = self.robots[self.index]
        rate = robot.v_max if axis in ("x", "y", "z") else robot.w_max
        self._step(axis, sign * rate * pct / 100.0 * dt)

    # --- gizmo ----------------------------------------------------------------------------------------------------
    def _show_gizmo(self) -> None:
        if self.drag.value is True and self.gizmo is None:
            robot = self.robots[self.index]
            size = float(np.linalg.norm(fk(robot, self._q())[:3, 3] - robot.base[:3, 3])) or 0.5
            self.gizmo = self.session.client.scene.add_transform_controls(
                "/pendant/jog/gizmo", scale=0.35 * max(size, 0.2), depth_test=False
            )
            self.gizmo.on_update(self._on_gizmo)
            self._place_gizmo()
        elif self.drag.value is not True and self.gizmo is not None:
            self.gizmo.remove()
            self.gizmo = None

    def _place_gizmo(self) -> None:
        """Put the gizmo on the tool, unless a drag holds it."""
        with self._drag_lock:
            if self.gizmo is None or self.dragging:
                return
            T = fk(self.robots[self.index], self._q())
            self.gizmo.position = T[:3, 3]
            self.gizmo.wxyz = matrix_to_quat(T)

    async def _on_gizmo(self, event: viser.TransformControlsEvent) -> None:
        """Drag start / update / end of the tool gizmo (viser reports all three through on_update).

        An async callback runs on viser's event loop in the order the browser sent the events, so the pose is read
        here (under the drag lock, which keeps snaps out), before a later event can change the handle; the solving
        happens on a worker thread.
        """
        gizmo = self.gizmo
        if gizmo is None:
            return
        with self._drag_lock:
            if event.phase == "start":
                self.dragging = True
                self._release_pending = False  # an earlier drag's release, not yet handled, must not end this one
                return
            if event.phase == "end":
                self._release_pending = True
                pose = None
            else:
                pose = np.asarray(gizmo.position, dtype=np.float64), np.asarray(gizmo.wxyz, dtype=np.float64)
        if pose is not None:
            pos, quat = pose
            if pos.shape != (3,) or quat.shape != (4,) or not (np.all(np.isfinite(pos)) and np.all(np.isfinite(quat))):
                return
            if np.linalg.norm(quat) < 1e-9:
                return
            self._target_pose = homogeneous(quat_to_matrix(quat), pos)
        await asyncio.get_running_loop().run_in_executor(None, self._drain)

    def _drain(self) -> None:
        """Solve the newest dragged pose, then (after a release) snap the gizmo back onto the tool. Coalescing:
        whoever holds the lock works until nothing is pending, so the robot ends at the last pose dragged to."""
        while (self._target_pose is not None or self._release_pending) and self._busy.acquire(blocking=False):
            try:
                while self._target_pose is not None:
                    T, self._target_pose = self._target_pose, None
                    res = follow(self.robots[self.index], T, self._q())
                    self._apply(res.code, res.reason, res.q)
                with self._drag_lock:
                    released, self._release_pending = self._release_pending, False
                    if released:
                        self.dragging = False
                if released:
                    self._place_gizmo()
            finally:
                self._busy.release()

    # --- typed target -----------------------------------------------------------------------------------------------
    def _fill_target(self) -> None:
        robot = self.robots[self.index]
        T = fk(robot, self._q())
        d = LENGTH_DIGITS.get(robot.units.length, 4)  # what the narrow boxes can show (base.LENGTH_DIGITS)
        x, y, z = (float(v) for v in (T[:3, 3] / robot.units.length_scale).round(d))
        r, p, w = (float(v) + 0.0 for v in np.degrees(matrix_to_rpy(T)).round(ANGLE_DIGITS["deg"]))
        self.target_xyz.value = (x, y, z)
        self.target_rpy.value = (r, p, w)

    def _target(self) -> np.ndarray | None:
        robot = self.robots[self.index]
        xyz = [finite_in(v, -1e6, 1e6) for v in self.target_xyz.value]
        rpy = [finite_in(v, -360, 360) for v in self.target_rpy.value]
        if any(v is None for v in (*xyz, *rpy)) or len(xyz) != 3 or len(rpy) != 3:
            return None
        return homogeneous(
            rpy_to_matrix(np.radians(np.array(rpy, dtype=float))), np.array(xyz, dtype=float) * robot.units.length_scale
        )

    def _solve(self) -> None:
        T = self._target()
        if T is None:
            self._apply("bad_target", "", None)
            return
        robot = self.robots[self.index]
        q = self._q()
        result = ik_solutions(robot, T, q_current=q)
        view = self.session.view
        color = view.robots[self.index].color if view is not None else PALETTE[0]  # the colour the scene draws it in
        self.view.show(robot, result, q, color)
        if not result.solutions:
            res = ik(robot, T, q0=q)
            assert isinstance(res, IKResult)
            self._apply("unreachable", res.reason, None)
            return
        self._apply("", "", None)

    def _go(self) -> None:
        if not self.solutions:
            self._solve()
        s = self.view.chosen() if self.robots else None
        if s is not None:
            self._apply("", "", s.q)

    # --- refresh ----------------------------------------------------------------------------------------------------
    def refresh(self, snap: Snapshot) -> None:
        if not self.robots or self.index >= len(snap.q):
            return
        robot, q = self.robots[self.index], snap.q[self.index]
        frame = self._frame()
        ratio = manipulability_ratio(robot, q, known=snap.measures(self.index)[0])
        warning = f"{ratio:.1%}" if ratio < WARN_RATIO else None
        # what the panel shows depends on q only through the warning, unless the axes are the tool's or a gizmo follows
        moving = frame == "tool" or self.gizmo is not None
        shown = (self.index, frame, q.tobytes() if moving else None, warning, self.message, self.dragging)
        if not self.fresh("shown", shown):
            return
        # viser cannot disable a button group: axes the mask cannot move are hidden and named in the status instead
        fixed = []
        allowed = movable_axes(robot, q, frame)  # type: ignore[arg-type]
        for b, label, ok in zip(self.axis_buttons.values(), AXIS_LABELS, allowed):
            show(b, visible=ok)
            if not ok:
                fixed.append(label)
        lines = [self.tr("jog.fixed_axes", axes=", ".join(fixed))] if fixed else []
        if warning is not None:
            lines.append("⚠ " + self.tr("jog.singular", ratio=warning))
        if self.message:
            lines.append(self.message)
        show(self.status, "\n\n".join(lines))
        self._place_gizmo()

    def close(self) -> None:
        self.gizmo = None
        if self.robots:
            self.view.clear_ghosts()
