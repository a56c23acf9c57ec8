"""The first start after `pip install` beside the hundredth (issue #19): an empty numba cache against a warm one.

Every row is a separate process started from scratch, with NUMBA_CACHE_DIR pointing at a new empty directory
("empty") or at one that `pendant warm-up` filled beforehand ("warm"). Printed per row: wall seconds from spawning the
process (median of --repeats), and for the one-shot rows the process's CPU seconds (user + system), which say more
than the wall time on a loaded machine.

- serve, HTTP 200: `pendant serve` spawned until its page answers.
- serve, first slider: spawned until the first joint slider ("J1 ...") arrives over the websocket, as a browser sees
  it (app/ui/wsclient.py); then "slider -> scene" is the time from moving that slider to the tool frame being drawn
  where fk puts it.
- Chromium (headless Debian chromium, software WebGL, as the tests run it): the browser is open already, as a user's
  is; `pendant serve` is spawned and the page opened as soon as the URL is printed. "J1 drawn" is spawn until the
  slider's label is visible in the page (Playwright's visibility: drawn, not only in the DOM), "typed J1 -> drawn" the
  time from entering a J1 value to the page's composed tool frame being where fk puts it. --only chromium for these.
- one-shot commands on the seed robots (fk, ik, traj, workspace, check, export, import-matlab) until they exit, and
  a script: `import app`, a first app.fk and a first app.ik.

    python benchmarks/bench_cold_start.py [--repeats 3] [--only serve|chromium|commands] [--warm-cache DIR]

--warm-cache: a numba cache `pendant warm-up` filled already (NUMBA_CACHE_DIR=DIR pendant warm-up), used as the warm
one instead of compiling everything first (minutes on a loaded 2-core machine).
"""

from __future__ import annotations

import argparse
import math
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PENDANT = [sys.executable, "-c", "import sys; from app.cli import main; sys.exit(main())"]
SCRIPT = (
    "import numpy as np, app; r = app.load_robot('robots/puma560.yaml'); "
    "T = app.fk(r, np.radians([10, 20, 30, 40, 50, 60])); assert app.ik(r, T).success"
)


def commands(out: Path) -> list[tuple[str, list[str]]]:
    return [
        ("pendant fk robots/scara.yaml 0 0 0 0", [*PENDANT, "fk", "robots/scara.yaml", "0", "0", "0", "0"]),
        (
            "pendant ik robots/puma560.yaml --xyz 0.4 0.1 0.3",
            [*PENDANT, "ik", "robots/puma560.yaml", "--xyz", "0.4", "0.1", "0.3"],
        ),
        (
            "pendant traj scara seed program --steps 100",
            [
                *PENDANT,
                "traj",
                "robots/scara.yaml",
                "robots/scara_seed.program.yaml",
                "--steps",
                "100",
                "--csv",
                str(out / "t.csv"),
            ],
        ),
        (
            "pendant workspace robots/cartesian.yaml",
            [*PENDANT, "workspace", "robots/cartesian.yaml", "--samples", "10000"],
        ),
        (
            "pendant check robots/*.yaml",
            [*PENDANT, "check", *sorted(str(p.relative_to(ROOT)) for p in (ROOT / "robots").glob("*.yaml"))],
        ),
        (
            "pendant export robots/fanuc.yaml --urdf",
            [*PENDANT, "export", "robots/fanuc.yaml", "--urdf", str(out / "f.urdf")],
        ),
        (
            "pendant import-matlab seed_scara.m",
            [*PENDANT, "import-matlab", "tests/robotfile/data/seed_scara.m", "-o", str(out / "s.yaml")],
        ),
        ("script: import app, app.fk, app.ik", [sys.executable, "-c", SCRIPT]),
    ]


def env_with(cache: Path) -> dict[str, str]:
    return {**os.environ, "NUMBA_CACHE_DIR": str(cache), "PYTHONUNBUFFERED": "1"}


