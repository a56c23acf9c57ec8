"""`pendant serve` as a process: it serves, and SIGTERM (docker stop) or SIGINT (Ctrl-C) stop it cleanly with exit 0."""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
def test_signal_stops_serve_cleanly(sig: signal.Signals, tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "PENDANT_ROBOTS": str(ROOT / "robots")}
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--port", "0"],
        cwd=tmp_path,  # not the repository: the robots come from PENDANT_ROBOTS, as in the Docker image
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        assert proc.stdout is not None
        url = None
        for line in proc.stdout:  # the first line says where it serves (or the process ends)
            m = re.search(r"serving at (http://\S+)", line)
            if m:
                url = m.group(1)
                break
        assert url is not None, "pendant serve printed no URL"
        with urllib.request.urlopen(url + "/", timeout=10) as r:  # what the Docker HEALTHCHECK asks
            assert r.status == 200
        t0 = time.monotonic()
        proc.send_signal(sig)
        rc = proc.wait(5)
        rest = proc.stdout.read()
        assert rc == 0, rest
        assert time.monotonic() - t0 < 5
        assert "Pendant: stopping" in rest and "Traceback" not in rest
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
