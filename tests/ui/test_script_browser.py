"""End to end in headless Chromium: a script's view.save_gif renders every row of its path in the connected browser
(the playback panel's render_gif) and writes an animated GIF whose frames show the robot moving."""

from __future__ import annotations

import io
import math
from pathlib import Path

import numpy as np
import pytest

import app
from app.script import HEADLESS_ENV

from .browser import chromium_page
from .test_script import scara

pytestmark = pytest.mark.browser


def test_save_gif_renders_in_the_connected_browser(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(HEADLESS_ENV, raising=False)
    view = app.show(scara(), port=0)
    try:
        with chromium_page(tmp_path / "profile", 900, 700) as page:
            page.goto(view.url)
            page.wait_for_selector("canvas", timeout=30_000)
            assert view.wait_for_browser(timeout=30)
            # J1 sweeps 120°: the arm crosses the view
            path = np.linspace([-math.pi / 3, 0.5, 0, 0.05], [math.pi / 3, 0.5, 0, 0.05], 6)
            out = view.save_gif(tmp_path / "demo.gif", path, size=(240, 180), fps=5)
        assert out == tmp_path / "demo.gif" and out.exists()
        import imageio.v3 as iio

        frames = iio.imread(io.BytesIO(out.read_bytes()), index=None, extension=".gif")
        assert frames.shape[0] == 6 and frames.shape[1:3] == (180, 240)  # one frame a row
        assert len({hash(np.asarray(f).tobytes()) for f in frames}) >= 4
        assert float(np.abs(frames[0].astype(float) - frames[-1].astype(float)).mean()) > 0.5
        np.testing.assert_allclose(view.q, path[-1])
    finally:
        view.close()
