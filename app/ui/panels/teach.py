"""The teach panel: one slider per joint in the file's units, ± step buttons, Home / Zero / Random / named poses.

The toolbox's teach(): sliders bounded by qlim; a joint within 5% of its range from a limit is flagged, unless it
rests at its home value (a SCARA's quill retracted at 0 mm is where its file puts it, not a warning).
"Fine sliders" narrows every slider to ±10° (±10 mm) around its value: a full-range slider is ~3° a pixel on the
default panel width, the fine one ~0.15°; the window follows when the value leaves it (± steps, poses, IK).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Coroutine
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import numpy as np
import viser
from viser._messages import GuiSliderMark

from app.collision import world as collision_world
from app.kinematics import Robot
from app.kinematics.mask import sampling_range

from ..state import Snapshot
from .base import Panel, finite_in, mirror, option_key, show

STEPS = ("0.1", "1", "10")
NEAR_LIMIT = 0.05  # fraction of a joint's range that counts as "near its limit"
CONTINUOUS_SPAN = np.pi  # sliders of a continuous joint show ±180°
FINE_SPAN_DEG = 10.0  # half-width of a fine slider of a revolute joint (°)
FINE_SPAN_MM = 10.0  # and of a prismatic one (mm)
FINE_STEPS = 200  # a fine slider's step is its width / FINE_STEPS (0.1° for ±10°)
RANDOM_TRIES = 200  # draws Random makes for a pose in which nothing touches (Refuse collisions on)


def slider_range(robot: Robot) -> np.ndarray:
    """(n, 2) slider bounds in file units: qlim, with continuous joints shown as ±180°."""
    lim = np.array(robot.qlim, dtype=np.float64)
    lim = np.where(np.isfinite(lim), lim, np.array([-CONTINUOUS_SPAN, CONTINUOUS_SPAN]))
    return robot.to_file_units(lim.T).T


def near_limits(robot: Robot, q: np.ndarray) -> list[str]:
    """Names of the joints within NEAR_LIMIT of their range from a (finite) limit and away from their home value;
    q (n,) [rad | m]. A joint at home is not flagged even where home is at a limit: the file puts it there."""
    below, above = _limit_bands(robot)
    near = ((q <= below) | (q >= above)) & (np.abs(q - robot.home) > 1e-9)
    return [robot.joint_names[i] for i in np.flatnonzero(near)]


def fine_span(robot: Robot) -> np.ndarray:
    """(n,) half-width of a fine slider in file units: FINE_SPAN_DEG for a revolute joint, FINE_SPAN_MM for a
    prismatic one, converted to the file's unit."""
    si = np.where(robot.is_revolute, np.radians(FINE_SPAN_DEG), FINE_SPAN_MM / 1000.0)
    return robot.to_file_units(si)


def fine_window(value: float, span: float, lo: float, hi: float) -> tuple[float, float]:
    """The fine slider's [min, max] (file units): value ± span, shifted (not shrunk) to stay inside [lo, hi]."""
    if hi - lo <= 2 * span:
        return lo, hi
    a = min(max(value - span, lo), hi - 2 * span)
    return a, a + 2 * span


