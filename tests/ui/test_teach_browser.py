"""End to end in headless Chromium: the page loads, the 3D scene is drawn, a slider moves the tool in the readout."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from app.kinematics import fk
from app.ui.server import PendantServer

from .browser import canvas_pixels, chromium_page, slider_box, slider_for_label
from .conftest import ROBOTS, wait_until

pytestmark = pytest.mark.browser


def readout_xyz(page) -> list[float]:
    """The tool position in file units as the readout table shows it."""
    row = page.locator("tr", has_text="xyz [mm]").first
    text = row.locator("td").nth(1).inner_text()
    return [float(x) for x in re.findall(r"-?\d+\.\d+", text)]


def test_page_renders_and_slider_moves_tool(tmp_path: Path) -> None:
    server = PendantServer([ROBOTS], port=0, watch=False, default="scara.yaml")
    try:
        with chromium_page(tmp_path / "profile") as page:
            page.goto(server.url)
            page.get_by_text("J1 (R, °)").wait_for(timeout=60_000)
            robot = next(iter(server.sessions.values())).snapshot.scene.robots[0].robot

            # the canvas shows more than its background: the robot and grid are drawn
            def drawn() -> bool:
                px = canvas_pixels(page)
                background = np.median(px.reshape(-1, 3), axis=0)
                differs = np.abs(px.astype(int) - background).sum(axis=2) > 40
                return differs.mean() > 0.002

            assert wait_until(drawn, timeout=30)

            before = readout_xyz(page)
            np.testing.assert_allclose(before, fk(robot, robot.home)[:3, 3] * 1000, atol=0.01)

            box = slider_box(page, "J1 (R, °)")
            box.fill("45")
            box.press("Enter")
            expected = fk(robot, np.array([math.radians(45), 0, 0, 0]))[:3, 3] * 1000
            assert wait_until(lambda: np.allclose(readout_xyz(page), expected, atol=0.01), timeout=20)

            # dragging the slider's thumb with the keyboard, as a user can: one step (0.1°) per arrow press
            thumb = slider_for_label(page, "J2 (R, °)").locator("[role=slider]").first
            thumb.focus()
            for _ in range(10):
                thumb.press("ArrowRight")
            expected = fk(robot, np.radians([45, 1.0, 0, 0]) * np.array([1, 1, 1, 0]))[:3, 3] * 1000
            assert wait_until(lambda: np.allclose(readout_xyz(page), expected, atol=0.01), timeout=20)
            page.screenshot(path=str(tmp_path / "scara.png"))
    finally:
        server.stop()