def one_shot(argv: list[str], cache: Path) -> tuple[float, float]:
    """(wall s, CPU s) of one process run to its end."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    done = subprocess.run(argv, cwd=ROOT, env=env_with(cache), capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise RuntimeError(f"{argv[3:]} failed ({done.returncode}): {done.stderr[-2000:]}")
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def process_cpu(pid: int) -> float:
    """CPU seconds (user + system) a live process has used so far, from /proc (Linux)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def spawn_serve(cache: Path) -> tuple[subprocess.Popen[str], str]:
    """`pendant serve` on the seed robots and a free port, started now: (the process, once it has printed its URL; the
    URL). The caller stops the process."""
    proc = subprocess.Popen(
        [*PENDANT, "serve", "--port", "0", "robots"],
        cwd=ROOT,
        env=env_with(cache),
        stdout=subprocess.PIPE,
        stderr=subprocess.DEVNULL,
        text=True,
    )
    assert proc.stdout is not None
    for line in proc.stdout:
        m = re.search(r"serving at (http://\S+)", line)
        if m:
            return proc, m.group(1)
    proc.wait(10)
    raise RuntimeError("pendant serve printed no URL")


def print_rows(prefix: str, rows: dict[str, dict[str, list[float]]]) -> None:
    """One line a measure: the medians of its empty-cache and warm-cache runs [s]."""
    for what, by in rows.items():
        e, w = statistics.median(by["empty"]), statistics.median(by["warm"])
        print(f"  {prefix + what:<52} {e:>12.2f} s      {w:>12.2f} s")


def serve(cache: Path) -> tuple[float, float, float, float]:
    """(s to HTTP 200, s to the first slider over the websocket, the server's CPU s by then, s from moving the slider
    to the scene following)."""
    from app import fk, load_robot
    from app.ui.wsclient import WireClient

    t0 = time.perf_counter()
    proc, url = spawn_serve(cache)
    client = None
    try:
        while True:
            try:
                with urllib.request.urlopen(url, timeout=1) as r:
                    if r.status == 200:
                        break
            except OSError:
                time.sleep(0.005)
        t_http = time.perf_counter() - t0
        client = WireClient(int(url.rsplit(":", 1)[1]))
        if not client.wait_for(lambda: any(str(p.get("label", "")).startswith("J1") for p in client.gui.values()), 120):
            raise RuntimeError("no joint slider reached the client")
        t_slider = time.perf_counter() - t0
        cpu_slider = process_cpu(proc.pid)
        robot = load_robot(ROOT / "robots" / "scara.yaml")  # the default robot
        target = fk(robot, np.array([math.radians(40.0), 0, 0, 0]))[:3, 3]
        from app.ui.scene import tool_node

        t1 = time.perf_counter()
        client.set_gui(client.find_gui("J1"), 40.0)
        if not client.wait_drawn(tool_node(robot), target, atol=1e-6, timeout=60):
            raise RuntimeError("the scene did not follow the slider")
        return t_http, t_slider, cpu_slider, time.perf_counter() - t1
    finally:
        if client is not None:
            client.close()
        proc.terminate()
        proc.wait(10)


