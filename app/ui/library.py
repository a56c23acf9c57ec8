"""The robots a server offers: every robot, scene and URDF file under the paths it was given, loaded with errors kept.

A file that fails to load stays in the list with its error, so the picker can show it. `poll()` reloads files whose
modification time changed; a broken edit keeps the last good model beside the new error.

A URDF's meshes are read (and encoded for the browser) on a background thread, "pendant-meshes", not while the file
loads: reading them needs trimesh (~1.5 s of CPU to import) and takes seconds for a large robot, and the first page of
a server showing a DH robot must not wait for another file's meshes (issue #19). When a file's meshes are read, the
missing ones join its warnings and the listeners hear of it again, so an open page draws them. `wait_meshes()` waits.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from pathlib import Path

from app.robotfile import load_scene
from app.robotfile.errors import RobotFileError
from app.robotfile.scene import Scene, may_be_pendant_yaml
from app.robotfile.xacro_in import URDF_SUFFIXES, defines_a_robot

from .meshes import MeshCache
from .scene import PALETTE, is_urdf

SUFFIXES = (".yaml", ".yml", *URDF_SUFFIXES)


@dataclass
class Entry:
    """One file in the library. scene is the last model that loaded (kept through a broken edit).

    memory: the entry was made from a Scene object (a Python script's robots, see app.script), not read from a file;
    scans neither reload nor drop it, and path only names the folder programs are saved in."""

    key: str
    path: Path
    scene: Scene | None = None
    error: Exception | None = None
    mtime: float = -1.0
    version: int = 0
    memory: bool = False
    warnings: tuple[RobotFileError, ...] = ()  # problems the last good model loaded despite (file:line each)


@dataclass
class Library:
    """Robot files under `roots` (files or directories, searched recursively); thread-safe."""

    roots: tuple[Path, ...]
    entries: dict[str, Entry] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)
    _listeners: list[Callable[[Entry], None]] = field(default_factory=list)
    meshes: MeshCache = field(default_factory=MeshCache)  # URDF meshes, encoded once for every tab
    _mesh_todo: list[tuple[Entry, Scene]] = field(default_factory=list)  # (entry, the scene whose meshes to read)
    _mesh_reader: threading.Thread | None = None
    _mesh_idle: threading.Condition = field(init=False)
    hold: float = 0.0  # [s] the mesh reader waits for release() before it begins
    _go: threading.Event = field(default_factory=threading.Event)

    def __post_init__(self) -> None:
        self._mesh_idle = threading.Condition(self._lock)

    @staticmethod
    def from_paths(paths: Iterable[str | Path], hold: float = 0.0) -> Library:
        """The library of these files and folders, scanned. hold [s]: the mesh reader waits this long for `release()`
        before it begins (a server releases it once its first page is built)."""
        lib = Library(tuple(Path(p).resolve() for p in paths), hold=hold)
        lib.scan()
        return lib

    def release(self) -> None:
        """Let the mesh reader begin now (see from_paths' hold)."""
        self._go.set()

    def _keyed_files(self) -> list[tuple[str, Path]]:
        """Every robot file under the roots with its picker key: the path relative to its directory root (a file given
        by itself: its name). A key an earlier root already has gets the later root's folder name in front
        ("data/scara.yaml"), so a user's file in the /data volume never hides a baked-in robot of the same name, nor
        takes turns with it at every scan."""
        out: list[tuple[str, Path]] = []
        used: set[str] = set()
        for root in self.roots:
            if root.is_dir():
                files = sorted(
                    p
                    for p in root.rglob("*")
                    if p.suffix.lower() in SUFFIXES and not _hidden(p.relative_to(root)) and _is_robot(p)
                )
            else:
                files = [root] if root.exists() else []
            for path in files:
                key = path.relative_to(root).as_posix() if root.is_dir() else path.name
                if key in used:
                    folder = root if root.is_dir() else root.parent
                    key = f"{folder.name}/{key}"
                    base, n = key, 2
                    while key in used:
                        key, n = f"{base} ({n})", n + 1
                used.add(key)
                out.append((key, path))
        return out

    def entry_at(self, path: Path) -> Entry | None:
        """The entry of the file at path (after a scan has seen it), or None."""
        resolved = path.resolve()
        with self._lock:
            return next((e for e in self.entries.values() if not e.memory and e.path.resolve() == resolved), None)

    def user_dir(self) -> Path | None:
        """Where a browser's new files (built or imported robots) are saved: the first served directory this process
        may write to (in Docker the baked-in robots are read-only and the /data volume is not)."""
        return next((r for r in self.roots if r.is_dir() and os.access(r, os.W_OK)), None)

    def contains(self, path: Path) -> bool:
        """True when path lies under one of the roots (the only files this server reads)."""
        p = path.resolve()
        return any(p == r or (r.is_dir() and p.is_relative_to(r)) for r in self.roots)

    def scan(self) -> list[Entry]:
        """Load new and changed files, drop deleted ones; returns the entries that changed."""
        changed: list[Entry] = []
        seen: set[str] = set()
        for key, path in self._keyed_files():
            seen.add(key)
            try:
                mtime = path.stat().st_mtime_ns / 1e9
            except OSError:
                continue
            with self._lock:
                entry = self.entries.get(key)
                if entry is None or entry.path != path:  # new, or the key now names another file
                    entry = self.entries[key] = Entry(key, path)
                elif entry.mtime == mtime:
                    continue
                entry.mtime = mtime
            self._load(entry)
            changed.append(entry)
        with self._lock:
            for key in [k for k, e in self.entries.items() if k not in seen and not e.memory]:
                del self.entries[key]
        for entry in changed:
            for fn in list(self._listeners):
                fn(entry)
        return changed

    def _load(self, entry: Entry) -> None:
        try:
            scene = load_scene(entry.path)
        except (ValueError, OSError) as e:
            entry.error = e
        else:
            entry.scene, entry.error, entry.warnings = scene, None, tuple(scene.warnings)
            if any(is_urdf(sr.robot) for sr in scene.robots):
                self._read_meshes_later(entry, scene)
        entry.version += 1

    # --- URDF meshes, read in the background ----------------------------------------------------------------------
    def _read_meshes_later(self, entry: Entry, scene: Scene) -> None:
        with self._lock:
            self._mesh_todo.append((entry, scene))
            if self._mesh_reader is None:
                self._mesh_reader = threading.Thread(target=self._read_meshes, name="pendant-meshes", daemon=True)
                self._mesh_reader.start()

    def _read_meshes(self) -> None:
        """The reader thread: read the queued scenes' meshes, then end (a later scan starts another)."""
        self._go.wait(self.hold)
        while True:
            with self._lock:
                if not self._mesh_todo:
                    self._mesh_reader = None
                    self._mesh_idle.notify_all()
                    return
                entry, scene = self._mesh_todo.pop(0)
            try:
                self._read_scene_meshes(entry, scene)
            except Exception as e:  # a reader that died silently would leave every later URDF undrawn
                print(f"pendant: reading the meshes of {entry.path}: {e!r}")

    def _read_scene_meshes(self, entry: Entry, scene: Scene) -> None:
        # The served paths are the operator's: URDF meshes resolve as ROS resolves them. A missing mesh is listed
        # beside the file, and the first tab that shows it finds the meshes encoded.
        warnings: list[RobotFileError] = []
        error: Exception | None = None
        try:
            for i, sr in enumerate(scene.robots):
                if is_urdf(sr.robot):
                    color = sr.robot.color or PALETTE[i % len(PALETTE)]
                    warnings += self.meshes.robot(str(sr.robot.source), color).warnings
        except (ValueError, OSError) as e:
            error = e
        with self._lock:
            if entry.scene is not scene:  # reloaded meanwhile: the newer scene has its own turn
                return
            if error is not None:
                entry.scene, entry.error = None, error
            else:
                entry.warnings += tuple(warnings)
            entry.version += 1
        for fn in list(self._listeners):
            fn(entry)

    def wait_meshes(self, timeout: float | None = None) -> bool:
        """Block until every queued URDF's meshes are read (their warnings listed); False if timeout [s] ran out.
        Releases the reader (from_paths' hold): who waits for the meshes wants them now."""
        self.release()
        with self._mesh_idle:
            return self._mesh_idle.wait_for(lambda: self._mesh_reader is None, timeout)

    def put_scene(self, key: str, scene: Scene, path: Path) -> Entry:
        """Offer an in-memory scene under `key` (added, or replacing the scene of that key): the scene a Python script
        shows. path: a file name in the folder where the GUI saves programs for it (the file need not exist)."""
        with self._lock:
            entry = self.entries.get(key)
            if entry is None or not entry.memory:
                entry = self.entries[key] = Entry(key, path, memory=True)
            entry.path, entry.scene, entry.error = path, scene, None
            entry.version += 1
        return entry

    def drop(self, key: str) -> None:
        """Forget an in-memory entry (files are dropped by scan when they go)."""
        with self._lock:
            entry = self.entries.get(key)
            if entry is not None and entry.memory:
                del self.entries[key]

    def on_change(self, fn: Callable[[Entry], None]) -> None:
        """Call fn(entry) after an entry (re)loads."""
        self._listeners.append(fn)

    def keys(self) -> list[str]:
        with self._lock:
            return sorted(self.entries)

    def get(self, key: str) -> Entry | None:
        with self._lock:
            return self.entries.get(key)

    def default_key(self, preferred: tuple[str, ...] = ("scara.yaml",)) -> str | None:
        """The robot selected when a browser opens: a preferred file if present, else the first that loads."""
        keys = self.keys()
        for p in preferred:
            if p in keys and self.entries[p].scene is not None:
                return p
        for k in keys:
            if self.entries[k].scene is not None:
                return k
        return keys[0] if keys else None


def _is_robot(path: Path) -> bool:
    """A file of a folder that the picker lists: not a sidecar, not one of the macro files a xacro robot includes
    (a ROS package's urdf/ folder holds both; xacro_in.defines_a_robot), and not another program's YAML (its config/
    folder: scene.may_be_pendant_yaml)."""
    if _is_sidecar(path) or not path.is_file():
        return False
    suffix = path.suffix.lower()
    if suffix == ".xacro":
        return defines_a_robot(path)
    return suffix not in (".yaml", ".yml") or may_be_pendant_yaml(path)


def _hidden(rel: Path) -> bool:
    """Whether a path below a served folder lies in a hidden folder (.git, .github: a cloned repository's)."""
    return any(part.startswith(".") for part in rel.parts[:-1])


def _is_sidecar(path: Path) -> bool:
    """Files that accompany a URDF or hold programs, not robots: *.pendant.yaml, *.program.yaml."""
    name = path.name.lower()
    return name.endswith((".pendant.yaml", ".program.yaml", ".pendant.yml", ".program.yml"))
