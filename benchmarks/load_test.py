"""A classroom on loopback: N wire-protocol clients each drive their own J1 slider at a fixed rate, and every client's
scene must follow its own slider.

Each client sends J1 values as a browser does (GuiUpdateMessage) and, as a browser draws it, composes its tool frame's
world position from the poses of the tool node and its ancestors (SetPositionMessage / SetOrientationMessage; the link
frames nest as the chain does, so a J1 move re-sends one node). An update is matched to the oldest outstanding slider
message whose forward kinematics it equals (1e-5 m); the time between the two is the latency. An update that matches
nothing this client sent is a "foreign" one (another tab's state leaking in), a slider message never answered is
"lost" (or "coalesced" when a newer one was answered first), and each client's last tool position must equal fk of
the last value it sent. Every frame carries the server's send time (viser stamps it with time.perf_counter(), the
machine's monotonic clock), so each latency is also split into the server's part (slider sent → answer sent) and the
part spent reaching and being read by the client process.

    python benchmarks/load_test.py [--clients 30] [--seconds 30] [--hz 10] [--pin] [--probe 3] [--in-process]

By default the server runs as its own process (`python -m app serve --port 0`), as in a lab, so the clients do not
share its interpreter lock; its output is scanned for errors. --pin puts the server on CPU 0 and the clients on the
others, as if the browsers were on their own machines. --probe first measures how much CPU time this machine itself
takes away: a busy loop on each CPU notes every stretch of more than 2 ms in which it did not run (a virtual machine's
host, or the kernel, running something else); such a stretch delays every client at once and bounds any latency
figure measured here. tests/ui/test_load.py runs a short version of drive() and asserts correctness only.
"""

from __future__ import annotations

import argparse
import asyncio
import gc
import math
import os
import re
import subprocess
import sys
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import msgspec
import numpy as np
import websockets
import zstandard

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # run as a script from anywhere
    sys.path.insert(0, str(ROOT))

from app.kinematics import Robot, fk  # noqa: E402
from app.kinematics.poses import compose_poses  # noqa: E402
from app.robotfile import load_scene  # noqa: E402
from app.ui.scene import tool_node  # noqa: E402
from app.ui.wsclient import camera_message, decode_frame, node_pose, subprotocol  # noqa: E402

ATOL_M = 1e-5
ERROR_WORDS = re.compile(r"Traceback|Error|Exception", re.IGNORECASE)


@dataclass
class ClientRun:
    """What one client sent and saw."""

    index: int
    sent: int = 0
    latencies: list[float] = field(default_factory=list)
    server_latencies: list[float] = field(default_factory=list)  # slider sent -> the server sent the answer [s]
    coalesced: int = 0
    foreign: int = 0
    lost: int = 0
    last_expected: tuple[float, ...] | None = None
    pending: list[tuple[float, tuple[float, ...]]] = field(default_factory=list)  # (send time, expected tool position)
    answered: list[tuple[float, ...]] = field(default_factory=list)
    position: tuple[float, ...] | None = None  # the tool position last received
    final_ok: bool = False
    error: str | None = None

    def on_position(self, p: tuple[float, ...], t: float, t_server: float) -> None:
        """A tool position arrived at t [perf_counter s] in a frame the server sent at t_server."""
        self.position = p
        for k, (t_send, expected) in enumerate(self.pending):
            if _near(p, expected):
                self.latencies.append(t - t_send)
                self.server_latencies.append(t_server - t_send)
                self.coalesced += k
                self.answered.append(expected)
                del self.pending[: k + 1]
                return
        if not any(_near(p, e) for e in self.answered[-3:]):
            self.foreign += 1


def _near(a: tuple[float, ...] | None, b: tuple[float, ...]) -> bool:
    return a is not None and all(abs(x - y) <= ATOL_M for x, y in zip(a, b))


