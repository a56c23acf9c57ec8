"""Short versions of benchmarks/load_test.py and benchmarks/soak.py on a real server: correctness only, never a
latency (the figures come from the benchmarks)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np

from app.ui.server import PendantServer

BENCHMARKS = Path(__file__).resolve().parents[2] / "benchmarks"


def bench(name: str) -> ModuleType:
    """A benchmark script as a module (benchmarks/ is not a package)."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def test_every_client_follows_its_own_slider(server: PendantServer) -> None:
    load = bench("load_test")
    sr = server.library.get("scara.yaml").scene.robots[0]
    result = load.drive(server.port, sr.robot, np.array(sr.q, dtype=np.float64), clients=10, seconds=3.0, hz=10.0)
    assert len(result.clients) == 10
    for c in result.clients:
        assert c.error is None, c.error
        assert c.sent >= 25  # ~30 at 10 Hz for 3 s
        assert c.final_ok, f"client {c.index}: its tool frame is not at fk of its last J1"
        assert c.foreign == 0, f"client {c.index} saw {c.foreign} tool positions it never asked for"
        assert c.lost == 0
        assert c.latencies, f"client {c.index} got no answer"
    assert result.correct


def test_soak_returns_to_baseline() -> None:
    """benchmarks/soak.py in its own process with 30 cycles: tracemalloc starts there before anything is imported, so
    the baseline is the whole server's memory (in this test process most of it was allocated before tracing could
    start, and a 10 % bound on the rest would measure import caches, not sessions)."""
    proc = subprocess.run(
        [sys.executable, str(BENCHMARKS / "soak.py"), "--cycles", "30", "--warm-up", "5"],
        capture_output=True,
        text=True,
        timeout=240,
    )
    out = proc.stdout + proc.stderr
    assert proc.returncode == 0, out
    assert "threads of ours left: none" in out and "within 10% of the baseline and no thread of ours left: yes" in out
