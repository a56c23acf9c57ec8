"""End to end in headless Chromium: the Chinese interface renders its CJK text (a CJK font is installed)."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from app.ui.i18n import t
from app.ui.server import PendantServer

from .browser import chromium_page
from .conftest import ROBOTS

pytestmark = pytest.mark.browser


def glyph_image(page, text: str) -> np.ndarray:
    """A screenshot of `text` in a span of its own, as an array."""
    import imageio.v3 as iio

    page.evaluate(
        """(text) => {
            let el = document.getElementById('glyph-probe');
            if (!el) { el = document.createElement('span'); el.id = 'glyph-probe';
                       el.style.cssText = 'position:fixed;left:10px;top:10px;font-size:48px;'
                                        + 'background:#fff;color:#000;z-index:99999';
                       document.body.appendChild(el); }
            el.textContent = text; }""",
        text,
    )
    return np.asarray(iio.imread(io.BytesIO(page.locator("#glyph-probe").screenshot())))[..., :3]


def test_chinese_screenshot_renders_cjk(tmp_path: Path) -> None:
    server = PendantServer([ROBOTS], port=0, watch=False, default="scara.yaml", lang="zh")
    try:
        with chromium_page(tmp_path / "profile") as page:
            page.goto(server.url)
            page.get_by_text(t("zh", "teach.title"), exact=True).first.wait_for(timeout=60_000)
            assert page.get_by_text(t("zh", "picker.robot"), exact=True).count() >= 1
            page.screenshot(path=str(tmp_path / "zh.png"))
            # Without a CJK font every character is the same "missing glyph" box: two different Chinese words
            # then render identically, like characters from a private-use plane that no font covers.
            a, b = glyph_image(page, "示教器"), glyph_image(page, "机器人")
            missing1, missing2 = (
                glyph_image(page, "\U000f0001\U000f0002\U000f0003"),
                glyph_image(page, "\U000f0004\U000f0005\U000f0006"),
            )
            assert a.shape == b.shape and missing1.shape == missing2.shape
            assert np.array_equal(missing1, missing2)  # the probe itself: no font, identical boxes
            assert not np.array_equal(a, b), "Chinese characters render as identical boxes: no CJK font"
            assert (a < 128).any()  # something dark was drawn
    finally:
        server.stop()
