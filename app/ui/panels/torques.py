"""The Readout's dynamics: a gravity-torque bar per joint, the payload, and the "fall" demonstration.

At the current pose each joint's holding torque gravload(q, payload) is shown in N·m (N for a prismatic joint) and,
where the robot file gives tau_max, as a share of it (red beyond 100 %); without tau_max the bars compare the joints
with each other. The payload (mass [kg], offset in the tool frame in the file's length unit) is the tab's, kept in
session.panel_state so the Playback's τ(t) plots use it too. "Release brakes" integrates the unforced, frictionless
arm (app.kinematics.dynamics.fall, RK4) from the current pose for FALL_SECONDS and hands it to Playback, which plays
it like a program; the fall ends early where a joint reaches its limit (the stop would be hit there).
"""

from __future__ import annotations

import asyncio
import html
from typing import TYPE_CHECKING, Any

import numpy as np
import viser

from app.kinematics import Robot
from app.kinematics.dynamics import Payload, fall, gravload
from app.robotfile.plan import Segment, Trajectory

from ..state import Snapshot
from .base import finite_in, show
from .payload import PAYLOAD_KEY, tab_payload

if TYPE_CHECKING:
    from .base import Panel

MAX_PAYLOAD_KG = 1000.0
MAX_OFFSET_M = 10.0
FALL_SECONDS = 3.0
FALL_DT = 1e-3  # RK4 step [s]: the energy error of a 3 s Puma fall stays below 1e-6 J
FALL_EVERY = 10  # keep every 10th step: 100 samples per second to play


def bars_html(robot: Robot, tau: np.ndarray, tr: Any) -> str:
    """One row per joint: name, a bar (share of tau_max, or of the largest |tau| without limits), value and share."""
    limits = robot.tau_max
    biggest = max(float(np.max(np.abs(tau))), 1e-12)
    rows = []
    for name, t, lim, rev in zip(robot.joint_names, tau.tolist(), limits.tolist(), robot.is_revolute, strict=True):
        unit = "N·m" if rev else "N"
        t = 0.0 if abs(t) < 1e-9 else t  # rounding noise (1e-16) is not a torque to show
        if np.isfinite(lim):
            share = abs(t) / lim
            over = share > 1.0
            text = f"{t:+.3g} {unit} ({100 * share:.0f} %)"
        else:
            share, over = abs(t) / biggest, False
            text = f"{t:+.3g} {unit}"
        color = "#dc2626" if over else "#2563eb"
        width = min(share, 1.0) * 100
        title = html.escape(tr("readout.torque_over") if over else "")
        rows.append(
            f'<tr title="{title}"><td>{html.escape(name)}</td><td style="width:45%">'
            f'<div style="background:#e5e7eb;height:8px"><div style="background:{color};height:8px;width:{width:.1f}%">'
            f'</div></div></td><td style="color:{color if over else "inherit"}">{html.escape(text)}</td></tr>'
        )
    return f'<div class="pendant-readout"><b>{html.escape(robot.name)}</b> — {html.escape(tr("readout.torques"))}' + (
        f"<table>{''.join(rows)}</table></div>"
    )


