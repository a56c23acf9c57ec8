"""The pendant server: a viser server, the robot library, and one Session per browser tab.

Private mode (default): every tab has its own RobotState. Shared mode: one RobotState for all tabs (a classroom demo);
each tab still builds its own GUI and scene handles from it.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Iterable
from pathlib import Path

import viser
from viser import _messages

from app.robotfile.scene import Scene

from .access import Access, SignInBox
from .i18n import DEFAULT_LANGUAGE, Translator, check_language
from .library import Entry, Library
from .panels.script import ScriptOverlay
from .session import Session
from .state import RobotState
from .wire_guard import install as install_wire_guard

# How often robot files are checked for edits [s]: an edit shows in the browser well within a second.
POLL_INTERVAL = 0.25
# Start-up work in the background (loading or compiling the kernels, importing the collision library, reading URDF
# meshes) begins once the first tab's pendant is built, or this long [s] after the server started when no browser has
# come: run beside that first page, the threads take the interpreter lock from it in turns (measured on 2 cores: a
# page built in 0.66 s of CPU took 6.2 s beside them, issue #19).
FIRST_PAGE_WAIT = 3.0


def default_robot_paths() -> list[Path]:
    """$PENDANT_ROBOTS, else ./robots, else the robots/ folder beside the installed package."""
    env = os.environ.get("PENDANT_ROBOTS")
    if env:
        return [Path(p) for p in env.split(os.pathsep) if p]
    here = Path.cwd() / "robots"
    if here.is_dir():
        return [here]
    return [Path(__file__).resolve().parents[2] / "robots"]


def scene_entry_path(scene: Scene, folder: str | Path | None = None) -> Path:
    """Where an in-memory scene "lives" for the GUI (programs are saved beside it): its own file if it came from one,
    else <folder or the working directory>/<scene name>.yaml (the file need not exist)."""
    if scene.source and folder is None:
        return Path(scene.source).resolve()
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in scene.name).strip("._") or "script"
    return (Path(folder) if folder is not None else Path.cwd()).resolve() / f"{safe}.yaml"


def warm_up(first_page: threading.Event) -> None:
    """Start loading the kernels behind jogging and IK on their own background thread (compiling them on a fresh
    install, where they run as plain Python until then: app/kinematics/_jit.py), and import the collision library, so
    the first browser waits for neither; both once `first_page` is set (or FIRST_PAGE_WAIT has passed). (trimesh, the
    mesh library, is imported by the library's mesh reader when a URDF is served: a DH robot is drawn without it,
    app/mesh_primitives.py.)"""
    from app.kinematics.warm import warm_up_in_background

    from . import compiler

    # a fresh install compiles in a child process: in this one numba would hold the interpreter lock from the tabs
    warm_up_in_background(after=first_page, timeout=FIRST_PAGE_WAIT, compiler=compiler.command())
    first_page.wait(FIRST_PAGE_WAIT)
    from app.collision import backend  # noqa: F401  (coal: about a second to import)


class PendantServer:
    """Serve robot files to browsers. `port=0` picks a free port (read it from `.port`)."""

    def __init__(
        self,
        paths: Iterable[str | Path] | None = None,
        host: str = "127.0.0.1",
        port: int = 8080,
        shared: bool = False,
        lang: str = DEFAULT_LANGUAGE,
        watch: bool = True,
        default: str | None = None,
        password: str | None = None,
        presenter_password: str | None = None,
        scene: Scene | None = None,
        scene_key: str = "script",
        scene_dir: str | Path | None = None,
    ) -> None:
        """scene: also offer this in-memory Scene (a Python script's robots, app.show) under scene_key, shown by
        default; with a scene and no paths, no robot files are served. scene_dir: the folder the GUI saves programs
        for that scene in (default: the scene's own file's folder, else the working directory)."""
        self.lang = check_language(lang)
        self.shared = shared
        if presenter_password and not shared:
            raise ValueError("a presenter password only makes sense with --shared (one robot state for every browser)")
        self.access = Access(password or None, presenter_password or None)
        if paths is None:
            paths = [] if scene is not None else default_robot_paths()
        self._first_page = threading.Event()  # set once a tab's pendant is built: the start-up work may begin
        self.library = Library.from_paths(paths, hold=FIRST_PAGE_WAIT)
        # What a script added beside its robots (point clouds, trails, plots); drawn by panels/script.py.
        self.overlay: ScriptOverlay | None = None
        if scene is not None:
            self.library.put_scene(scene_key, scene, scene_entry_path(scene, scene_dir))
            if default is None:
                default = scene_key
        self.default_key = default if default is not None else self.library.default_key()
        install_wire_guard()  # malformed browser messages are dropped, not fatal to their connection
        self.viser = viser.ViserServer(host=host, port=port, verbose=False)
        self._disable_share_tunnel()
        self.viser.gui.configure_theme(show_share_button=False, control_width="medium", brand_color=(0, 114, 178))
        self.viser.gui.set_panel_label("Pendant")
        # No image-based lighting: viser's default environment map costs a browser without a GPU (headless Chromium,
        # a classroom VM) ~20 s of blocked page before the sliders are drawn (issue #19); each scene lights its robots
        # with a hemisphere light instead (scene.py)
        self.viser.scene.configure_environment_map(None)
        self.host = host
        self.port = self.viser.get_port()
        self.sessions: dict[int, Session] = {}
        self._sessions_lock = threading.Lock()
        self.shared_state = RobotState() if shared else None
        if self.shared_state is not None:
            self._load_default(self.shared_state)
        self.library.on_change(self._on_file_changed)
        self.viser.on_client_connect(self._on_connect)
        self.viser.on_client_disconnect(self._on_disconnect)
        self._stop = threading.Event()
        # Load (or, on a fresh install, compile) the kernels behind jogging and IK now, not on a student's first drag;
        # nothing here or in a session waits for them.
        self._warm_up = threading.Thread(target=warm_up, args=(self._first_page,), name="pendant-warm-up", daemon=True)
        self._warm_up.start()
        self._watcher: threading.Thread | None = None
        if watch:
            self._watcher = threading.Thread(target=self._watch, name="pendant-watch", daemon=True)
            self._watcher.start()

    def wait_warm_up(self) -> None:
        """Return once the collision library is imported and the kernels' loading (or compiling) has started (see
        warm_up; app.kinematics.warm.wait waits for the kernels, library.wait_meshes for URDF meshes)."""
        self._warm_up.join()

    @property
    def url(self) -> str:
        host = "localhost" if self.host in ("0.0.0.0", "::") else self.host
        return f"http://{host}:{self.port}"

    def _disable_share_tunnel(self) -> None:
        """viser opens a public tunnel on any client's request, even with the button hidden: refuse it here."""
        ws = self.viser._websock_server
        ws.unregister_handler(_messages.ShareUrlRequest)
        ws.register_handler(_messages.ShareUrlRequest, lambda client_id, msg: None)
        self.viser.request_share_url = lambda *a, **k: None  # type: ignore[method-assign]

    # --- clients ----------------------------------------------------------------------------------------------
    def _load_default(self, state: RobotState) -> None:
        entry = self.library.get(self.default_key) if self.default_key else None
        if entry is not None:
            state.load(entry)

    def _on_connect(self, client: viser.ClientHandle) -> None:
        if self.access.open:
            self._start_session(client, self.access.default_role())
        else:
            SignInBox(client, self.access, Translator(self.lang), lambda role: self._start_session(client, role))

    def _start_session(self, client: viser.ClientHandle, role: str) -> None:
        """Build the pendant for a browser that may see it (signed in, or no password set)."""
        state = self.shared_state
        if state is None:
            state = RobotState()
            self._load_default(state)
        session = Session(self, client, state, self.lang, role=role)
        with self._sessions_lock:
            if client.client_id not in self.viser.get_clients():  # it left while signing in
                session.close()
                return
            self.sessions[client.client_id] = session
        self._begin_start_up_work()

    def _begin_start_up_work(self) -> None:
        self._first_page.set()
        self.library.release()

    def _on_disconnect(self, client: viser.ClientHandle) -> None:
        with self._sessions_lock:
            session = self.sessions.pop(client.client_id, None)
        if session is not None:
            session.close()

    def session(self, client_id: int) -> Session | None:
        with self._sessions_lock:
            return self.sessions.get(client_id)

    def states(self) -> list[RobotState]:
        if self.shared_state is not None:
            return [self.shared_state]
        with self._sessions_lock:
            return list({id(s.state): s.state for s in self.sessions.values()}.values())

    def select(self, session: Session, entry: Entry) -> None:
        """Show another file in this tab (in shared mode: in every tab)."""
        if session.read_only:  # refused; the picker puts its dropdown back
            return
        if entry.scene is None and session.state.snapshot().scene is not None:
            # a file that never loaded: the robot on screen stays (its folders too), the file's error shows beside it
            session.state.set_error(entry.error, origin=session, key=entry.key)
            return
        session.state.load(entry, origin=session)

    # --- file watching --------------------------------------------------------------------------------------------
    def _on_file_changed(self, entry: Entry) -> None:
        for state in self.states():
            snap = state.snapshot()
            if snap.error_key == entry.key and entry.error is None:  # the file picked in vain loads now
                state.set_error(None)
            if snap.key != entry.key:
                continue
            if entry.error is None:
                state.load(entry, keep_q=True)
            else:
                state.set_error(entry.error)

    def _watch(self) -> None:
        while not self._stop.wait(POLL_INTERVAL):
            try:
                self.library.scan()
            except Exception as e:  # a watcher that dies silently would stop all reloads
                print(f"pendant: file watcher: {e}")

    def stop(self) -> None:
        self._stop.set()
        self._begin_start_up_work()  # nothing of it is left waiting
        if self._watcher is not None:
            self._watcher.join(timeout=2)
        with self._sessions_lock:
            sessions = list(self.sessions.values())
            self.sessions.clear()
        for s in sessions:
            s.close()
        self.viser.stop()
