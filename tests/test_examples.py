"""Every examples/*.py runs to completion headless (PENDANT_HEADLESS=1, no browser, no waiting), each in its own
subprocess with a timeout; the seed ports (10_… to 13_…) end at the poses their MATLAB scripts end at.

A seed example prints its result as a JSON object on its last line: {"example": ..., "q": ..., ...} in SI.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
TIMEOUT_S = 180  # per example; the seed examples take a few seconds (the workspace and IK kernels load once)
deg = math.pi / 180
mm = 1e-3

_results: dict[str, dict[str, Any]] = {}


def run_example(path: Path) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "PENDANT_HEADLESS": "1", "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, str(path)],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=TIMEOUT_S,
        check=False,
    )


def result_of(name: str) -> dict[str, Any]:
    """The JSON result line of a seed example (run once per session)."""
    if name not in _results:
        proc = run_example(ROOT / "examples" / name)
        assert proc.returncode == 0, f"{name} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"
        lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("{")]
        assert lines, f"{name} printed no JSON result line:\n{proc.stdout[-2000:]}"
        _results[name] = json.loads(lines[-1])
    return _results[name]


def test_there_are_examples() -> None:
    names = {p.name for p in EXAMPLES}
    for seed in ("10_seed_walker.py", "11_seed_scara_gif.py", "12_seed_fanuc_teach.py", "13_seed_cartesian.py"):
        assert seed in names


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_runs_headless(path: Path) -> None:
    text = path.read_text(encoding="utf-8")
    assert text.lstrip().startswith('"""'), f"{path.name}: an example starts with a title docstring"
    assert "def main(" in text, f"{path.name}: an example has a main()"
    if path.name in {"10_seed_walker.py", "11_seed_scara_gif.py", "12_seed_fanuc_teach.py", "13_seed_cartesian.py"}:
        result_of(path.name)  # runs it (and keeps its result for the pose checks below)
        return
    proc = run_example(path)
    assert proc.returncode == 0, f"{path.name} failed:\n{proc.stdout[-3000:]}\n{proc.stderr[-3000:]}"


def test_walker_ends_at_the_last_gait_step() -> None:
    # seed 000: for i = 0.01:0.02:0.4 -> the last i is 0.39; leg1 [0, pi/3 + i, -pi/2.5 - i], leg2 [0, pi/1.8 - i, ...]
    i = 0.39
    q = result_of("10_seed_walker.py")["q"]
    np.testing.assert_allclose(q[0], [0, math.pi / 3 + i, -math.pi / 2.5 - i], atol=1e-12)
    np.testing.assert_allclose(q[1], [0, math.pi / 1.8 - i, -math.pi / 2.5 + i], atol=1e-12)


def test_scara_ends_at_the_last_linspace_row() -> None:
    r = result_of("11_seed_scara_gif.py")
    np.testing.assert_allclose(r["q"], [90 * deg, 45 * deg, 90 * deg, 160 * mm], atol=1e-12)
    # Hand-worked standard DH at that q: J1 turns 90° and reaches (0, 400) mm; J2 (45° + its 90° offset) points the
    # 250 mm link at 225°: (−176.78, 223.22) mm, d2 = 86 mm up; J3 adds 90° (no reach), d3 = −92 mm, and α = 180°
    # flips z down; J4's 160 mm and the 100 mm tool run down: z = 305 + 86 − 92 − 160 − 100 = 39 mm.
    c = 250 * math.cos(math.radians(225))
    np.testing.assert_allclose(r["tool_m"], [c * mm, (400 + c) * mm, 39 * mm], atol=1e-9)


def test_fanuc_teach_returns_at_home() -> None:
    r = result_of("12_seed_fanuc_teach.py")
    np.testing.assert_allclose(r["q"], np.zeros(6), atol=1e-12)
    # Hand-worked modified DH at q = 0 (A_i = Rx(α_{i-1}) Tx(a_{i-1}) Rz(θ_i) Tz(d_i), θ_2 = −90° from the offset):
    # frame 2 sits at (312, 0, 670) with x up and z along world y; a3 = 1075 lifts frame 3 to z = 1745; row 4's
    # α = −90° turns z along world x, a = 225 lifts to 1970 and d4 = 1280 runs along x to 1592; rows 5 and 6 keep z
    # along world x, d6 = 215 and the 100 mm tool add 315: (1907, 0, 1970) mm.
    np.testing.assert_allclose(r["tool_m"], [1.907, 0.0, 1.970], atol=1e-9)


def test_cartesian_ends_on_the_ctraj_line_end() -> None:
    r = result_of("13_seed_cartesian.py")
    # DESIGN.md section 2: q1 ("X") moves the tool along world +y, q2 ("Y") along +x, q3 along z, and the tool sits
    # at (300, 0, 0) mm at q = 0; the line's end (300, 200, 150) mm with yaw 0 is q = [200 mm, 0, 150 mm, 0].
    np.testing.assert_allclose(r["q"], [0.2, 0.0, 0.15, 0.0], atol=1e-6)
    np.testing.assert_allclose(r["tool_m"], [0.3, 0.2, 0.15], atol=1e-6)
    # jtraj ends exactly at its goal [300, 200, 150, pi/4]
    np.testing.assert_allclose(r["q_jtraj_end"], [0.3, 0.2, 0.15, math.pi / 4], atol=1e-12)
    # the 10,000-sample cloud fills the box x 300..700, y 0..500, z 0..300 mm (DESIGN.md) to within a few mm
    lo, hi = np.array(r["workspace_lo_m"]), np.array(r["workspace_hi_m"])
    assert np.all(lo >= [0.3 - 1e-6, -1e-6, -1e-6]) and np.all(hi <= [0.7 + 1e-6, 0.5 + 1e-6, 0.3 + 1e-6])
    np.testing.assert_allclose(lo, [0.3, 0.0, 0.0], atol=0.005)
    np.testing.assert_allclose(hi, [0.7, 0.5, 0.3], atol=0.005)
