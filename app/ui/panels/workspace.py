"""The workspace panel: sample a robot's workspace on a worker thread and stream the point cloud into this tab's scene.

Widgets: sample count (presets 1k … 2M), colour by height / manipulability / joint-limit distance, point size,
show/hide, which robot (scenes), Compute / Cancel with a progress bar, a slab cross-section, a "reachable?" readout
for a typed target, PLY / CSV download, and the cloud's statistics.

Threads. Compute starts one worker thread (at most one a tab). app.kinematics.workspace calls back after every chunk;
the worker keeps the chunk's share of an evenly spread subsample of at most MAX_POINTS points and sends what it has
gathered as a new point cloud node every FLUSH_INTERVAL seconds (the first chunk at once), so the browser sees the cloud
grow and no point is sent twice. Cancel stops the worker at the next chunk boundary and keeps what it computed;
closing the panel (another robot, the tab leaving) stops it the same way and drops the nodes, freeing the thread and
its arrays. Redraws (slice, colour), downloads and the reachability readout run on their own threads: a callback never
waits for numpy on a million points.

State that outlives a language switch (the settings, the finished clouds and their scene nodes) is a WorkspaceStore in
session.panel_state["workspace"]; the rebuilt panel reattaches to it, so the cloud stays on screen. A computation
running during a language switch is picked up by the new panel too.

"Reachable?" criterion: the target is in the cloud when the cubic voxel holding it, on the grid the volume estimate uses
(side h = the statistics' resolution, aligned on the cloud's bounding-box minimum), holds at least one sample; the
distance to the nearest sample is shown beside it. Sampling misses some voxels near the boundary, so "not in the
cloud" within ~h of the cloud's surface is not proof; the IK line (a position-only solve: the robot's task mask with the
rotation rows off) decides those.

Lengths in the widgets are in the file units of the scene's first robot (a scene's robots normally share them).
"""

from __future__ import annotations

import itertools
import re
import sys
import threading
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np
import viser

from app.cloudio import csv_bytes, ply_bytes
from app.colors import colorize, robust_limits
from app.kinematics import Robot, WorkspaceCancelled, WorkspaceCloud, WorkspaceStats, fk, ik, workspace, workspace_stats
from app.kinematics.cloud import VoxelOccupancy, even_subsample, nearest_distance, slab_mask

from ..state import Snapshot
from .base import Panel, finite_in, option_key

SAMPLE_PRESETS: dict[str, int] = {"1k": 1_000, "10k": 10_000, "100k": 100_000, "1M": 1_000_000, "2M": 2_000_000}
DEFAULT_SAMPLES = "100k"
COLOR_KEYS: tuple[str, ...] = ("height", "manipulability", "limit_distance")
CHEAP_VALUES: tuple[str, ...] = ("height", "limit_distance")  # always computed; manipulability (~2 s/M) on request
AXES: tuple[str, ...] = ("X", "Y", "Z")
MAX_POINTS = 1_000_000  # points sent to one browser (~9 MB as float16 + uint8 colours)
FLUSH_INTERVAL = 0.2  # [s] between streamed point cloud nodes
CHUNK = 65536  # samples per workspace() step: the unit of progress, cancellation and streaming
SEED = 0
POINT_SIZE_M = (0.0005, 0.05)  # point size slider range [m]
ROOT = "/pendant/workspace"
IK_POSITION_ROWS = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0])

# The clock the streaming cadence is measured with (tests may replace it).
clock: Callable[[], float] = time.monotonic

_ids = itertools.count()


def _log(what: str, e: BaseException) -> None:
    print(f"pendant: workspace panel: {what}: {type(e).__name__}: {e}", file=sys.stderr)


def _remove(handle: viser.SceneNodeHandle) -> None:
    if not handle._impl.removed:  # a scene reset may have removed it already (viser warns on a second removal)
        handle.remove()


