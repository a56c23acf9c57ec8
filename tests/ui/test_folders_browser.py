"""In headless Chromium: a robot builder edit keeps the folders the student collapsed and the panel's scroll position
(issue #18 item 6: the builder jumped from y = 55 to y = 1787 after one edit, every folder open again)."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.ui.panels.builder import BuilderPanel
from app.ui.server import PendantServer

from .browser import chromium_page
from .conftest import ROBOTS, wait_until

pytestmark = pytest.mark.browser

# The control panel's scrolling column, the y of a folder header in it, and the height of a folder (its Paper).
LAYOUT_JS = """(label) => {
  const vp = document.querySelector('.mantine-ScrollArea-viewport');
  const headers = [...document.querySelectorAll('.mantine-Paper-root')].filter(
    (el) => el.firstChild && el.firstChild.nodeType === 3 && el.firstChild.textContent === label);
  const header = headers[0];
  return {scrollTop: vp.scrollTop, y: header.getBoundingClientRect().top - vp.getBoundingClientRect().top,
          folderHeight: header.parentElement.getBoundingClientRect().height};
}"""
# A click on a folder header, in the page (Playwright's pointer click waits for frames a software-rendered WebGL
# canvas is slow to give on a loaded machine; the header's own click handler is what matters).
CLICK_JS = """(label) => [...document.querySelectorAll('.mantine-Paper-root')].find(
    (el) => el.firstChild && el.firstChild.nodeType === 3 && el.firstChild.textContent === label).click()"""
# The column's lowest height from now on, in every frame drawn (a ResizeObserver reports once a frame after layout).
WATCH_HEIGHT_JS = """() => {
  const vp = document.querySelector('.mantine-ScrollArea-viewport');
  window.pendantMinHeight = vp.scrollHeight;
  if (window.pendantHeightWatch) window.pendantHeightWatch.disconnect();
  window.pendantHeightWatch = new ResizeObserver(() => {
    window.pendantMinHeight = Math.min(window.pendantMinHeight, vp.scrollHeight); });
  window.pendantHeightWatch.observe(vp.firstElementChild);
  return vp.scrollHeight;
}"""
SCROLL_JS = """([label, y]) => {
  const vp = document.querySelector('.mantine-ScrollArea-viewport');
  const header = [...document.querySelectorAll('.mantine-Paper-root')].find(
    (el) => el.firstChild && el.firstChild.nodeType === 3 && el.firstChild.textContent === label);
  vp.scrollTop += header.getBoundingClientRect().top - vp.getBoundingClientRect().top - y;
}"""


@pytest.mark.timeout(900)
def test_a_builder_edit_keeps_collapsed_folders_and_the_scroll_position(tmp_path: Path) -> None:
    server = PendantServer([ROBOTS], port=0, watch=False, default="scara.yaml")
    try:
        with chromium_page(tmp_path / "profile") as page:
            page.goto(server.url)
            page.get_by_text("J1 (R, °)").wait_for(timeout=120_000)
            session = next(iter(server.sessions.values()))
            layout = lambda label: page.evaluate(LAYOUT_JS, label)  # noqa: E731

            def scrolled_to(label: str, y: float) -> bool:
                """Scroll the folder's header to y and say whether it is there: the builder's widgets arrive over a
                few frames, and until the last one the column may be too short to scroll that far."""
                page.evaluate(SCROLL_JS, [label, y])
                return abs(layout(label)["y"] - y) < 2

            open_teach = layout("Teach")["folderHeight"]
            page.evaluate(CLICK_JS, "Teach")  # collapse Teach
            heights: list[float] = []

            def collapsed_and_still() -> bool:
                """Teach's height below a third of its open one and the same as 0.3 s before (its collapse animates)."""
                heights.append(layout("Teach")["folderHeight"])
                page.wait_for_timeout(300)
                return heights[-1] < open_teach / 3 and layout("Teach")["folderHeight"] == heights[-1]

            assert wait_until(collapsed_and_still, timeout=30)
            collapsed = heights[-1]
            page.evaluate(CLICK_JS, "Robot builder")  # open the builder (collapsed by default)
            page.get_by_role("button", name="Add joint").wait_for(timeout=60_000)
            assert wait_until(lambda: scrolled_to("Robot builder", 55), timeout=10)
            assert layout("Robot builder")["scrollTop"] > 100  # the panel is really scrolled

            page.screenshot(path=str(tmp_path / "before_edit.png"))

            def edit(a: int) -> tuple[dict, dict]:
                """Set J1's a [mm] in the page; the layout before and after the rebuilt widgets arrive."""
                assert wait_until(lambda: scrolled_to("Robot builder", 55), timeout=10)
                before = layout("Robot builder")
                height = page.evaluate(WATCH_HEIGHT_JS)
                panel = session.panel(BuilderPanel)
                box = page.locator(f'[id="{panel.numbers["a"]._impl.uuid}"]')  # viser gives an input its widget's id
                box.fill(str(a))  # viser sends a number box's value as it changes: the edit is taken at once
                assert wait_until(lambda: session.panel(BuilderPanel) is not panel, timeout=60)  # the tab rebuilt
                new_box = page.locator(f'[id="{session.panel(BuilderPanel).numbers["a"]._impl.uuid}"]')
                new_box.wait_for(timeout=60_000)
                assert new_box.input_value() == str(a) and session.panel(BuilderPanel).doc.draft["joints"][0]["a"] == a
                page.wait_for_timeout(1000)  # let the rebuilt widgets settle
                # drawn whole in one frame: a rebuild applied over several frames empties the column first, and the
                # browser clamps the scroll position to what is left (viser's 128-message windows, session.ONE_WINDOW)
                lowest = page.evaluate("() => window.pendantMinHeight")
                assert lowest > 0.9 * height, (height, lowest)
                return before, layout("Robot builder")

            # The first edit shows the robot being built instead of scara.yaml: the folders above the builder follow
            # it (the picker says "not saved", the file's program is no longer offered), so the builder may move by
            # what they change; before the fix it went to the top of the column and Teach opened again.
            before, after = edit(420)
            page.screenshot(path=str(tmp_path / "after_first_edit.png"))
            assert abs(after["y"] - before["y"]) < 80, (before, after)
            assert layout("Teach")["folderHeight"] == pytest.approx(collapsed, abs=2)  # still collapsed
            # a further edit changes nothing above the builder: nothing moves
            before, after = edit(430)
            page.screenshot(path=str(tmp_path / "after_second_edit.png"))
            assert abs(after["scrollTop"] - before["scrollTop"]) < 2, (before, after)
            assert abs(after["y"] - before["y"]) < 2, (before, after)
            assert layout("Teach")["folderHeight"] == pytest.approx(collapsed, abs=2)
    finally:
        server.stop()