@dataclass
class LoadResult:
    clients: list[ClientRun]
    seconds: float
    connect_seconds: float
    driven: tuple[float, float] = (math.nan, math.nan)  # perf_counter when the sliders started and when they ended

    @property
    def latencies_ms(self) -> np.ndarray:
        return np.array([x for c in self.clients for x in c.latencies]) * 1e3

    @property
    def server_latencies_ms(self) -> np.ndarray:
        return np.array([x for c in self.clients for x in c.server_latencies]) * 1e3

    @property
    def correct(self) -> bool:
        """Every client's scene followed its own slider: its last position is fk of its last value, nothing foreign
        arrived, nothing was lost."""
        return all(c.final_ok and c.foreign == 0 and c.lost == 0 and c.error is None for c in self.clients)

    def summary(self) -> str:
        lat, srv = self.latencies_ms, self.server_latencies_ms
        sent = sum(c.sent for c in self.clients)
        return (
            f"{len(self.clients)} clients, {self.seconds:.0f} s (connected in {self.connect_seconds:.1f} s): "
            f"{sent} slider messages, {lat.size} answered, "
            f"{sum(c.coalesced for c in self.clients)} coalesced, {sum(c.lost for c in self.clients)} lost, "
            f"{sum(c.foreign for c in self.clients)} foreign updates\n"
            f"  slider -> tool frame in the client: {_percentiles(lat)}\n"
            f"  of which in the server (slider sent -> answer sent): {_percentiles(srv)}\n"
            f"  every client followed its own slider: {'yes' if self.correct else 'NO'}"
        )


def _percentiles(ms: np.ndarray) -> str:
    if not ms.size:
        return "no answers"
    p50, p95, p99 = np.percentile(ms, [50, 95, 99])
    return f"p50 {p50:.1f} ms, p95 {p95:.1f} ms, p99 {p99:.1f} ms, max {ms.max():.1f} ms"


def j1_degrees(client: int, k: int) -> float:
    """The k-th J1 value [deg] of a client: distinct per client and step, 0.1° resolution, inside ±150°."""
    return round(-150.0 + (client * 37.3 + k * 11.3 + 0.1) % 300.0, 1)


def drive(port: int, robot: Robot, q0: np.ndarray, clients: int, seconds: float, hz: float) -> LoadResult:
    """Connect `clients` websocket clients to the server on `port`, drive J1 at `hz` for `seconds` each (phases spread
    over one period), and collect what they saw. q0: the robot's start pose [rad | m] (the other joints stay there).

    All clients run on one asyncio loop in this thread, each frame timestamped as it arrives and decoded at once: the
    measuring side holds no locks and starts no threads, so its own scheduling adds as little as it can to the
    figures (in a classroom every browser has its own machine)."""
    parts = tool_node(robot).strip("/").split("/")
    chain = tuple("/" + "/".join(parts[: k + 1]) for k in range(len(parts)))  # the tool node and its ancestors
    steps = math.ceil(seconds * hz - 1e-9)  # as many as fit in `seconds` at `hz`

    def expected(c: int, k: int) -> tuple[float, ...]:
        q = q0.copy()
        q[0] = math.radians(j1_degrees(c, k))
        return tuple(float(x) for x in fk(robot, q)[:3, 3])

    plans = [[(j1_degrees(c, k), expected(c, k)) for k in range(steps)] for c in range(clients)]
    home = tuple(float(x) for x in fk(robot, q0)[:3, 3])
    runs = [ClientRun(i) for i in range(clients)]
    return asyncio.run(_drive(port, runs, plans, home, chain, hz))