def safe_filename(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", name).strip("._") or "robot"


class Coalescer:
    """Run fn on a daemon thread; requests that arrive while it runs make it run once more afterwards."""

    def __init__(self, fn: Callable[[], None], name: str) -> None:
        self._fn, self._name = fn, name
        self._lock = threading.Lock()
        self._running = False
        self._again = False

    def request(self) -> None:
        with self._lock:
            if self._running:
                self._again = True
                return
            self._running = True
        threading.Thread(target=self._loop, name=self._name, daemon=True).start()

    def _loop(self) -> None:
        while True:
            try:
                self._fn()
            except Exception as e:  # a dead helper thread would silently stop redraws
                _log(self._name, e)
            with self._lock:
                if not self._again:
                    self._running = False
                    return
                self._again = False


@dataclass
class Settings:
    """What the widgets chose (stable keys, not labels). Lengths in file units of the first robot; the first panel
    built on a store sizes point_size, slice_half and target to the robot (`sized`)."""

    samples: str = DEFAULT_SAMPLES
    color: str = "height"
    point_size: float = 4.0
    visible: bool = True
    robot: int = 0
    slice_on: bool = False
    slice_axis: int = 2
    slice_centre: float = 0.0
    slice_half: float = 50.0
    target: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sized: bool = False


@dataclass(eq=False)
class Result:
    """A finished (or cancelled) cloud of robot `robot_index`."""

    robot_index: int
    cloud: WorkspaceCloud
    stats: WorkspaceStats | None
    occupancy: VoxelOccupancy | None
    complete: bool
    fraction: float
    seconds: float
    drawn: int = 0  # points of this cloud in the scene


@dataclass(eq=False)
class Job:
    """One computation. `keep`: global sample indices that are sent to the browser (even_subsample)."""

    robot_index: int
    robot: Robot
    n: int
    values: tuple[str, ...]
    color: str
    slab: tuple[int, float, float] | None  # (axis, centre [m], half-width [m]) at the start
    id: int = field(default_factory=lambda: next(_ids))
    cancel: threading.Event = field(default_factory=threading.Event)
    abandoned: bool = False
    nodes: list[viser.PointCloudHandle] = field(default_factory=list)
    pending: list[tuple[np.ndarray, np.ndarray]] = field(default_factory=list)
    last_flush: float = -np.inf
    limits: tuple[float, float] | None = None
    drawn: int = 0
    redraw_after: bool = False
    progress: float = 0.0
    thread: threading.Thread | None = None

    def __post_init__(self) -> None:
        self.keep = even_subsample(self.n, MAX_POINTS)

    def stopped(self) -> bool:
        return self.cancel.is_set() or self.abandoned


class WorkspaceStore:
    """The clouds of one tab and the threads that make and draw them; survives a language switch (panel_state).
    Every field is guarded by `lock`; scene nodes are only added while the job (or redraw) is still wanted."""

    def __init__(self, scene: viser.SceneApi, robots: list[Robot], length_scale: float) -> None:
        self.lock = threading.RLock()
        self.scene = scene
        self.robots = robots
        self.L = length_scale  # [m] per file length unit of the widgets
        self.settings = Settings()
        self.results: dict[int, Result] = {}
        self.nodes: dict[int, list[viser.PointCloudHandle]] = {}
        self.job: Job | None = None
        self.error: str | None = None
        self.panel: WorkspacePanel | None = None
        self.dirty: set[int] = set()
        self.redrawer = Coalescer(self._redraw, "pendant-workspace-redraw")

    # --- computing ------------------------------------------------------------------------------------------------
    def slab_m(self) -> tuple[int, float, float] | None:
        s = self.settings
        if not s.slice_on:
            return None
        return (s.slice_axis, s.slice_centre * self.L, s.slice_half * self.L)

    def start(self) -> Job | None:
        """Start computing the selected robot's cloud with the current settings (None when one is running)."""
        with self.lock:
            if self.job is not None:
                return None
            s = self.settings
            i = s.robot
            values = CHEAP_VALUES + (("manipulability",) if s.color == "manipulability" else ())
            job = Job(i, self.robots[i], SAMPLE_PRESETS[s.samples], values, s.color, self.slab_m())
            for h in self.nodes.pop(i, []):
                _remove(h)
            self.results.pop(i, None)
            self.dirty.discard(i)
            self.nodes[i] = job.nodes
            self.job = job
            self.error = None
            job.thread = threading.Thread(
                target=self._run, args=(job,), name=f"pendant-workspace-{job.id}", daemon=True
            )
            job.thread.start()
            if self.panel is not None:
                # under the lock, so a job that ends at once cannot run job_ended before this
                self.panel.job_started()
        return job

    def cancel(self) -> None:
        with self.lock:
            if self.job is not None:
                self.job.cancel.set()

    def abandon(self) -> None:
        """The panel closes: stop the job at its next chunk and add no more nodes."""
        with self.lock:
            if self.job is not None:
                self.job.abandoned = True

    def adopt(self, panel: WorkspacePanel) -> None:
        """A rebuilt panel (language switch) takes over: a job abandoned by the old panel carries on."""
        with self.lock:
            self.panel = panel
            if self.job is not None:
                self.job.abandoned = False
            again = bool(self.dirty)
        if again:
            self.redrawer.request()

    def _run(self, job: Job) -> None:
        t0 = time.perf_counter()
        try:
            cloud = workspace(
                job.robot,
                job.n,
                seed=SEED,
                values=job.values,
                chunk=CHUNK,
                progress=lambda f: self._progress(job, f),
                cancel=job.stopped,
                on_chunk=lambda s, p, v: self._on_chunk(job, s, p, v),
            )
            complete, fraction = True, 1.0
        except WorkspaceCancelled as e:
            cloud, complete, fraction = e.partial, False, e.fraction
        except Exception as e:  # a robot the sampler refuses (a prismatic joint without limits), or a bug
            _log("compute", e)
            with self.lock:
                self.error = str(e)
                if self.job is job:
                    self.job = None
                for h in job.nodes:
                    _remove(h)
                job.nodes.clear()
                panel = self.panel
            if panel is not None:
                panel.job_ended()
            return
        seconds = time.perf_counter() - t0
        self._flush(job)
        stats = occupancy = None
        if len(cloud) > 0:
            stats = workspace_stats(cloud)
            occupancy = VoxelOccupancy.from_points(cloud.points, stats.resolution_m, stats.bbox_min)
        result = Result(job.robot_index, cloud, stats, occupancy, complete, fraction, seconds)
        with self.lock:
            if self.job is job:
                self.job = None
            result.drawn = job.drawn
            self.results[job.robot_index] = result
            if job.abandoned or job.redraw_after:
                # the rest of the stream was not drawn (the panel was closing) or the display settings changed
                # meanwhile: whoever shows this store next redraws it
                self.dirty.add(job.robot_index)
            panel = self.panel
        if panel is not None:
            if job.redraw_after:
                self.redrawer.request()
            panel.job_ended()

    def _progress(self, job: Job, fraction: float) -> None:
        job.progress = fraction
        panel = self.panel
        if panel is not None and not job.abandoned:
            panel.show_progress(fraction)

    def _on_chunk(self, job: Job, start: int, points: np.ndarray, values: Mapping[str, np.ndarray]) -> None:
        a, b = np.searchsorted(job.keep, [start, start + points.shape[0]])
        sel = job.keep[a:b] - start
        p, v = points[sel], values[job.color][sel]
        if job.slab is not None:
            m = slab_mask(p, *job.slab)
            p, v = p[m], v[m]
        if job.limits is None:
            # the colour range of the whole stream, from the first chunk (65k samples: a stable 1-99 % estimate)
            job.limits = robust_limits(values[job.color])
        job.pending.append((p, v))
        if clock() - job.last_flush >= FLUSH_INTERVAL:
            self._flush(job)

    def _flush(self, job: Job) -> None:
        """Send the gathered points as one more node of this job."""
        if not job.pending:
            return
        p = np.concatenate([x for x, _ in job.pending])
        v = np.concatenate([y for _, y in job.pending])
        job.pending.clear()
        job.last_flush = clock()
        if p.shape[0] == 0:
            return
        colors = colorize(v, *(job.limits or robust_limits(v)))
        with self.lock:
            if job.abandoned:
                return
            s = self.settings
            h = self.scene.add_point_cloud(
                f"{ROOT}/r{job.robot_index}/j{job.id}/{len(job.nodes)}",
                points=p,
                colors=colors,
                point_size=self.point_size_m(),
                point_shape="rounded",
                visible=s.visible,
            )
            job.nodes.append(h)
            job.drawn += int(p.shape[0])

    # --- drawing --------------------------------------------------------------------------------------------------
    def point_size_m(self) -> float:
        return float(self.settings.point_size * self.L)

    def request_redraw(self, robots: list[int] | None = None) -> None:
        """Redraw these robots' clouds (default: all) with the current settings, on the redraw thread."""
        with self.lock:
            targets = list(self.results) if robots is None else robots
            for i in targets:
                if self.job is not None and self.job.robot_index == i:
                    self.job.redraw_after = True
                elif i in self.results:
                    self.dirty.add(i)
        self.redrawer.request()

    def display(
        self, result: Result, color: str, slab: tuple[int, float, float] | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """(points (M, 3) float32 [m], colours (M, 3) uint8) of a cloud as drawn: the even subsample, then the slab."""
        cloud = result.cloud
        key = color if color in cloud.values else "height"
        idx = even_subsample(len(cloud), MAX_POINTS)
        p, v = cloud.points[idx], cloud.values[key][idx]
        limits = robust_limits(cloud.values[key])
        if slab is not None:
            m = slab_mask(p, *slab)
            p, v = p[m], v[m]
        return p, colorize(v, *limits)

    def _redraw(self) -> None:
        while True:
            with self.lock:
                if self.panel is None or not self.dirty:
                    return
                i = min(self.dirty)
                self.dirty.discard(i)
                result = self.results.get(i)
                color, slab = self.settings.color, self.slab_m()
            if result is None:
                continue
            p, colors = self.display(result, color, slab)
            with self.lock:
                if self.panel is None or self.results.get(i) is not result:
                    continue
                if (self.settings.color, self.slab_m()) != (color, slab):
                    self.dirty.add(i)  # the settings moved on while we computed: once more
                    continue
                for h in self.nodes.pop(i, []):
                    _remove(h)
                nodes: list[viser.PointCloudHandle] = []
                if p.shape[0] > 0:
                    nodes.append(
                        self.scene.add_point_cloud(
                            f"{ROOT}/r{i}/v{next(_ids)}",
                            points=p,
                            colors=colors,
                            point_size=self.point_size_m(),
                            point_shape="rounded",
                            visible=self.settings.visible,
                        )
                    )
                self.nodes[i] = nodes
                result.drawn = int(p.shape[0])
                panel = self.panel
            if panel is not None:
                panel.show_stats()

    def set_node_props(self, **props: object) -> None:
        with self.lock:
            for nodes in self.nodes.values():
                for h in nodes:
                    if not h._impl.removed:
                        for k, v in props.items():
                            setattr(h, k, v)


class WorkspacePanel(Panel):
    def build(self, snap: Snapshot) -> None:
        self.store: WorkspaceStore | None = None
        view = self.session.view
        if snap.scene is None or view is None:
            return
        self.robots = [sr.robot for sr in snap.scene.robots]
        self.names = [sr.name for sr in snap.scene.robots]
        units = self.robots[0].units
        self.unit, self.L = units.length, units.length_scale
        store = self.session.panel_state.get("workspace")
        if not isinstance(store, WorkspaceStore):
            store = WorkspaceStore(self.session.client.scene, self.robots, self.L)
            self.session.panel_state["workspace"] = store
        self.store = store
        s = store.settings
        tr, gui, u, L = self.tr, self.gui, self.unit, self.L
        size = view.size
        if not s.sized:
            s.point_size = self._snap_size(size / 300)
            s.slice_half = float(np.round(size / 20 / L, 6))
            s.target = self._tool_target(s.robot)
            s.sized = True

        self.color_options = {tr(f"workspace.color.{k}"): k for k in COLOR_KEYS}
        self.color_labels = {k: lab for lab, k in self.color_options.items()}
        self.robot_options = {name: str(i) for i, name in enumerate(self.names)}
        self.axis_options = {a: str(i) for i, a in enumerate(AXES)}
        lo_m, hi_m = POINT_SIZE_M
        span = 3 * size / L
        with gui.add_folder(tr("workspace.title"), expand_by_default=False):
            self.robot: viser.GuiDropdownHandle | None = None
            if len(self.names) > 1:
                self.robot = gui.add_dropdown(tr("workspace.robot"), self.names, initial_value=self.names[s.robot])
                self.robot.on_update(self._on_robot)
            self.samples = gui.add_dropdown(
                tr("workspace.samples"),
                list(SAMPLE_PRESETS),
                initial_value=s.samples,
                hint=tr("workspace.samples_hint"),
            )
            self.samples.on_update(self._on_samples)
            self.color = gui.add_dropdown(
                tr("workspace.color"),
                list(self.color_options),
                initial_value=self.color_labels[s.color],
                hint=tr("workspace.color_hint"),
            )
            self.color.on_update(self._on_color)
            self.point_size = gui.add_slider(
                tr("workspace.point_size", unit=u),
                min=lo_m / L,
                max=hi_m / L,
                step=lo_m / L,
                initial_value=s.point_size,
            )
            self.point_size.on_update(self._on_point_size)
            self.visible = gui.add_checkbox(tr("workspace.show"), s.visible)
            self.visible.on_update(self._on_visible)
            self.compute = gui.add_button(tr("workspace.compute"))
            self.compute.on_click(self._on_compute)
            self.progress = gui.add_progress_bar(0.0, visible=False)
            self.cancel = gui.add_button(tr("workspace.cancel"), disabled=True)
            self.cancel.on_click(self._on_cancel)
            self.stats = gui.add_markdown("")
            self.slice = gui.add_checkbox(tr("workspace.slice"), s.slice_on, hint=tr("workspace.slice_hint"))
            self.slice.on_update(self._on_slice)
            self.slice_axis = gui.add_dropdown(tr("workspace.slice_axis"), list(AXES), initial_value=AXES[s.slice_axis])
            self.slice_axis.on_update(self._on_slice)
            self.slice_centre = gui.add_slider(
                tr("workspace.slice_centre", unit=u),
                min=-span,
                max=span,
                step=self._step(span),
                initial_value=float(np.clip(s.slice_centre, -span, span)),
            )
            self.slice_centre.on_update(self._on_slice)
            self.slice_half = gui.add_slider(
                tr("workspace.slice_half", unit=u),
                min=self._step(span),
                max=span / 2,
                step=self._step(span),
                initial_value=float(np.clip(s.slice_half, self._step(span), span / 2)),
            )
            self.slice_half.on_update(self._on_slice)
            self.target = gui.add_vector3(
                tr("workspace.target", unit=u), s.target, step=self._step(span), hint=tr("workspace.target_hint")
            )
            self.target.on_update(self._on_target)
            gui.add_button(tr("workspace.use_tool")).on_click(self._on_use_tool)
            self.reach = gui.add_markdown("")
            self.ply = gui.add_button(tr("workspace.download_ply"), hint=tr("workspace.download_hint"))
            self.ply.on_click(lambda ev: self._download("ply"))
            self.csv = gui.add_button(tr("workspace.download_csv"), hint=tr("workspace.download_hint"))
            self.csv.on_click(lambda ev: self._download("csv"))
        self.readout = Coalescer(self._readout, "pendant-workspace-readout")
        store.adopt(self)
        self._slice_ranges()
        if store.job is None:
            self.job_ended()
        else:
            self.job_started()
        self.readout.request()

    def close(self) -> None:
        store = getattr(self, "store", None)
        if store is None:
            return
        with store.lock:
            if store.panel is self:
                store.panel = None
                store.abandon()

    # --- helpers ---------------------------------------------------------------------------------------------------
    def _step(self, span: float) -> float:
        """A round slider step near span/1000 (file units)."""
        e = np.floor(np.log10(max(span / 1000, 1e-9)))
        return float(10**e)

    def _snap_size(self, size_m: float) -> float:
        lo_m, hi_m = POINT_SIZE_M
        v = float(np.clip(size_m, lo_m, hi_m)) / self.L
        step = lo_m / self.L
        return float(np.round(np.round(v / step) * step, 9))

    def _tool_target(self, i: int) -> tuple[float, float, float]:
        q = self.session.state.snapshot().q[i]
        p = fk(self.robots[i], q)[:3, 3] / self.L
        return (float(p[0]), float(p[1]), float(p[2]))

    def _fmt_len(self, x_m: float | np.ndarray) -> str:
        d = 1 if self.unit == "mm" else 2 if self.unit == "cm" else 4
        return ", ".join(f"{float(v) / self.L:.{d}f}" for v in np.atleast_1d(x_m))

    def _slice_ranges(self) -> None:
        """Centre slider bounds: the selected robot's cloud along the slice axis, when there is one."""
        store = self.store
        assert store is not None
        with store.lock:
            r = store.results.get(store.settings.robot)
            if not self._alive() or r is None or r.stats is None:
                return
            axis = store.settings.slice_axis
            step = self.slice_centre.step
            lo = float(np.floor(r.stats.bbox_min[axis] / self.L / step) * step)
            hi = float(np.ceil(r.stats.bbox_max[axis] / self.L / step) * step)
            hi = max(hi, lo + step)
            self.slice_centre.min, self.slice_centre.max = lo, hi
            v = self.slice_centre.value
            if not lo <= v <= hi:
                self.slice_centre.value = float(np.clip(v, lo, hi))  # runs _on_slice

    # --- browser events (untrusted values) ---------------------------------------------------------------------------
    def _on_robot(self, event: viser.GuiEvent) -> None:
        assert self.store is not None and self.robot is not None
        i = option_key(self.robot.value, self.robot_options)
        with self.store.lock:
            if i is None:
                self.robot.value = self.names[self.store.settings.robot]
                return
            self.store.settings.robot = int(i)
        self._slice_ranges()
        self.show_stats()
        self.readout.request()

    def _on_samples(self, event: viser.GuiEvent) -> None:
        assert self.store is not None
        with self.store.lock:
            if self.samples.value not in SAMPLE_PRESETS:
                self.samples.value = self.store.settings.samples
                return
            self.store.settings.samples = self.samples.value

    def _on_color(self, event: viser.GuiEvent) -> None:
        store = self.store
        assert store is not None
        key = option_key(self.color.value, self.color_options)
        with store.lock:
            if key is None:
                self.color.value = self.color_labels[store.settings.color]
                return
            if key == store.settings.color:
                return
            store.settings.color = key
            r = store.results.get(store.settings.robot)
            recompute = r is not None and key not in r.cloud.values and store.job is None
            if r is not None and recompute:
                store.settings.samples = next(
                    (lab for lab, n in SAMPLE_PRESETS.items() if n == r.cloud.points.shape[0]), store.settings.samples
                )
                self.samples.value = store.settings.samples
        if recompute:
            label = self.color_labels[key]
            self._start()
            self.show_message(self.tr("workspace.recompute", value=label))
        else:
            store.request_redraw()

    def _on_point_size(self, event: viser.GuiEvent) -> None:
        store = self.store
        assert store is not None
        s = self.point_size
        v = finite_in(s.value, s.min, s.max)
        with store.lock:
            if v is None:
                s.value = store.settings.point_size
                return
            if v != s.value:
                s.value = v  # clamped: re-enters with the clamped value
                return
            store.settings.point_size = v
        store.set_node_props(point_size=store.point_size_m())

    def _on_visible(self, event: viser.GuiEvent) -> None:
        store = self.store
        assert store is not None
        v = self.visible.value is True
        with store.lock:
            store.settings.visible = v
        store.set_node_props(visible=v)

    def _on_slice(self, event: viser.GuiEvent) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            s = store.settings
            axis = option_key(self.slice_axis.value, self.axis_options)
            if axis is None:
                self.slice_axis.value = AXES[s.slice_axis]
                return
            vals = []
            for w in (self.slice_centre, self.slice_half):
                v = finite_in(w.value, w.min, w.max)
                if v is None:
                    w.value = s.slice_centre if w is self.slice_centre else s.slice_half
                    return
                if v != w.value:
                    w.value = v
                    return
                vals.append(v)
            before = (s.slice_axis, store.slab_m())
            s.slice_on = self.slice.value is True
            s.slice_axis = int(axis)
            s.slice_centre, s.slice_half = vals
            changed = before[1] != store.slab_m()  # None while the slice is off: moving its sliders draws nothing
            axis_changed = before[0] != s.slice_axis
        if axis_changed:
            self._slice_ranges()
        if changed:
            store.request_redraw()

    def _on_target(self, event: viser.GuiEvent) -> None:
        store = self.store
        assert store is not None
        try:
            raw = tuple(self.target.value)
        except TypeError:
            raw = ()
        vals = [finite_in(v, -1e9, 1e9) for v in raw]
        with store.lock:
            if len(vals) != 3 or any(v is None for v in vals):
                self.target.value = store.settings.target
                return
            x, y, z = (float(v) for v in vals if v is not None)
            store.settings.target = (x, y, z)
        self.readout.request()

    def _on_use_tool(self, event: viser.GuiEvent) -> None:
        assert self.store is not None
        self.target.value = self._tool_target(self.store.settings.robot)  # runs _on_target

    def _on_compute(self, event: viser.GuiEvent) -> None:
        self._start()

    def _start(self) -> None:
        assert self.store is not None
        self.store.start()

    def _on_cancel(self, event: viser.GuiEvent) -> None:
        assert self.store is not None
        self.store.cancel()

    def _download(self, kind: str) -> None:
        threading.Thread(target=self._send_file, args=(kind,), name="pendant-workspace-download", daemon=True).start()

    def _send_file(self, kind: str) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            i = store.settings.robot
            r = store.results.get(i)
            color = store.settings.color
        if r is None or len(r.cloud) == 0:
            return
        cloud = r.cloud
        key = color if color in cloud.values else "height"
        name = f"{safe_filename(self.names[i])}_workspace"
        if kind == "ply":
            data = ply_bytes(cloud.points, colorize(cloud.values[key], *robust_limits(cloud.values[key])))
        else:
            data = csv_bytes(cloud.points, cloud.values[key], key + ("_m" if key == "height" else ""))
        if store.panel is self:
            self.session.client.send_file_download(f"{name}.{kind}", data)

    # --- showing ------------------------------------------------------------------------------------------------------
    # Widgets are written from worker threads too. Every write happens under store.lock while this panel is the
    # store's panel: close() takes the same lock, so once it returns nothing touches the removed widgets.
    def _alive(self) -> bool:
        return self.store is not None and self.store.panel is self

    def job_started(self) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            if not self._alive() or store.job is None:
                return
            self.compute.disabled = True
            self.cancel.disabled = False
            self.progress.visible = True
            self.progress.value = round(100 * store.job.progress, 1)
            self.stats.content = self.tr("workspace.running", n=f"{store.job.n:,}")

    def job_ended(self) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            if not self._alive() or store.job is not None:
                return
            self.compute.disabled = False
            self.cancel.disabled = True
            r = store.results.get(store.settings.robot)
            self.progress.visible = r is not None  # the last run's 100 % (or where it was cancelled) stays in view
            if r is not None:
                self.progress.value = round(100 * r.fraction, 1)
            self._slice_ranges()
            self.show_stats()
        self.readout.request()

    def show_progress(self, fraction: float) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            if self._alive():
                self.progress.value = round(100 * fraction, 1)

    def show_message(self, text: str) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            if self._alive():
                self.stats.content = text

    def show_stats(self) -> None:
        store = self.store
        assert store is not None
        with store.lock:
            if not self._alive():
                return
            i = store.settings.robot
            if store.job is not None and store.job.robot_index == i:
                return  # the "computing" line stays
            if store.error is not None:
                self.stats.content = "⚠ " + self.tr("workspace.failed", error=store.error)
                return
            r = store.results.get(i)
            self.stats.content = self.tr("workspace.none") if r is None or r.stats is None else self._stats_text(i, r)

    def _stats_text(self, i: int, r: Result) -> str:
        assert r.stats is not None
        tr, st, u, L = self.tr, r.stats, self.unit, self.L
        head = f"**{self.names[i]}** — {len(r.cloud):,} {tr('workspace.stats.samples')}"
        if not r.complete:
            head += f" ({tr('workspace.cancelled', percent=f'{100 * r.fraction:.0f}')})"
        vol = f"{st.volume_m3:.4g} ± {st.volume_error_m3:.2g} m³"
        if u != "m":
            vol += f" ({st.volume_m3 / L**3:.4g} {u}³)"
        voxels = tr(
            "workspace.stats.voxels", h=self._fmt_len(st.resolution_m), unit=u, ppv=f"{st.points_per_voxel:.1f}"
        )
        rows = [
            head,
            "",
            "| | |\n|---|---|",
            f"| {tr('workspace.stats.drawn')} | {r.drawn:,} |",
            f"| {tr('workspace.stats.bbox_min')} [{u}] | {self._fmt_len(st.bbox_min)} |",
            f"| {tr('workspace.stats.bbox_max')} [{u}] | {self._fmt_len(st.bbox_max)} |",
            f"| {tr('workspace.stats.reach')} [{u}] | {self._fmt_len(st.reach_max)} |",
            f"| {tr('workspace.stats.volume')} | {vol} |",
            f"| | {voxels} |",
            f"| {tr('workspace.stats.time')} | {r.seconds:.2f} s |",
        ]
        if st.points_per_voxel < 5:
            rows += ["", "⚠ " + tr("workspace.stats.sparse")]
        return "\n".join(rows)

    def _readout(self) -> None:
        """The reachability readout for the typed target (on the readout thread: nearest_distance scans the cloud, IK
        may take tens of ms)."""
        store = self.store
        assert store is not None
        tr, u = self.tr, self.unit
        with store.lock:
            if store.panel is not self:
                return
            i = store.settings.robot
            r = store.results.get(i)
            target = store.settings.target
        if target is None:
            return
        p_m = np.array(target, dtype=np.float64) * self.L
        lines = [f"**{tr('workspace.reach.title')}**"]
        if r is None or r.occupancy is None:
            lines.append(tr("workspace.reach.no_cloud"))
        else:
            h = self._fmt_len(r.occupancy.resolution_m)
            inside = bool(r.occupancy.contains(p_m)[0])
            lines.append(
                ("✓ " + tr("workspace.reach.voxel_yes", h=h, unit=u))
                if inside
                else ("✗ " + tr("workspace.reach.voxel_no", h=h, unit=u))
            )
            lines.append(tr("workspace.reach.nearest", d=self._fmt_len(nearest_distance(r.cloud.points, p_m)), unit=u))
        with store.lock:
            if not self._alive():
                return
            self.reach.content = "\n\n".join([*lines, tr("workspace.reach.ik_running")])
        robot = self.robots[i]
        mask = np.asarray(robot.task_mask, dtype=np.float64) * IK_POSITION_ROWS
        rows = " ".join(ax for ax, m in zip("xyz", mask[:3], strict=True) if m) or "-"
        q0 = self.session.state.snapshot().q[i]
        T = np.array(fk(robot, q0))
        T[:3, 3] = p_m  # the orientation rows are masked off: only the position matters
        res = ik(robot, T, q0=q0, mask=mask, tol=1e-6)
        err = float(getattr(res, "position_error", np.nan))
        if bool(getattr(res, "success", False)):
            lines.append("✓ " + tr("workspace.reach.ik_yes", rows=rows, err=f"{err / self.L:.2g}", unit=u))
        else:
            lines.append("✗ " + tr("workspace.reach.ik_no", rows=rows, reason=getattr(res, "reason", "")))
        with store.lock:
            if self._alive() and store.settings.target == target and store.settings.robot == i:
                self.reach.content = "\n\n".join(lines)


__all__ = ["MAX_POINTS", "SAMPLE_PRESETS", "WorkspacePanel", "WorkspaceStore"]
