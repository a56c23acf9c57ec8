"""One browser tab: its GUI (client.gui), its scene (client.scene), its language, bound to a RobotState.

The tab never computes kinematics; panels read snapshots and call app.kinematics. Nothing private goes on
server.gui/server.scene (viser sends those to every browser).

Updates are coalesced: a state change marks the tab dirty; whoever finds it idle renders the newest snapshot, and any
changes that arrive meanwhile are rendered once more afterwards, so the scene is at most one update behind.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, TypeVar

import numpy as np
import viser

from app.collision import world as collision_world
from app.kinematics import fk_frames

from .camera import aim
from .folders import FolderKeeper
from .i18n import Translator
from .labels import View
from .panels import PANELS, Panel
from .panels.base import PAGE_CSS
from .scene import SceneView, Toggles, resend_poses
from .state import RobotState, Snapshot

if TYPE_CHECKING:
    from .server import PendantServer

P = TypeVar("P", bound=Panel)
ONE_WINDOW = 1 << 20  # [messages] viser's window cap for a session's client: every rebuild fits in one


class Session:
    """The GUI and scene of one client."""

    def __init__(
        self, server: PendantServer, client: viser.ClientHandle, state: RobotState, lang: str, role: str = "user"
    ) -> None:
        self.server = server
        self.client = client
        self.state = state
        self.tr = Translator(lang)
        self.toggles = Toggles()
        self.view: SceneView | None = None
        self.panels: list[Panel] = []
        self.folders = FolderKeeper(client.gui)  # folders kept across rebuilds (a student's collapsed folders stay)
        # A rebuild reaches the browser as one websocket message. viser sends a client's pending messages in windows
        # of at most 128 and the page applies each window in its own frame, so a rebuild (hundreds of removals and
        # additions) was drawn half done: the column emptied, the browser clamped its scroll to the top and the
        # builder jumped there (headless Chromium, 2-core VM, 2026-12-18: 6 of 30 builder edits; in one window 0 of
        # 30, the column never shorter than before the edit).
        client._websock_connection.get_message_buffer().max_window_size = ONE_WINDOW
        # State a panel keeps across GUI rebuilds (a language switch rebuilds every widget): panel name -> anything.
        self.panel_state: dict[str, object] = {}
        self.role = role  # "user", "presenter" or "watcher" (see access.py)
        # "Refuse collisions" (teach panel): a move of this tab that would end in a new contact is refused, and
        # `refusal` says which pair (shown until the next move that is taken)
        self.refuse_collisions = True
        self.refusal = ""
        self._lock = threading.RLock()
        self._pending = threading.Lock()
        self._rendering = False
        self._dirty = False
        self._built_scene_version = -1
        self._closed = False
        self._aimed_key: str | None = None
        # the camera last aimed (eye, look-at, up) and how many more times it may be sent again (see _on_camera)
        self._aim: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._aim_retries = 0
        self.snapshot: Snapshot = state.snapshot()
        self._listener: Callable[[Snapshot], None] = self._on_state
        state.subscribe(self._listener)
        client.camera.on_update(self._on_camera)
        self.rebuild()

    # --- building ---------------------------------------------------------------------------------------------
    def rebuild(self, scene: bool = True) -> None:
        """Build the GUI (and, unless scene=False, the 3D scene) from the state: on connect, when another robot or a
        reloaded file is shown (scene=True: every scene node goes, panel_state too), and after a language switch
        (scene=False: the scene and panel_state stay, only the widgets are made again)."""
        with self._lock:
            if self._closed:
                return
            snap = self.state.snapshot()
            self.snapshot = snap
            with self.client.atomic():
                for p in self.panels:
                    p.close()
                self.folders.clear()  # every widget goes but the folders, which the panels ask for again
                self.client.gui.add_html(PAGE_CSS, order=-1000)
                if scene or self.view is None:
                    self.client.scene.reset()
                    self.panel_state.clear()
                    self.view = None
                    if snap.scene is not None:
                        self.view = SceneView(
                            self.client.scene, snap.scene, self.tr, self.toggles, meshes=self.server.library.meshes
                        )
                        if snap.key != self._aimed_key:  # a reload or a builder edit keeps the student's view
                            self._aim_camera(snap)
                            self._aimed_key = snap.key
                moving = snap.scene is None or any(sr.robot.n > 0 for sr in snap.scene.robots)
                panels = [cls(self) for cls in PANELS if moving or not cls.needs_joints]
                for p in panels:
                    p.build(snap)
                self.folders.finish()
                self.panels = panels
                self._built_scene_version = snap.scene_version
                self._draw(snap)
                resend_poses(self.client.scene)  # nodes re-created under old names would keep old poses
            self.client.flush()

    def _aim_camera(self, snap: Snapshot) -> None:
        """Point this tab's camera at the scene, framed in the canvas the panel leaves visible (camera.aim); once per
        scene, so a student's own view is kept across updates."""
        assert self.view is not None and snap.scene is not None
        pts = [fk_frames(sr.robot, q)[:, :3, 3] for sr, q in zip(snap.scene.robots, snap.q)]
        pts += [b.T[:3, 3][None] for b in snap.scene.bodies]
        cam = self.client.camera
        try:  # what the browser last reported of its canvas and lens (nothing before its first camera message)
            width, height, fov = cam.image_width, cam.image_height, cam.fov
        except AssertionError:
            width, height, fov = 0, 0, np.radians(75.0)
        eye, center = aim(np.concatenate(pts), snap.scene.up, self.view.size, width, height, fov)
        self._aim = (eye, center, np.asarray(snap.scene.up, dtype=np.float64))
        self._aim_retries = 3  # a report sent before the aim arrived may use one
        self._send_aim()

    def _send_aim(self) -> None:
        assert self._aim is not None
        eye, center, up = self._aim
        cam = self.client.camera
        cam.up_direction = up
        cam.position = eye
        cam.look_at = center

    def _on_camera(self, camera: viser.CameraHandle) -> None:
        """The browser reported its camera: DH labels that would now be drawn over each other join (SceneView.
        set_camera), and a first aim that went wrong is sent again.

        viser's client places a camera sent in the same batch as a new up direction with the scene's previous
        orientation: the walker (Z down) opened fresh or picked after the SCARA was seen upside down, its legs
        sticking up. Its camera's up then differs from the scene's, which no orbit or pan of the student changes
        (they keep the camera's up), so the aim is sent again: the new orientation is in place by now."""
        with self._lock:
            if self._closed:
                return
            if self.view is not None:
                self.view.set_camera(
                    View.of(camera.wxyz, camera.position, camera.fov, camera.image_width, camera.image_height)
                )
            if self._aim is not None and self._aim_retries > 0:
                up = np.asarray(camera.up_direction, dtype=np.float64)
                if np.linalg.norm(up) == 0 or not np.allclose(up / np.linalg.norm(up), self._aim[2], atol=1e-3):
                    self._aim_retries -= 1
                    self._send_aim()
        self.client.flush()

    def set_language(self, lang: str) -> None:
        """Switch this tab's language; the robot state is untouched."""
        self.tr = Translator(lang)
        if self.view is not None:
            self.view.tr = self.tr
        self.rebuild(scene=False)

    def set_toggles(self, toggles: Toggles) -> None:
        with self._lock:
            self.toggles = toggles
            if self.view is not None:
                self.view.set_toggles(toggles)
                self.view.update(self.snapshot.q)

    def panel(self, cls: type[P]) -> P:
        """This tab's instance of a panel class (tests and scripts reach widgets through it)."""
        for p in self.panels:
            if isinstance(p, cls):
                return p
        raise LookupError(f"no {cls.__name__} in this tab")

    @property
    def read_only(self) -> bool:
        """A watcher sees the shared robot but every change it sends is refused."""
        return self.role == "watcher"

    def promote(self, role: str) -> None:
        """After a presenter sign-in: rebuild the widgets with the new rights (the scene stays)."""
        self.role = role
        self.rebuild(scene=False)

    # --- driving the state --------------------------------------------------------------------------------------
    def _refused(self, robot: int | None, qs: list[np.ndarray]) -> bool:
        """True when the move to qs (one q per robot; robot: the one that moves, or None for all) must be refused:
        Refuse collisions is on and qs puts a pair in contact that is not in contact now (so a robot already in
        contact can always be moved out). Sets `refusal` and re-renders so the panels show why."""
        if not self.refuse_collisions:
            return False
        snap = self.state.snapshot()
        if snap.scene is None or len(qs) != len(snap.q):
            return False
        for i, (sr, q) in enumerate(zip(snap.scene.robots, qs)):
            if robot is None or i == robot:
                qs[i] = np.clip(np.asarray(q, dtype=np.float64), sr.robot.qlim[:, 0], sr.robot.qlim[:, 1])
        w = collision_world(snap.scene)
        new = w.status(qs).contacts
        before = {(c.a, c.b) for c in w.status(list(snap.q)).contacts} if new else set()
        fresh = [c for c in new if (c.a, c.b) not in before]
        if not fresh:
            self.refusal = ""
            return False
        self.refusal = self.tr("collision.refused", a=fresh[0].a, b=fresh[0].b)
        self.render()
        return True

    def set_q(self, robot: int, q: np.ndarray) -> bool:
        """Set robot `robot`'s q (n,) [rad | m] on behalf of this tab; False when refused (a read-only watcher, or a
        move into contact, see _refused)."""
        if self.read_only:  # refused; a widget the browser changed is put back by its panel
            return False
        qs = list(self.state.snapshot().q)
        if 0 <= robot < len(qs) and np.shape(q) == qs[robot].shape:
            qs[robot] = np.asarray(q, dtype=np.float64)
            if self._refused(robot, qs):
                return False
        self.state.set_q(robot, q, origin=self)
        return True

    def set_joint(self, robot: int, joint: int, value: float, relative: bool = False) -> bool:
        """Set (or step) one coordinate [rad | m] on behalf of this tab; False when refused."""
        if self.read_only:
            return False
        qs = list(self.state.snapshot().q)
        if 0 <= robot < len(qs) and 0 <= joint < qs[robot].shape[0] and np.isfinite(value):
            q = qs[robot].copy()
            q[joint] = q[joint] + value if relative else value
            qs[robot] = q
            if self._refused(robot, qs):
                return False
        self.state.set_joint(robot, joint, value, relative=relative, origin=self)
        return True

    def set_all(self, qs: list[np.ndarray], check: bool = True) -> bool:
        """Set every robot's q on behalf of this tab; check=False for playback, which shows a program as planned
        (its contacts are marked on its timeline instead). False when refused."""
        if self.read_only:
            return False
        current = self.state.snapshot().q
        if check and len(qs) == len(current) and all(np.shape(a) == b.shape for a, b in zip(qs, current)):
            if self._refused(None, [np.asarray(q, dtype=np.float64) for q in qs]):
                return False
        self.state.set_all(qs, origin=self)
        return True

    # --- rendering ------------------------------------------------------------------------------------------------
    def _on_state(self, snap: Snapshot) -> None:
        self.render()

    def render(self) -> None:
        """Bring scene and panels to the newest state (coalescing concurrent requests)."""
        with self._pending:
            if self._rendering:
                self._dirty = True
                return
            self._rendering = True
        try:
            while True:
                snap = self.state.snapshot()
                if snap.scene_version != self._built_scene_version:
                    self.rebuild()
                else:
                    with self._lock:
                        if self._closed:
                            return
                        self.snapshot = snap
                        with self.client.atomic():
                            self._draw(snap)
                        self.client.flush()
                with self._pending:
                    if not self._dirty:
                        self._rendering = False
                        return
                    self._dirty = False
        except BaseException:
            with self._pending:
                self._rendering = False
            raise

    def _draw(self, snap: Snapshot) -> None:
        if self.view is not None and snap.scene is not None:
            self.view.update(snap.q)
            self.view.mark(snap.collision().touching)
        for p in self.panels:
            p.refresh(snap)

    def close(self) -> None:
        """The client left: stop listening and drop every handle."""
        with self._lock:
            self._closed = True
            self.state.unsubscribe(self._listener)
            for p in self.panels:
                p.close()
            self.panels = []
            self.view = None
