"""Render the documentation screenshots from a running Pendant in headless Debian Chromium.

    python docs/screenshots.py            # writes docs/screenshot.png, docs/dh-frames.png, docs/screenshot-zh.png

Each picture is the real GUI: a PendantServer on a free port, a Playwright-driven Chromium, the state set through the
same session API the widgets use.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
from playwright.sync_api import sync_playwright

from app.ui.scene import Toggles
from app.ui.server import PendantServer

HERE = Path(__file__).resolve().parent
ROBOTS = HERE.parent / "robots"
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


def shoot(key: str, out: Path, setup=None, lang: str = "en") -> None:  # type: ignore[no-untyped-def]
    server = PendantServer([ROBOTS], port=0, watch=False, default=key, lang=lang)
    try:
        with sync_playwright() as p:
            ctx = p.chromium.launch_persistent_context(
                tempfile.mkdtemp(),
                executable_path="/usr/bin/chromium",
                args=FLAGS,
                headless=True,
                viewport={"width": 1400, "height": 860},
            )
            page = ctx.new_page()
            page.goto(server.url)
            page.locator("canvas").first.wait_for(timeout=60_000)
            deadline = time.time() + 30
            while not server.sessions and time.time() < deadline:
                time.sleep(0.1)
            session = next(iter(server.sessions.values()))
            if setup is not None:
                setup(session)
            # viser warns about software WebGL (headless Chromium has no GPU): not part of Pendant's GUI
            page.add_style_tag(content="#webgl-software-rendering { display: none !important; }")
            page.wait_for_timeout(4000)
            page.screenshot(path=str(out))
            ctx.close()
    finally:
        server.stop()
    print(f"wrote {out}")


def scara_pose(session) -> None:  # type: ignore[no-untyped-def]
    session.set_all([np.array([np.radians(30), np.radians(-40), np.radians(20), 0.06])])


def dh_view(session) -> None:  # type: ignore[no-untyped-def]
    session.set_toggles(Toggles(joint_frames=False, world_frame=True, grid=True, tool_frame=True, dh_frames=True))
    session.set_all([np.radians([20, -30, 40, 0, 30, 0])])


def main() -> None:
    shoot("scara.yaml", HERE / "screenshot.png", scara_pose)
    shoot("fanuc.yaml", HERE / "dh-frames.png", dh_view)
    shoot("scara.yaml", HERE / "screenshot-zh.png", scara_pose, lang="zh")


if __name__ == "__main__":
    main()
