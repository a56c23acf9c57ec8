"""A classroom on loopback: N wire-protocol clients each drive their own J1 slider at a fixed rate, and every client's
scene must follow its own slider.

Each client sends J1 values as a browser does (GuiUpdateMessage) and watches the SetPositionMessage of its tool frame.
An update is matched to the oldest outstanding slider message whose forward kinematics it equals (1e-5 m); the time
between the two is the latency. An update that matches nothing this client sent is a "foreign" one (another tab's
state leaking in), a slider message never answered is "lost" (or "coalesced" when a newer one was answered first),
and each client's last tool position must equal fk of the last value it sent.

    python benchmarks/load_test.py [--clients 30] [--seconds 30] [--hz 10] [--in-process]

By default the server runs as its own process (`python -m app serve --port 0`), as in a lab, so the clients do not
share its interpreter lock; its output is scanned for errors. tests/ui/test_load.py runs a short version of drive()
and asserts correctness only.
"""

from __future__ import annotations

import argparse
import math
import re
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from anywhere
    sys.path.insert(0, str(ROOT))

from app.kinematics import Robot, fk  # noqa: E402
from app.robotfile import load_scene  # noqa: E402
from app.ui.wsclient import WireClient  # noqa: E402

ATOL_M = 1e-5
ERROR_WORDS = re.compile(r"Traceback|Error|Exception", re.IGNORECASE)


@dataclass
class ClientRun:
    """What one client sent and saw."""

    index: int
    sent: int = 0
    latencies: list[float] = field(default_factory=list)
    coalesced: int = 0
    foreign: int = 0
    lost: int = 0
    last_expected: np.ndarray | None = None
    pending: list[tuple[float, np.ndarray]] = field(default_factory=list)  # (send time, expected tool position)
    answered: list[np.ndarray] = field(default_factory=list)
    lock: threading.Lock = field(default_factory=threading.Lock)
    final_ok: bool = False
    error: str | None = None

    def on_position(self, p: tuple[float, ...], t: float) -> None:
        pos = np.asarray(p)
        with self.lock:
            for k, (t_send, expected) in enumerate(self.pending):
                if np.allclose(pos, expected, atol=ATOL_M):
                    self.latencies.append(t - t_send)
                    self.coalesced += k
                    self.answered.append(expected)
                    del self.pending[: k + 1]
                    return
            if not any(np.allclose(pos, e, atol=ATOL_M) for e in self.answered[-3:]):
                self.foreign += 1


@dataclass
class LoadResult:
    clients: list[ClientRun]
    seconds: float
    connect_seconds: float

    @property
    def latencies_ms(self) -> np.ndarray:
        return np.array([x for c in self.clients for x in c.latencies]) * 1e3

    @property
    def correct(self) -> bool:
        """Every client's scene followed its own slider: its last position is fk of its last value, nothing foreign
        arrived, nothing was lost."""
        return all(c.final_ok and c.foreign == 0 and c.lost == 0 and c.error is None for c in self.clients)

    def summary(self) -> str:
        lat = self.latencies_ms
        sent = sum(c.sent for c in self.clients)
        pct = (lambda q: f"{np.percentile(lat, q):.1f}") if lat.size else (lambda q: "-")
        return (
            f"{len(self.clients)} clients, {self.seconds:.0f} s (connected in {self.connect_seconds:.1f} s): "
            f"{sent} slider messages, {lat.size} answered, "
            f"{sum(c.coalesced for c in self.clients)} coalesced, {sum(c.lost for c in self.clients)} lost, "
            f"{sum(c.foreign for c in self.clients)} foreign updates; "
            f"slider -> tool frame p50 {pct(50)} ms, p95 {pct(95)} ms, "
            f"max {lat.max() if lat.size else float('nan'):.1f} ms; "
            f"every client followed its own slider: {'yes' if self.correct else 'NO'}"
        )


def j1_degrees(client: int, k: int) -> float:
    """The k-th J1 value [deg] of a client: distinct per client and step, 0.1° resolution, inside ±150°."""
    return round(-150.0 + (client * 37.3 + k * 11.3 + 0.1) % 300.0, 1)


