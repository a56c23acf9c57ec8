"""The first start after `pip install` (issue #19): with an empty numba cache a served page gets its sliders and the
scene follows them while the kernels are still being compiled, and the terminal says so once."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest

from app import fk, load_robot
from app.kinematics._jit import NOTICE
from app.ui.scene import tool_node
from app.ui.wsclient import WireClient

from ..ui.browser import chromium_page, drawn_matrices, slider_box
from ..ui.conftest import wait_until

ROOT = Path(__file__).resolve().parents[2]


@contextmanager
def served_on_an_empty_cache(tmp_path: Path) -> Iterator[str]:
    """The URL of `pendant serve robots/` in a subprocess whose numba cache is an empty folder (a first start after pip
    install); on leaving, the process is stopped and its output must hold the background notice once, no traceback."""
    cache = tmp_path / "numba-cache"
    cache.mkdir()
    env = {**os.environ, "PYTHONUNBUFFERED": "1", "NUMBA_CACHE_DIR": str(cache)}
    proc = subprocess.Popen(
        [sys.executable, "-m", "app", "serve", "--port", "0", str(ROOT / "robots")],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    lines: list[str] = []
    printed = threading.Condition()

    def read() -> None:
        assert proc.stdout is not None
        for line in proc.stdout:
            with printed:
                lines.append(line)
                printed.notify_all()

    def wait_printed(pattern: str) -> re.Match[str] | None:
        with printed:
            printed.wait_for(lambda: re.search(pattern, "".join(lines)) or proc.poll() is not None, 180)
            return re.search(pattern, "".join(lines))

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        m = wait_printed(r"serving at (http://\S+)")
        assert m is not None, "".join(lines)
        yield m.group(1)
        assert wait_printed(re.escape(NOTICE)) is not None, "".join(lines)  # compiling in the background: said
        # ... in a child process (app/ui/compiler.py), not under the server's interpreter lock
        assert wait_until(lambda: _compilers(proc.pid), timeout=60), "no compiler process"
        compilers = _compilers(proc.pid)
        # ... at the lowest CPU priority, behind the tabs and the browser drawing the first page
        assert wait_until(lambda: all(_nice(pid) == 19 for pid in compilers), timeout=20), compilers
    finally:
        proc.terminate()
        proc.wait(20)
        reader.join(5)
    out = "".join(lines)
    assert out.count(NOTICE) == 1, out  # ... once
    assert "Traceback" not in out, out
    # a server that stops takes its compiler along
    assert wait_until(lambda: not any(_alive(pid) for pid in compilers), timeout=20), compilers


def _compilers(pid: int) -> list[int]:
    """The pids of a process's children that run the kernel compiler (Linux /proc)."""
    out = []
    for task in Path(f"/proc/{pid}/task").iterdir():
        for child in (task / "children").read_text().split():
            cmdline = Path(f"/proc/{child}/cmdline").read_bytes()
            if b"app.ui.compiler" in cmdline:
                out.append(int(child))
    return out


def _stat(pid: int) -> list[str] | None:
    """Fields 3 … of /proc/<pid>/stat (after the command name), None once the process has gone."""
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except FileNotFoundError:
        return None


def _nice(pid: int) -> int | None:
    """The process's nice value (field 19), None once it has gone."""
    fields = _stat(pid)
    return None if fields is None else int(fields[16])


def _alive(pid: int) -> bool:
    """True while pid runs (a zombie waiting for its parent to reap it has ended)."""
    fields = _stat(pid)
    return fields is not None and fields[0] != "Z"


def test_a_page_served_on_an_empty_numba_cache_has_sliders_that_move_the_scene(tmp_path: Path) -> None:
    with served_on_an_empty_cache(tmp_path) as url:
        client = WireClient(int(url.rsplit(":", 1)[1]))
        try:
            assert client.wait_for(
                lambda: any(str(p.get("label", "")).startswith("J1") for p in client.gui.values()), 60
            )
            robot = load_robot(ROOT / "robots" / "scara.yaml")  # the default robot
            for deg in (40.0, -75.0):
                target = fk(robot, np.array([math.radians(deg), 0, 0, 0]))[:3, 3]
                client.set_gui(client.find_gui("J1"), deg)
                assert client.wait_drawn(tool_node(robot), target, atol=1e-6, timeout=60), deg
        finally:
            client.close()


@pytest.mark.browser
def test_chromium_draws_the_robot_and_follows_a_slider_on_an_empty_numba_cache(tmp_path: Path) -> None:
    """What a student sees on a first start: the page (not only the wire protocol) gets its sliders while kernels
    compile, and the tool drawn by three.js is where fk puts it after a slider is typed into."""
    robot = load_robot(ROOT / "robots" / "scara.yaml")  # the default robot
    node = tool_node(robot)
    with served_on_an_empty_cache(tmp_path) as url, chromium_page(tmp_path / "profile") as page:
        page.goto(url)
        page.get_by_text("J1 (R, °)").wait_for(timeout=120_000)
        home = fk(robot, robot.home)[:3, 3]

        def drawn_at(p: np.ndarray) -> bool:
            T = drawn_matrices(page, [node]).get(node)
            return T is not None and bool(np.allclose(T[:3, 3], p, atol=1e-6))

        assert wait_until(lambda: drawn_at(home), timeout=60)
        for deg in (40.0, -75.0):
            box = slider_box(page, "J1 (R, °)")
            box.fill(f"{deg:g}")
            box.press("Enter")
            q = robot.home.copy()
            q[0] = math.radians(deg)
            assert wait_until(lambda q=q: drawn_at(fk(robot, q)[:3, 3]), timeout=60), deg
        page.screenshot(path=str(tmp_path / "first-start.png"))