@lru_cache(maxsize=64)
def _limit_bands(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """(n,) each: a coordinate at or below the first, or at or above the second, is near a limit (±inf where the
    joint is continuous). Computed once per robot: the teach panel asks on every slider message."""
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    span = hi - lo
    finite = np.isfinite(span)
    margin = NEAR_LIMIT * np.where(finite, span, 0.0)
    return np.where(finite, lo + margin, -np.inf), np.where(finite, hi - margin, np.inf)


@dataclass
class RobotSliders:
    """One robot's sliders; full: (n, 2) their full ranges and steps (n,) in file units."""

    robot: Robot
    sliders: list[viser.GuiSliderHandle]
    steps: list[viser.GuiButtonGroupHandle]
    limits: viser.GuiMarkdownHandle
    full: np.ndarray
    step: list[float]


class TeachPanel(Panel):
    needs_joints = True

    def build(self, snap: Snapshot) -> None:
        self.groups: list[RobotSliders] = []
        if snap.scene is None:
            return
        tr, gui = self.tr, self.gui
        self.rng = np.random.default_rng()
        self.folder = self.add_folder(tr("teach.title"))
        with self.folder:
            self.step = gui.add_dropdown(tr("teach.step"), STEPS, initial_value="1", hint=tr("teach.step_hint"))
            self.step.on_update(self._on_step_choice)
            self.refuse = gui.add_checkbox(
                tr("collision.refuse"),
                self.session.refuse_collisions,
                hint=tr("collision.refuse_hint"),
                disabled=self.session.read_only,
            )
            self.refuse.on_update(self._on_refuse)
            self.fine = gui.add_checkbox(tr("teach.fine"), self._fine_on(), hint=tr("teach.fine_hint"))
            self.fine.on_update(self._on_fine)
            self.notice = gui.add_markdown("", visible=False)
            several = len(snap.scene.robots) > 1
            for i, sr in enumerate(snap.scene.robots):
                if several:
                    with self.add_folder(sr.name):
                        self.groups.append(self._robot_group(i, sr.robot, snap.q[i]))
                else:
                    self.groups.append(self._robot_group(i, sr.robot, snap.q[i]))
            buttons = gui.add_button_group(tr("teach.pose"), [tr("teach.home"), tr("teach.zero"), tr("teach.random")])
            self.pose_buttons = {tr("teach.home"): "home", tr("teach.zero"): "zero", tr("teach.random"): "random"}
            buttons.on_click(self._on_pose_button)
            names = sorted({name for sr in snap.scene.robots for name, _ in sr.robot.poses})
            self.named: viser.GuiDropdownHandle | None = None
            if names:
                self.named_options = {n: n for n in names}
                self.named = gui.add_dropdown(tr("teach.named"), names, initial_value=names[0])
                gui.add_button(tr("teach.go")).on_click(self._on_named)

    def _robot_group(self, i: int, robot: Robot, q: np.ndarray) -> RobotSliders:
        tr, gui = self.tr, self.gui
        rng = slider_range(robot)
        qf = robot.to_file_units(q)
        sliders, steps, step_sizes = [], [], []
        for j, joint in enumerate(robot.active_joints):
            unit = robot.units.angle if joint.is_revolute else robot.units.length
            unit = "°" if unit == "deg" else unit
            kind = tr("teach.revolute") if joint.is_revolute else tr("teach.prismatic")
            # viser fixes the number box's decimals once, from the values a slider is made with: a limit or a value
            # converted to degrees (30.000000000000004) gave it 7 decimals, and the box showed "30.0000(". Limits
            # lose the conversion's noise, the first value is shown to the step; later values show to the step too.
            lo, hi = round(float(rng[j, 0]), 9), round(float(rng[j, 1]), 9)
            step = 0.1 if joint.is_revolute or robot.units.length != "m" else 0.001
            first = min(max(round(float(qf[j]), round(-math.log10(step))), lo), hi)
            s = gui.add_slider(
                f"{joint.name} ({kind}, {unit})",
                min=lo,
                max=hi,
                step=step,
                marks=((lo, f"{lo:.4g}"), (hi, f"{hi:.4g}")),
                initial_value=first,
                hint=tr("teach.slider_hint", lo=f"{lo:g}", hi=f"{hi:g}"),
                disabled=self.session.read_only,
            )
            s.on_update(self._slider_callback(i, j))
            b = gui.add_button_group(" ", ["−", "+"], visible=not self.session.read_only)
            b.on_click(lambda ev, i=i, j=j: self._on_step(i, j, ev))
            sliders.append(s)
            steps.append(b)
            step_sizes.append(step)
        limits = gui.add_markdown("", visible=False)
        return RobotSliders(robot, sliders, steps, limits, rng, step_sizes)

    # --- browser events (untrusted values) ------------------------------------------------------------------------
    def _current(self, i: int) -> np.ndarray:
        return np.array(self.session.snapshot.q[i]) if i < len(self.session.snapshot.q) else np.zeros(0)

    def _slider_callback(self, i: int, j: int) -> Callable[[viser.GuiEvent], Coroutine[Any, Any, None]]:
        """The slider's callback as a coroutine: viser runs it on its event loop, the thread that also sends the
        answer, instead of handing it to one of its 32 worker threads. A slider update costs about a millisecond; with
        a classroom dragging, workers woken for each one spent as long waiting for the interpreter lock as computing
        (measured by benchmarks/load_test.py: 30 tabs at 10 Hz, run-queue wait 75% of the server's CPU time → 2%)."""

        async def on_update(event: viser.GuiEvent) -> None:
            self._on_slider(i, j, event)

        return on_update

    def _on_slider(self, i: int, j: int, event: viser.GuiEvent) -> None:
        if event.client is None:
            # our own refresh (or clamp) set the value: echoing it back could overwrite a newer state with it
            return
        g = self.groups[i]
        s = g.sliders[j]
        v = finite_in(s.value, s.min, s.max)
        q = self.session.state.snapshot().q[i].copy()
        if v is None or self.session.read_only:  # NaN, inf, not a number, or a watcher's: refused, slider put back
            s.value = float(g.robot.to_file_units(q)[j])
            return
        if v != s.value:
            s.value = v  # clamped into the limits (shown back to the browser)
        v_si = v * float(g.robot.q_scale[j])
        if abs(v_si - q[j]) <= 1e-12:
            return
        if not self.session.set_joint(i, j, v_si):  # refused (it would end in contact): the slider goes back
            s.value = float(g.robot.to_file_units(self.session.state.snapshot().q[i])[j])

    def _on_step(self, i: int, j: int, event: viser.GuiEvent) -> None:
        value = event.target.value
        if value not in ("−", "+"):
            return
        step = float(self.step.value) if self.step.value in STEPS else 1.0
        g = self.groups[i]
        self.session.set_joint(i, j, (step if value == "+" else -step) * float(g.robot.q_scale[j]), relative=True)

    def _on_refuse(self, event: viser.GuiEvent) -> None:
        if not isinstance(self.refuse.value, bool) or self.session.read_only:  # untrusted: put back what we hold
            self.refuse.value = self.session.refuse_collisions
            return
        self.session.refuse_collisions = self.refuse.value
        if not self.refuse.value:
            self.session.refusal = ""
        self.session.render()

    def _fine_on(self) -> bool:
        return bool(self.session.panel_state.get("teach.fine", False))  # kept across rebuilds of the tab

    def _on_fine(self, event: viser.GuiEvent) -> None:
        if not isinstance(self.fine.value, bool):  # untrusted: put back what we hold
            self.fine.value = self._fine_on()
            return
        self.session.panel_state["teach.fine"] = self.fine.value
        self._drawn.clear()  # every slider's range changes: bring each one to the state again
        self.refresh(self.session.snapshot)

    def _fit_window(self, g: RobotSliders, j: int, value: float) -> None:
        """Put slider j's range to the full range, or in fine mode to a window around `value` when the value is
        outside the window, or at its edge and put there by something other than this slider (a slider dragged to
        its edge keeps its window: moving it under the pointer would run on to the limit)."""
        s, (lo, hi) = g.sliders[j], (float(g.full[j, 0]), float(g.full[j, 1]))
        if self._fine_on():
            span = float(fine_span(g.robot)[j])
            windowed = (s.min, s.max) != (lo, hi) or hi - lo <= 2 * span
            inside = s.min < value < s.max or (s.min <= value <= s.max and s.value == value)
            if windowed and inside:
                return
            a, b = fine_window(value, span, lo, hi)
            step = 2 * span / FINE_STEPS
        else:
            if (s.min, s.max) == (lo, hi):
                return
            a, b, step = lo, hi, g.step[j]
        s.min, s.max, s.step = a, b, step
        # viser has no public setter for a slider's marks; its `_marks` prop is synced like the others. The end
        # labels must follow the range, or the full range's labels sit outside the narrowed track.
        s._marks = (GuiSliderMark(value=a, label=f"{a:.4g}"), GuiSliderMark(value=b, label=f"{b:.4g}"))

    def _on_step_choice(self, event: viser.GuiEvent) -> None:
        if self.step.value not in STEPS:
            self.step.value = "1"

    def _on_pose_button(self, event: viser.GuiEvent) -> None:
        which = option_key(event.target.value, self.pose_buttons)
        if which is None:
            return
        if which != "random":
            qs = [np.array(g.robot.pose(which)) for g in self.groups]
            self.session.set_all(qs, check=False)  # a stored pose is shown as it is (contacts in red)
            return
        drawn = self._random_pose()
        if drawn is None:
            self.session.refusal = self.session.tr("teach.random_none", tries=RANDOM_TRIES)
            self.session.render()
        else:
            self.session.set_all(drawn)  # nothing touches in it: taken, and an earlier refusal cleared

    def _random_pose(self) -> list[np.ndarray] | None:
        """One q per robot, uniform inside the limits (±π where a revolute joint has none); with Refuse collisions on,
        the first of up to RANDOM_TRIES draws in which nothing touches (None if every draw does)."""
        snap = self.session.state.snapshot()
        world = collision_world(snap.scene) if self.session.refuse_collisions and snap.scene is not None else None
        ranges = [sampling_range(g.robot.qlim) for g in self.groups]
        for _ in range(RANDOM_TRIES):
            qs = [self.rng.uniform(lim[:, 0], lim[:, 1]) for lim in ranges]
            if world is None or not world.in_collision(qs):
                return qs
        return None

    def _on_named(self, event: viser.GuiEvent) -> None:
        if self.named is None:
            return
        name = option_key(self.named.value, self.named_options)
        if name is None:
            return
        snap = self.session.state.snapshot()
        qs = []
        for g, q in zip(self.groups, snap.q):
            poses = dict(g.robot.poses)
            qs.append(np.array(poses[name]) if name in poses else q)
        self.session.set_all(qs, check=False)  # a stored or random pose is shown as it is (contacts in red)

    # --- refresh --------------------------------------------------------------------------------------------------
    def refresh(self, snap: Snapshot) -> None:
        if not self.groups:
            return
        refusal = self.session.refusal
        if self.fresh("refusal", refusal):
            show(self.notice, "⛔ " + refusal if refusal else None, bool(refusal))
        for i, (g, q) in enumerate(zip(self.groups, snap.q)):
            moved = False
            for j, (s, v) in enumerate(zip(g.sliders, g.robot.to_file_units(q).tolist())):
                if self.fresh((i, j), v):
                    self._fit_window(g, j, v)
                    mirror(s, min(max(v, s.min), s.max), snap)
                    moved = True
            if not moved:
                continue
            near = near_limits(g.robot, q)
            show(g.limits, "⚠ " + self.tr("teach.near_limit", joints=", ".join(near)) if near else None, bool(near))