def drive(
    port: int, robot: Robot, q0: np.ndarray, clients: int, seconds: float, hz: float, tool_node: str | None = None
) -> LoadResult:
    """Connect `clients` WireClients to the server on `port`, drive J1 at `hz` for `seconds` each (phases spread over
    one period), and collect what they saw. q0: the robot's start pose [rad | m] (the other joints stay there)."""
    node = tool_node or f"/pendant/r0/f{len(robot.joints) + 1}"
    t_connect = time.perf_counter()
    wires: list[WireClient] = []
    runs = [ClientRun(i) for i in range(clients)]
    try:
        for _ in range(clients):
            wires.append(WireClient(port))
        uuids = []
        for w in wires:
            ok = w.wait_for(lambda w=w: any(str(p.get("label", "")).startswith("J1") for p in w.gui.values()), 60)
            if not ok:
                raise TimeoutError("a client got no J1 slider")
            uuids.append(w.find_gui("J1"))
        home = fk(robot, q0)[:3, 3]
        for w in wires:  # the first render's tool position has arrived: what comes next answers our sliders
            if not w.wait_for(lambda w=w: np.allclose(w.positions.get(node, (9e9,) * 3), home, atol=ATOL_M), 60):
                raise TimeoutError("a client's scene never showed the start pose")
        connect_s = time.perf_counter() - t_connect
        for w, run in zip(wires, runs):
            w.on_position = lambda name, p, t, run=run: run.on_position(p, t) if name == node else None

        period = 1.0 / hz
        t0 = time.perf_counter() + 0.2

        def sender(c: int) -> None:
            run, w, uuid = runs[c], wires[c], uuids[c]
            try:
                k = 0
                while True:
                    t_k = t0 + (c / clients) * period + k * period
                    if t_k - t0 >= seconds:
                        return
                    delay = t_k - time.perf_counter()
                    if delay > 0:
                        time.sleep(delay)  # pacing the load, not a wait for a result
                    deg = j1_degrees(c, k)
                    q = q0.copy()
                    q[0] = math.radians(deg)
                    expected = fk(robot, q)[:3, 3]
                    with run.lock:
                        run.pending.append((time.perf_counter(), expected))
                        run.last_expected = expected
                    w.set_gui(uuid, deg)
                    run.sent += 1
                    k += 1
            except Exception as e:  # recorded: a client that cannot send is a failed run
                run.error = f"{type(e).__name__}: {e}"

        threads = [threading.Thread(target=sender, args=(c,), name=f"load-{c}", daemon=True) for c in range(clients)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(seconds + 30)
        # the last answers
        for w, run in zip(wires, runs):
            exp = run.last_expected
            run.final_ok = exp is not None and w.wait_for(
                lambda w=w, exp=exp: np.allclose(w.positions.get(node, (9e9,) * 3), exp, atol=ATOL_M), 10
            )
            with run.lock:
                # an unanswered message is lost only if no newer one was answered (else it was coalesced away)
                run.lost = len(run.pending)
                run.pending.clear()
            if w.errors:
                run.error = run.error or repr(w.errors[0])
        return LoadResult(runs, seconds, connect_s)
    finally:
        for w in wires:
            w.close()


def start_server(robot_file: str) -> tuple[subprocess.Popen[str], int, list[str]]:
    """`python -m app serve --port 0` in its own process; (process, port, its output lines as they come)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--port", "0", "--robot", robot_file],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    assert proc.stdout is not None
    log: list[str] = []
    port = None
    for line in proc.stdout:
        log.append(line)
        m = re.search(r"serving at http://[^:]+:(\d+)", line)
        if m:
            port = int(m.group(1))
            break
    if port is None:
        raise RuntimeError("pendant serve did not start:\n" + "".join(log))
    stdout = proc.stdout
    threading.Thread(target=lambda: log.extend(stdout), name="load-server-log", daemon=True).start()
    return proc, port, log


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--clients", type=int, default=30)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--hz", type=float, default=10.0)
    ap.add_argument("--robot", default="scara.yaml", help="a robot file in robots/")
    ap.add_argument("--in-process", action="store_true", help="run the server in this process (shares its GIL)")
    args = ap.parse_args()
    sr = load_scene(ROOT / "robots" / args.robot).robots[0]
    q0 = np.array(sr.q, dtype=np.float64)
    if args.in_process:
        from app.ui.server import PendantServer

        server = PendantServer([ROOT / "robots"], port=0, watch=False, default=args.robot)
        try:
            result = drive(server.port, sr.robot, q0, args.clients, args.seconds, args.hz)
        finally:
            server.stop()
        errors: list[str] = []
    else:
        proc, port, log = start_server(args.robot)
        try:
            result = drive(port, sr.robot, q0, args.clients, args.seconds, args.hz)
        finally:
            proc.terminate()
            proc.wait(10)
        errors = [line.rstrip() for line in log if ERROR_WORDS.search(line)]
    print(result.summary())
    print(f"errors in the server log: {len(errors)}")
    for line in errors[:20]:
        print("   ", line)
    sys.exit(0 if result.correct and not errors else 1)


if __name__ == "__main__":
    main()