async def _drive(
    port: int,
    runs: list[ClientRun],
    plans: list[list[tuple[float, tuple[float, ...]]]],
    home: tuple[float, ...],
    chain: tuple[str, ...],
    hz: float,
) -> LoadResult:
    t_connect = time.perf_counter()
    ready = [asyncio.Event() for _ in runs]
    go = asyncio.Event()
    period = 1.0 / hz
    t0 = math.nan  # when the first slider message is due: set just before `go`

    async def client(c: int) -> None:
        run, slider = runs[c], None
        try:
            async with websockets.connect(
                f"ws://127.0.0.1:{port}", subprotocols=[subprotocol()], max_size=None, compression=None
            ) as ws:
                await ws.send(camera_message())
                dctx = zstandard.ZstdDecompressor()

                async def read() -> None:
                    nonlocal slider
                    poses = {name: [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0] for name in chain}  # in the parent frame
                    async for raw in ws:
                        t = time.perf_counter()
                        if not isinstance(raw, bytes):
                            continue
                        frame = decode_frame(raw, dctx)
                        moved = False
                        for m in frame.messages:
                            kind, name = m.get("type", ""), m.get("name")
                            if name in poses:
                                position, wxyz = node_pose(m)
                                if position is not None:
                                    poses[name][:3] = position
                                if wxyz is not None:
                                    poses[name][3:] = wxyz
                                moved = moved or position is not None or wxyz is not None
                            elif kind == "GuiSliderMessage" and str(m["props"].get("label", "")).startswith("J1"):
                                slider = m["uuid"]
                        if moved:
                            p = tuple(float(x) for x in compose_poses(list(poses.values()))[:3])
                            if go.is_set():
                                run.on_position(p, t, frame.sent_at)
                            else:
                                run.position = p
                        if not go.is_set() and slider is not None and _near(run.position, home):
                            ready[c].set()  # the first render has arrived: what comes next answers our sliders

                reader = asyncio.create_task(read())
                await go.wait()
                for k, (deg, exp) in enumerate(plans[c]):
                    delay = t0 + (c / len(runs)) * period + k * period - time.perf_counter()
                    if delay > 0:
                        await asyncio.sleep(delay)  # pacing the load, not a wait for a result
                    run.pending.append((time.perf_counter(), exp))
                    run.last_expected = exp
                    await ws.send(
                        msgspec.msgpack.encode({"type": "GuiUpdateMessage", "uuid": slider, "updates": {"value": deg}})
                    )
                    run.sent += 1
                deadline = time.perf_counter() + 10.0  # the last answers
                while time.perf_counter() < deadline and not reader.done():
                    if run.last_expected is None or _near(run.position, run.last_expected):
                        break
                    await asyncio.sleep(0.01)
                run.final_ok = run.last_expected is not None and _near(run.position, run.last_expected)
                # an unanswered message is lost only if no newer one was answered (else it was coalesced away)
                run.lost = len(run.pending)
                reader.cancel()
        except Exception as e:  # recorded: a client that cannot connect or send is a failed run
            run.error = f"{type(e).__name__}: {e}"
            ready[c].set()

    tasks = [asyncio.create_task(client(c)) for c in range(len(runs))]
    try:
        await asyncio.wait_for(asyncio.gather(*(r.wait() for r in ready)), 60)
    except TimeoutError:
        for c, r in enumerate(ready):
            if not r.is_set():
                runs[c].error = "no J1 slider or start pose within 60 s"
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
        return LoadResult(runs, 0.0, time.perf_counter() - t_connect)
    connect_s = time.perf_counter() - t_connect
    t0 = time.perf_counter() + 0.2
    go.set()
    await asyncio.gather(*tasks)
    seconds = len(plans[0]) / hz if plans else 0.0
    return LoadResult(runs, seconds, connect_s, (t0, t0 + seconds))


