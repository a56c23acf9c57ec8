"""A minimal viser wire-protocol client, for server tests and load benchmarks (no browser).

It speaks what a browser speaks: the `viser-v<version>` subprotocol, a ViewerCameraMessage to register as a client,
GuiUpdateMessage to change a widget. Server frames are decoded (8-byte raw length, 8-byte compressed length, zstd
msgpack with a "messages" list); the latest position of every scene node and every GUI component is kept.
"""

from __future__ import annotations

import asyncio
import threading
import time
from collections.abc import Callable
from typing import Any, NamedTuple

import msgspec
import numpy as np
import viser
import websockets
import zstandard

from app.kinematics.poses import compose_poses


class WireClient:
    """Connect to ws://host:port in a background thread; read `positions`, `gui`, wait with `wait_for`."""

    def __init__(self, port: int, host: str = "127.0.0.1") -> None:
        self.url = f"ws://{host}:{port}"
        # the latest pose of every scene node in its parent's frame, as sent (world_position composes them)
        self.positions: dict[str, tuple[float, ...]] = {}
        self.orientations: dict[str, tuple[float, ...]] = {}
        self.gui: dict[str, dict[str, Any]] = {}  # uuid -> latest props (label, value, ...)
        self.types: dict[str, int] = {}
        # point cloud nodes: name -> points (N, 3) as sent (float16 or float32), kept while the node exists
        self.point_clouds: dict[str, Any] = {}
        self.downloads: dict[str, bytes] = {}  # finished file downloads: filename -> content
        # filename -> save_immediately: the browser saves the file at once and its note closes (else a note stays)
        self.saved_at_once: dict[str, bool] = {}
        self._transfers: dict[str, dict[str, Any]] = {}
        self.nodes: dict[str, dict[str, Any]] = {}  # scene node name -> its creation message (type, owner, props)
        self.errors: list[BaseException] = []
        self.environment: dict[str, Any] | None = None  # the latest EnvironmentMapMessage (None: viser's default map)
        self._cond = threading.Condition()
        self._loop = asyncio.new_event_loop()
        self._ws: Any = None
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True, name="wire-client")
        self._thread.start()
        if not self._ready.wait(10):
            raise TimeoutError(f"could not connect to {self.url}")
        if self.errors:
            raise self.errors[0]

    # --- sending ----------------------------------------------------------------------------------------------
    def send(self, message: dict[str, Any]) -> None:
        data = msgspec.msgpack.encode(message)
        asyncio.run_coroutine_threadsafe(self._ws.send(data), self._loop).result(5)

    def send_raw(self, data: bytes | str) -> None:
        """Send one frame as given (binary for bytes, text for str): for tests of what the server does with garbage."""
        asyncio.run_coroutine_threadsafe(self._ws.send(data), self._loop).result(5)

    def set_gui(self, uuid: str, value: Any) -> None:
        """What a browser sends when a widget changes."""
        self.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value}})

    def drag(self, name: str, wxyz: tuple[float, ...], position: tuple[float, ...]) -> None:
        """What a browser sends while the user drags a transform gizmo (start, one update, end)."""
        self.drag_start(name)
        self.drag_update(name, wxyz, position)
        self.drag_end(name)

    def drag_start(self, name: str) -> None:
        """The press on a transform gizmo that starts a drag."""
        self.send({"type": "TransformControlsDragStartMessage", "name": name, "owner": self._owner(name)})

    def drag_update(self, name: str, wxyz: tuple[float, ...], position: tuple[float, ...]) -> None:
        """One pose of a gizmo being dragged: wxyz (4,) and position (3,) [m], in the world frame."""
        self.send(
            {
                "type": "TransformControlsUpdateMessage",
                "name": name,
                "wxyz": tuple(map(float, wxyz)),
                "position": tuple(map(float, position)),
                "owner": self._owner(name),
            }
        )

    def drag_end(self, name: str) -> None:
        """The release that ends a drag."""
        self.send({"type": "TransformControlsDragEndMessage", "name": name, "owner": self._owner(name)})

    def _owner(self, name: str) -> str:
        """The owner scope a scene node was created in (viser routes a node's events by it)."""
        return str(self.nodes.get(name, {}).get("owner", ""))

    def click(self, uuid: str, value: Any = None) -> None:
        """A button (or button-group option) press."""
        self.send(
            {"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"value": value if value is not None else True}}
        )

    # --- reading ----------------------------------------------------------------------------------------------
    def find_gui(self, label_prefix: str, kind: str | None = None) -> str:
        """uuid of the GUI component labelled exactly label_prefix, else of the first whose label starts with it;
        folders are skipped, and kind (e.g. "GuiButtonMessage") narrows the search to one widget type."""
        with self._cond:
            items = [
                (u, p)
                for u, p in self.gui.items()
                if p.get("type") != "GuiFolderMessage" and (kind is None or p.get("type") == kind)
            ]
            for uuid, props in items:
                if props.get("label") == label_prefix:
                    return uuid
            for uuid, props in items:
                label = props.get("label")
                if isinstance(label, str) and label.startswith(label_prefix):
                    return uuid
        raise KeyError(label_prefix)

    def world_pose(self, name: str) -> np.ndarray | None:
        """(7,) [m, wxyz]: where node `name` is drawn in the world, its own and every ancestor's pose (as sent)
        composed as viser nests nodes by name ("/a/b" is the parent of "/a/b/c"); None until the node's position has
        arrived."""
        with self._cond:
            if name not in self.positions:
                return None
            parts = name.strip("/").split("/")
            paths = ["/" + "/".join(parts[: k + 1]) for k in range(len(parts))]
            chain = [
                [*self.positions.get(p, (0.0, 0.0, 0.0)), *self.orientations.get(p, (1.0, 0.0, 0.0, 0.0))]
                for p in paths
            ]
        return compose_poses(chain)

    def world_position(self, name: str) -> np.ndarray | None:
        """(3,) [m]: the position of world_pose(name); None until the node's position has arrived."""
        pose = self.world_pose(name)
        return None if pose is None else pose[:3]

    def wait_drawn(self, name: str, target: Any, atol: float = 1e-5, timeout: float = 10.0) -> bool:
        """Wait until scene node `name` is drawn at world position target (3,) [m]; False on timeout."""

        def there() -> bool:
            p = self.world_position(name)
            return p is not None and bool(np.allclose(p, target, atol=atol))

        return self.wait_for(there, timeout)

    def wait_for(self, predicate: Callable[[], bool], timeout: float = 10.0) -> bool:
        deadline = time.monotonic() + timeout
        with self._cond:
            while not predicate():
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._cond.wait(left)
        return True

    def close(self) -> None:
        """Close the connection (as a browser tab closing); does not wait long for the server's goodbye."""
        if self._ws is not None and self._thread.is_alive():
            # the loop ends with the connection, so wait for the thread rather than for the coroutine's result
            asyncio.run_coroutine_threadsafe(self._ws.close(), self._loop)
        self._thread.join(3)

    # --- the connection -------------------------------------------------------------------------------------------
    def _run(self) -> None:
        asyncio.set_event_loop(self._loop)
        try:
            self._loop.run_until_complete(self._main())
        except BaseException as e:  # recorded for the test to see
            self.errors.append(e)
            self._ready.set()

    async def _main(self) -> None:
        async with websockets.connect(
            self.url, subprotocols=[subprotocol()], max_size=None, compression=None, close_timeout=1
        ) as ws:
            self._ws = ws
            await ws.send(camera_message())
            self._ready.set()
            dctx = zstandard.ZstdDecompressor()
            try:
                async for raw in ws:
                    if isinstance(raw, bytes):
                        self._handle(raw, dctx)
            except websockets.ConnectionClosed:
                pass

    def _handle(self, raw: bytes, dctx: zstandard.ZstdDecompressor) -> None:
        messages, buffers, _ = decode_frame(raw, dctx)
        with self._cond:
            for m in messages:
                kind = m.get("type", "")
                self.types[kind] = self.types.get(kind, 0) + 1
                created = "name" in m and "props" in m and kind.endswith("Message") and not kind.startswith("Gui")
                if created:
                    self.nodes[m["name"]] = m
                elif kind == "RemoveSceneNodeMessage":
                    # as in viser's client: a removed node's pose goes with it, while a create for a name that was
                    # never removed keeps the pose the old node had (so this client sees what a browser draws)
                    self.nodes.pop(m.get("name", ""), None)
                    self.positions.pop(m.get("name", ""), None)
                    self.orientations.pop(m.get("name", ""), None)
                if created or kind in POSE_MESSAGES:
                    position, wxyz = node_pose(m)
                    if position is not None:
                        self.positions[m["name"]] = position
                    if wxyz is not None:
                        self.orientations[m["name"]] = wxyz
                if kind == "EnvironmentMapMessage":
                    self.environment = m
                if kind == "ResetGuiMessage":
                    self.gui.clear()
                elif kind.startswith("Gui") and "uuid" in m and "props" in m:
                    self.gui[m["uuid"]] = {**m["props"], "value": m.get("value"), "type": kind}
                elif kind == "GuiUpdateMessage" and m.get("uuid") in self.gui:
                    self.gui[m["uuid"]].update(m["updates"])
                elif kind == "GuiRemoveMessage":
                    self.gui.pop(m.get("uuid", ""), None)
                elif kind == "PointCloudMessage":
                    self.point_clouds[m["name"]] = _array(m["props"]["points"], buffers)
                elif kind == "SceneNodeUpdateMessage" and "points" in m.get("updates", {}):
                    self.point_clouds[m["name"]] = _array(m["updates"]["points"], buffers)
                elif kind == "RemoveSceneNodeMessage":
                    self.point_clouds.pop(m["name"], None)
                elif kind == "FileTransferStartDownload":
                    self._transfers[m["transfer_uuid"]] = {
                        "filename": m["filename"],
                        "count": m["part_count"],
                        "parts": {},
                    }
                    self.saved_at_once[m["filename"]] = bool(m.get("save_immediately"))
                elif kind == "FileTransferPart" and m.get("transfer_uuid") in self._transfers:
                    t = self._transfers[m["transfer_uuid"]]
                    t["parts"][m["part_index"]] = bytes(m["content"])
                    if len(t["parts"]) == t["count"]:
                        self.downloads[t["filename"]] = b"".join(t["parts"][i] for i in range(t["count"]))
                        del self._transfers[m["transfer_uuid"]]
            self._cond.notify_all()


POSE_MESSAGES = ("SetPositionMessage", "SetOrientationMessage")


def node_pose(message: dict[str, Any]) -> tuple[tuple[float, ...] | None, tuple[float, ...] | None]:
    """(position, wxyz) a scene message gives its node in the parent's frame, each None when it gives none: a node's
    creation carries them in its props, the POSE_MESSAGES at their top level."""
    fields = message.get("props", message)
    position, wxyz = fields.get("position"), fields.get("wxyz")
    return (None if position is None else tuple(position)), (None if wxyz is None else tuple(wxyz))


class Frame(NamedTuple):
    """One server frame: its messages, the raw numpy buffers after them, and when the server sent it (its
    time.perf_counter(); on Linux that is CLOCK_MONOTONIC, comparable across processes on one machine)."""

    messages: list[dict[str, Any]]
    buffers: list[memoryview]
    sent_at: float


def decode_frame(raw: bytes, dctx: zstandard.ZstdDecompressor) -> Frame:
    """Decode a frame: 8-byte raw length, 8-byte compressed length, zstd msgpack {"messages": [...],
    "timestampSec": ..., "binaryBufferLengths": [...]}, then the buffers."""
    n_raw = int.from_bytes(raw[0:8], "little")
    n_comp = int.from_bytes(raw[8:16], "little")
    payload = msgspec.msgpack.decode(dctx.decompress(raw[16 : 16 + n_comp], max_output_size=n_raw))
    buffers = _binary_buffers(raw, 16 + n_comp, payload.get("binaryBufferLengths", ()))
    return Frame(payload["messages"], buffers, float(payload.get("timestampSec", float("nan"))))


def camera_message() -> bytes:
    """The ViewerCameraMessage a browser sends first; the server treats the connection as a client after it."""
    return msgspec.msgpack.encode(
        {
            "type": "ViewerCameraMessage",
            "wxyz": (1.0, 0.0, 0.0, 0.0),
            "position": (3.0, 3.0, 3.0),
            "fov": 1.0,
            "near": 0.01,
            "far": 100.0,
            "image_height": 480,
            "image_width": 640,
            "look_at": (0.0, 0.0, 0.0),
            "up_direction": (0.0, 0.0, 1.0),
        }
    )


def subprotocol() -> websockets.Subprotocol:
    """The websocket subprotocol viser's server expects of this viser version."""
    return websockets.Subprotocol(f"viser-v{viser.__version__}")


def _binary_buffers(raw: bytes, offset: int, lengths: Any) -> list[memoryview]:
    """The raw numpy buffers after the msgpack part of a frame, each 8-byte aligned from the frame start."""
    out, view = [], memoryview(raw)
    for n in lengths:
        offset += (8 - offset % 8) % 8
        out.append(view[offset : offset + int(n)])
        offset += int(n)
    return out


def _array(placeholder: Any, buffers: list[memoryview]) -> Any:
    """An (N, 3) array from viser's {"__binary_index": i, "dtype": ...} placeholder."""
    if isinstance(placeholder, dict) and "__binary_index" in placeholder:
        a = np.frombuffer(buffers[placeholder["__binary_index"]], dtype=np.dtype(placeholder["dtype"]))
        return a.reshape(-1, 3).copy()
    return np.frombuffer(bytes(placeholder), dtype=np.float16).reshape(-1, 3).copy()
