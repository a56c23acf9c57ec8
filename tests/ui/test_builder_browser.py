"""End to end in headless Chromium: open the robot builder, click "Add joint", and see the drawn robot change."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.ui.server import PendantServer

from .browser import canvas_pixels, chromium_page
from .conftest import ROBOTS, wait_until

pytestmark = pytest.mark.browser


def test_add_joint_in_the_page_changes_the_drawn_robot(tmp_path: Path) -> None:
    server = PendantServer([ROBOTS], port=0, watch=False, default="scara.yaml")
    try:
        with chromium_page(tmp_path / "profile") as page:
            page.goto(server.url)
            page.get_by_text("J1 (R, °)").wait_for(timeout=60_000)
            session = next(iter(server.sessions.values()))
            assert session.snapshot.scene is not None
            n_before = session.snapshot.scene.robots[0].robot.n

            def drawn() -> bool:
                px = canvas_pixels(page)
                background = np.median(px.reshape(-1, 3), axis=0)
                return (np.abs(px.astype(int) - background).sum(axis=2) > 40).mean() > 0.002

            assert wait_until(drawn, timeout=30)
            # the baseline for "changed": the canvas once two screenshots in a row agree (the scene is still)
            shots = [canvas_pixels(page)]

            def still() -> bool:
                shots.append(canvas_pixels(page))
                return np.array_equal(shots[-1], shots[-2])

            wait_until(still, timeout=10)
            before = shots[-1]

            page.get_by_text("Robot builder").click()  # the folder is collapsed by default
            page.get_by_role("button", name="Add joint").click()

            def one_more() -> bool:
                snap = session.state.snapshot()
                return snap.scene is not None and snap.scene.robots[0].robot.n == n_before + 1

            assert wait_until(one_more, timeout=20)
            assert session.snapshot.key == "(robot builder)"

            def changed() -> bool:
                diff = np.abs(canvas_pixels(page).astype(int) - before.astype(int)).sum(axis=2) > 40
                return diff.mean() > 0.001

            assert wait_until(changed, timeout=30)
            # the rebuilt builder stays open, on the new joint
            page.get_by_role("button", name="Add joint").wait_for(timeout=20_000)
            page.screenshot(path=str(tmp_path / "builder.png"))
    finally:
        server.stop()