def start_server(robot_file: str, cpus: set[int] | None = None) -> tuple[subprocess.Popen[str], int, list[str]]:
    """`python -m app serve --port 0` in its own process (on `cpus` if given); (process, port, its output lines as they
    come)."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--port", "0", "--robot", robot_file],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        preexec_fn=(lambda: os.sched_setaffinity(0, cpus)) if cpus else None,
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


def cpu_gaps(cpu: int, seconds: float, gap_s: float = 0.002) -> tuple[int, float, float]:
    """Run a busy loop on one CPU for `seconds`; (stretches longer than gap_s in which it did not run, the longest [s],
    the share of the time they add up to). On an idle machine of one's own this is (0, 0, 0)."""
    before = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {cpu})
    try:
        n, longest, lost = 0, 0.0, 0.0
        t0 = last = time.perf_counter()
        while last - t0 < seconds:
            t = time.perf_counter()
            if t - last > gap_s:
                n, longest, lost = n + 1, max(longest, t - last), lost + (t - last)
            last = t
        return n, longest, lost / seconds
    finally:
        os.sched_setaffinity(0, before)


def cpu_seconds(pid: int) -> float:
    """User + system CPU time [s] a process has used (Linux /proc; nan elsewhere)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--clients", type=int, default=30)
    ap.add_argument("--seconds", type=float, default=30.0)
    ap.add_argument("--hz", type=float, default=10.0)
    ap.add_argument("--robot", default="scara.yaml", help="a robot file in robots/")
    ap.add_argument("--pin", action="store_true", help="server on CPU 0, clients on the other CPUs")
    ap.add_argument("--probe", type=float, default=0.0, metavar="S", help="first measure CPU availability, S s per CPU")
    ap.add_argument("--in-process", action="store_true", help="run the server in this process (shares its GIL)")
    args = ap.parse_args()
    cpus = sorted(os.sched_getaffinity(0))
    if args.probe > 0:
        for cpu in cpus:
            n, longest, lost = cpu_gaps(cpu, args.probe)
            print(
                f"CPU {cpu}: a busy loop lost the CPU {n} times for > 2 ms in {args.probe:g} s, "
                f"longest {longest * 1e3:.1f} ms, {lost:.1%} of the time"
            )
    server_cpus: set[int] | None = None
    if args.pin and len(cpus) >= 2:
        server_cpus = {cpus[0]}
        os.sched_setaffinity(0, set(cpus[1:]))
        print(f"server on CPU {cpus[0]}, clients on CPU {', '.join(map(str, cpus[1:]))}")
    sr = load_scene(ROOT / "robots" / args.robot).robots[0]
    q0 = np.array(sr.q, dtype=np.float64)
    gc.collect()
    gc.freeze()  # this process's own start-up heap: a full collection would pause every client at once
    if args.in_process:
        from app.ui.server import PendantServer

        server = PendantServer([ROOT / "robots"], port=0, watch=False, default=args.robot)
        try:
            result = drive(server.port, sr.robot, q0, args.clients, args.seconds, args.hz)
        finally:
            server.stop()
        errors: list[str] = []
    else:
        proc, port, log = start_server(args.robot, server_cpus)
        samples: list[tuple[float, float]] = []  # (perf_counter, server CPU seconds)
        sampling = threading.Event()

        def sample() -> None:
            while not sampling.wait(0.05):
                samples.append((time.perf_counter(), cpu_seconds(proc.pid)))

        sampler = threading.Thread(target=sample, name="load-cpu-sampler", daemon=True)
        sampler.start()
        try:
            result = drive(port, sr.robot, q0, args.clients, args.seconds, args.hz)
        finally:
            sampling.set()
            sampler.join()
            proc.terminate()
            proc.wait(10)
        errors = [line.rstrip() for line in log if ERROR_WORDS.search(line)]
        t, cpu = np.array(samples).T if samples else (np.zeros(1), np.zeros(1))
        (a, b), answered = result.driven, max(1, result.latencies_ms.size)
        used = float(np.interp(b, t, cpu) - np.interp(a, t, cpu))
        print(
            f"server CPU time while the sliders moved: {used / (b - a):.0%} of one CPU, "
            f"{used / answered * 1e3:.2f} ms per answered slider message"
        )
    print(result.summary())
    print(f"errors in the server log: {len(errors)}")
    for line in errors[:20]:
        print("   ", line)
    sys.exit(0 if result.correct and not errors else 1)


if __name__ == "__main__":
    main()
