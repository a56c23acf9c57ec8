"""End to end in headless Chromium: the viewer renders the scene, the playback panel records a GIF of a short
program from the browser's camera (client.get_render), and the GIF has several distinct frames."""

from __future__ import annotations

import io
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from app.robotfile.program import Move, Program, Waypoint
from app.ui.panels.playback import PlaybackPanel
from app.ui.panels.program import ProgramPanel
from app.ui.server import PendantServer

from .browser import chromium_page
from .conftest import ROBOTS, wait_until

pytestmark = pytest.mark.browser


@pytest.fixture
def browser_page(tmp_path: Path) -> Iterator[object]:
    with chromium_page(tmp_path / "ud", width=1000, height=700) as page:
        yield page


def test_gif_of_a_short_playback(browser_page) -> None:
    page = browser_page
    server = PendantServer([ROBOTS], port=0, watch=False, default="scara.yaml")
    try:
        page.goto(server.url)
        page.wait_for_selector("canvas", timeout=30_000)
        assert wait_until(lambda: len(server.sessions) == 1, timeout=30)
        (session,) = server.sessions.values()
        assert wait_until(lambda: any(isinstance(p, PlaybackPanel) for p in session.panels), timeout=30)
        program = next(p for p in session.panels if isinstance(p, ProgramPanel))
        playback = next(p for p in session.panels if isinstance(p, PlaybackPanel))
        robot = program.robot
        assert robot is not None
        # a 1-second swing of J1 through 120°: the arm visibly sweeps across the view
        a = robot.from_file_units([-60.0, 30.0, 0.0, 50.0])
        b = robot.from_file_units([60.0, 30.0, 0.0, 50.0])
        program.doc.replace_with(
            Program(
                "swing",
                "scara.yaml",
                (Waypoint("a", a), Waypoint("b", b)),
                (Move("MoveJ", "b", "quintic", duration=1.0, speed_pct=None),),
                units=robot.units,
                start="a",
            )
        )
        assert playback.load_source("program")
        thread = playback.record_gif(240, 180, 5)
        assert thread is not None
        thread.join(timeout=90)
        assert not thread.is_alive()
        assert playback.last_gif is not None, playback.status.content
        import imageio.v3 as iio

        frames = iio.imread(io.BytesIO(playback.last_gif), index=None, extension=".gif")
        assert frames.shape[0] == 6 and frames.shape[1:3] == (180, 240)  # 0, 0.2, ..., 1.0 s at 5 fps
        distinct = {hash(np.asarray(f).tobytes()) for f in frames}
        assert len(distinct) >= 4, f"only {len(distinct)} distinct frames"
        assert float(np.abs(frames[0].astype(float) - frames[-1].astype(float)).mean()) > 0.5  # the arm moved
        assert playback.progress.value == pytest.approx(100.0)
    finally:
        server.stop()