class TorqueView:
    """The dynamics widgets inside the Readout folder of one tab (built by ReadoutPanel)."""

    def __init__(self, panel: Panel, snap: Snapshot) -> None:
        self.panel = panel
        self.tr = panel.tr
        self.items: list[tuple[int, Robot, viser.GuiHtmlHandle]] = []
        scene = snap.scene
        assert scene is not None
        gui = panel.gui
        dyn = [(i, sr.robot) for i, sr in enumerate(scene.robots) if sr.robot.has_dynamics and sr.robot.n > 0]
        if not dyn:
            names = ", ".join(sr.robot.name for sr in scene.robots if sr.robot.n > 0)
            gui.add_markdown(html.escape(self.tr("readout.no_dynamics", names=names)))
            return
        saved = tab_payload(panel)
        length = dyn[0][1].units
        with panel.add_folder(self.tr("readout.dynamics")):
            for i, robot in dyn:
                self.items.append((i, robot, gui.add_html("")))
            self.mass = gui.add_number(
                self.tr("readout.payload_mass"), saved[0] if saved else 0.0, min=0.0, max=MAX_PAYLOAD_KG, step=0.1
            )
            offset = (np.asarray(saved[1]) / length.length_scale).tolist() if saved else [0.0, 0.0, 0.0]
            self.offset = gui.add_vector3(
                self.tr("readout.payload_offset", unit=length.length), (offset[0], offset[1], offset[2])
            )
            self.mass.on_update(self._on_payload)
            self.offset.on_update(self._on_payload)
            self.fall_button = gui.add_button(self.tr("readout.fall"), hint=self.tr("readout.fall_hint"))
            self.fall_button.on_click(self._on_fall)
            self.status = gui.add_markdown("")
        self._length_scale = length.length_scale

    # --- payload ----------------------------------------------------------------------------------------------------
    async def _on_payload(self, event: viser.GuiEvent) -> None:
        """Browser values are untrusted: a mass outside [0, MAX_PAYLOAD_KG] or a non-finite offset is refused (the
        widgets are put back to what is in use).

        Async, so it runs on viser's event loop in the order the values arrived: on the thread pool a refused value's
        put-back could run after a later valid value had reached the widget, and overwrite it (CI, 2026-12-17). The
        bars are redrawn on a worker thread."""
        m = finite_in(self.mass.value, -1.0, MAX_PAYLOAD_KG + 1.0)
        raw = self.offset.value
        limit = MAX_OFFSET_M / self._length_scale
        xyz = [finite_in(v, -limit, limit) for v in raw] if isinstance(raw, (tuple, list)) and len(raw) == 3 else None
        current = tab_payload(self.panel)
        if m is None or not 0.0 <= m <= MAX_PAYLOAD_KG or xyz is None or any(v is None for v in xyz):
            self._put_back(current)
            return
        clamped = [float(v) for v in xyz if v is not None]
        self.panel.session.panel_state[PAYLOAD_KEY] = (m, np.array(clamped) * self._length_scale)
        if [float(v) for v in raw] != clamped:  # clamped: show what is used (its echo then matches)
            self.offset.value = (clamped[0], clamped[1], clamped[2])
        snap = self.panel.session.state.snapshot()
        await asyncio.get_running_loop().run_in_executor(None, lambda: self.refresh(snap, force=True))

    def _put_back(self, current: Payload | None) -> None:
        self.mass.value = float(current[0]) if current else 0.0
        off = (np.asarray(current[1]) / self._length_scale).tolist() if current else [0.0, 0.0, 0.0]
        self.offset.value = (off[0], off[1], off[2])

    # --- bars -------------------------------------------------------------------------------------------------------
    def refresh(self, snap: Snapshot, force: bool = False) -> None:
        payload = tab_payload(self.panel)
        key = None if payload is None else (payload[0], tuple(np.asarray(payload[1]).tolist()))
        for i, robot, widget in self.items:
            q = snap.q[i]
            changed = self.panel.fresh(("torque", i), (q.tobytes(), key))
            if not (changed or force):
                continue
            show(widget, bars_html(robot, gravload(robot, q, payload=payload), self.tr))

    # --- the fall ---------------------------------------------------------------------------------------------------
    def _on_fall(self, event: viser.GuiEvent) -> None:
        if self.panel.session.read_only or not self.items:
            return
        index, robot, _ = self.items[0]
        q0 = np.array(self.panel.session.state.snapshot().q[index])
        traj, stop, drift = fall_trajectory(robot, q0, tab_payload(self.panel))
        from .playback import PlaybackPanel  # playback imports nothing of this module (the payload is payload.py's)

        params = {"seconds": f"{traj.duration:.2f}", "drift": f"{drift:.1e}"}
        text = self.tr("readout.fall_limit", joint=stop, **params) if stop else self.tr("readout.fall_done", **params)
        self.status.content = html.escape(text)
        self.panel.session.panel(PlaybackPanel).play_trajectory(self.tr("readout.fall_name"), traj, index)


def fall_trajectory(robot: Robot, q0: np.ndarray, payload: Payload | None) -> tuple[Trajectory, str | None, float]:
    """The brakes released at q0: fall() for FALL_SECONDS, cut at the first sample past a joint limit; (trajectory,
    name of the joint that reached its limit or None, the energy drift [J] of what is kept)."""
    res = fall(robot, q0, FALL_SECONDS, FALL_DT, payload=payload, every=FALL_EVERY)
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    outside = np.flatnonzero(np.any((res.q < lo) | (res.q > hi), axis=1))
    end = int(outside[0]) if outside.size else res.t.shape[0]
    end = max(end, 2)
    stop = None
    if outside.size:
        j = int(np.flatnonzero((res.q[outside[0]] < lo) | (res.q[outside[0]] > hi))[0])
        stop = robot.joint_names[j]
    q = np.clip(res.q[:end], lo, hi)
    seg = Segment(0, "fall", "", 0.0, float(res.t[end - 1]), float(res.t[end - 1]), 0, end - 1)
    drift = float(np.max(np.abs(res.energy[:end] - res.energy[0])))
    return Trajectory(res.t[:end], q, res.qd[:end], res.qdd[:end], (seg,)), stop, drift
