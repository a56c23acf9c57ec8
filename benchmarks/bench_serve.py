"""Start-up time of `pendant serve` and slider -> scene latency over the viser wire protocol.

Prints: seconds from launching the process until the page is served (HTTP 200), and the p50/p95 time from a slider
message (as a browser sends it) to the matching tool-frame position arriving back, for one client.

    python benchmarks/bench_serve.py [--repeats 5] [--moves 200]
"""

from __future__ import annotations

import argparse
import math
import re
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def startup_seconds() -> float:
    t0 = time.perf_counter()
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--port", "0"],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert proc.stdout is not None
        url = None
        for line in proc.stdout:
            m = re.search(r"(http://\S+)", line)
            if m and "serving" in line:
                url = m.group(1)
                break
        assert url is not None, "no URL printed"
        while True:
            try:
                with urllib.request.urlopen(url, timeout=1) as r:
                    if r.status == 200:
                        return time.perf_counter() - t0
            except OSError:
                time.sleep(0.01)
    finally:
        proc.terminate()
        proc.wait(5)


def slider_latency(moves: int) -> np.ndarray:
    from app.kinematics import fk
    from app.ui.scene import tool_node
    from app.ui.server import PendantServer
    from app.ui.wsclient import WireClient

    server = PendantServer([ROOT / "robots"], port=0, watch=False, default="scara.yaml")
    try:
        client = WireClient(server.port)
        client.wait_for(lambda: any(p.get("label", "").startswith("J1") for p in client.gui.values()))
        robot = next(iter(server.sessions.values())).snapshot.scene.robots[0].robot
        uuid = client.find_gui("J1")
        node = tool_node(robot)
        out = []
        for k in range(moves):
            deg = -170.0 + (k * 7.3) % 340.0
            target = fk(robot, np.array([math.radians(deg), 0, 0, 0]))[:3, 3]
            t0 = time.perf_counter()
            client.set_gui(uuid, deg)
            ok = client.wait_drawn(node, target, atol=1e-6, timeout=5)
            assert ok, "the scene did not follow the slider"
            out.append(time.perf_counter() - t0)
        client.close()
        return np.array(out)
    finally:
        server.stop()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--moves", type=int, default=200)
    args = ap.parse_args()
    starts = [startup_seconds() for _ in range(args.repeats)]
    print(f"start -> page served: median {np.median(starts):.2f} s, max {max(starts):.2f} s over {args.repeats} runs")
    lat = slider_latency(args.moves) * 1e3
    print(
        f"slider -> scene (1 client, {args.moves} moves): p50 {np.percentile(lat, 50):.1f} ms, "
        f"p95 {np.percentile(lat, 95):.1f} ms, max {lat.max():.1f} ms"
    )


if __name__ == "__main__":
    main()