def chromium(cache: Path, profile: Path) -> tuple[float, float]:
    """(s from spawning `pendant serve` to "J1" drawn in an already open Chromium, s from typing a J1 value to the drawn
    tool frame following it)."""
    sys.path.insert(0, str(ROOT))
    from app import fk, load_robot
    from app.ui.scene import tool_node
    from tests.ui.browser import chromium_page, drawn_matrices, slider_box

    robot = load_robot(ROOT / "robots" / "scara.yaml")  # the default robot
    target = fk(robot, np.array([math.radians(40.0), 0, 0, 0]))[:3, 3]
    node = tool_node(robot)
    with chromium_page(profile) as page:
        page.goto("about:blank")
        t0 = time.perf_counter()
        proc, url = spawn_serve(cache)
        try:
            page.goto(url, wait_until="commit")
            page.get_by_text("J1 (R, °)").wait_for(timeout=180_000)
            t_drawn = time.perf_counter() - t0
            box = slider_box(page, "J1 (R, °)")
            t1 = time.perf_counter()
            box.fill("40")
            box.press("Enter")
            while True:
                T = drawn_matrices(page, [node]).get(node)
                if T is not None and np.allclose(T[:3, 3], target, atol=1e-6):
                    break
                if time.perf_counter() - t1 > 120:
                    raise RuntimeError("the drawn scene did not follow the typed J1")
                time.sleep(0.005)
            return t_drawn, time.perf_counter() - t1
        finally:
            proc.terminate()
            proc.wait(10)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--only", choices=("serve", "chromium", "commands"))
    ap.add_argument("--warm-cache", type=Path, help="a numba cache pendant warm-up has filled (skips the compile)")
    args = ap.parse_args()
    base = Path(tempfile.mkdtemp(prefix="pendant-cold-"))
    try:
        warm = args.warm_cache or base / "warm"
        t0 = time.perf_counter()
        subprocess.run([*PENDANT, "warm-up"], cwd=ROOT, env=env_with(warm), check=True, capture_output=True)
        print(
            f"{time.strftime('%Y-%m-%dT%H:%M')}  nproc {os.cpu_count()}  load average "
            f"{' '.join(f'{x:.2f}' for x in os.getloadavg())} (at start)"
        )
        what = "on the given cache (what was not in it)" if args.warm_cache else "on an empty cache"
        print(f"pendant warm-up {what}: {time.perf_counter() - t0:.1f} s (the compile everything else avoids)")
        print(f"wall seconds from spawning the process, median of {args.repeats}; CPU seconds in brackets\n")
        print(f"  {'what':<52} {'empty cache':>18} {'warm cache':>18}")
        k = 0

        def fresh() -> Path:
            nonlocal k
            k += 1
            return base / f"empty{k}"

        if args.only in (None, "serve"):
            rows: dict[str, dict[str, list[float]]] = {}
            for _ in range(args.repeats):
                for label, cache in (("empty", fresh()), ("warm", warm)):  # interleaved
                    h, s, c, m = serve(cache)
                    for what, v in (
                        ("HTTP 200", h),
                        ("first slider over the websocket", s),
                        ("server CPU by the first slider", c),
                        ("slider -> scene", m),
                    ):
                        rows.setdefault(what, {}).setdefault(label, []).append(v)
            print_rows("pendant serve: ", rows)
        if args.only in (None, "chromium"):
            drawn: dict[str, dict[str, list[float]]] = {}
            for _ in range(args.repeats):
                for label, cache in (("empty", fresh()), ("warm", warm)):  # interleaved
                    d, m = chromium(cache, base / f"profile{k}{label}")
                    for what, v in (("J1 drawn", d), ("typed J1 -> drawn", m)):
                        drawn.setdefault(what, {}).setdefault(label, []).append(v)
            print_rows("Chromium: ", drawn)
        if args.only in (None, "commands"):
            for name, argv in commands(base):
                res: dict[str, list[tuple[float, float]]] = {"empty": [], "warm": []}
                for _ in range(args.repeats):
                    for label, cache in (("empty", fresh()), ("warm", warm)):
                        res[label].append(one_shot(argv, cache))
                cells = []
                for label in ("empty", "warm"):
                    wall = statistics.median(r[0] for r in res[label])
                    cpu = statistics.median(r[1] for r in res[label])
                    cells.append(f"{wall:>7.2f} s ({cpu:4.2f})")
                print(f"  {name:<52} {cells[0]:>18} {cells[1]:>18}")
    finally:
        shutil.rmtree(base, ignore_errors=True)


if __name__ == "__main__":
    main()
