"""Headless Debian Chromium driven by Playwright, for the end-to-end tests (no browser is ever downloaded)."""

from __future__ import annotations

import io
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
import pytest

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


PANEL_MARGIN = 24  # [px] the control panel's frame left of its scrolling column


def require_chromium() -> None:
    """Skip when Chromium is missing on a developer machine; in CI (CI=true) a missing browser is a failure."""
    if not Path(CHROMIUM).exists():
        if os.environ.get("CI") == "true":
            pytest.fail(f"Chromium not found at {CHROMIUM}; .ci/run installs Debian's chromium")
        pytest.skip("Debian's chromium is not installed")


@contextmanager
def chromium_page(user_data_dir: Path, width: int = 1280, height: int = 800) -> Iterator[Any]:
    """A page in a fresh headless Chromium profile (Playwright passes --headless and the profile directory)."""
    require_chromium()
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(
            str(user_data_dir),
            executable_path=CHROMIUM,
            args=FLAGS,
            headless=True,
            viewport={"width": width, "height": height},
        )
        try:
            yield ctx.new_page()
        finally:
            ctx.close()


def canvas_pixels(page: Any) -> np.ndarray:
    """The 3D canvas left of the control panel as an (H, W, 3) uint8 array, from a screenshot of that box. The canvas
    spans the whole page and the panel is drawn over its right edge: a panel that scrolled (Playwright scrolls an
    element into view to click it) or redrew its text changed the "canvas" as much as a ghost robot did."""
    import imageio.v3 as iio

    # a page screenshot clipped to the box: an element screenshot first waits for two animation frames with the same
    # box, which a software-rendered scene on a loaded machine may not give within the timeout
    box = page.locator("canvas").first.bounding_box()
    panel = page.locator(".mantine-ScrollArea-viewport").first.bounding_box()
    if panel is not None and box["x"] < panel["x"] - PANEL_MARGIN < box["x"] + box["width"]:
        box = {**box, "width": panel["x"] - PANEL_MARGIN - box["x"]}
    png = page.screenshot(clip=box)
    return np.asarray(iio.imread(io.BytesIO(png)))[..., :3]


def slider_for_label(page: Any, label: str) -> Any:
    """The slider of the GUI row labelled `label` (viser labels point at their widget by id)."""
    target = page.locator("label", has_text=label).first.get_attribute("for")
    return page.locator(f'[id="{target}"]')


def slider_box(page: Any, label: str) -> Any:
    """The number box beside the slider labelled `label`."""
    return slider_for_label(page, label).locator("xpath=..").locator("input:not([type=hidden])").first


def drawn_matrices(page: Any, names: list[str]) -> dict[str, np.ndarray]:
    """The (4, 4) world transform three.js composes for each scene node named, as drawn now (viser's client exposes
    its node objects to tests as window.__viserMutable.nodeRefFromName); relative to the node "/pendant/world" (our
    world frame), so viser's own root transform cancels. Nodes the browser has not mounted are left out."""
    got = page.evaluate(
        """(names) => {
            const refs = (window.__viserMutable || {}).nodeRefFromName || {};
            const out = {};
            for (const name of ['/pendant/world', ...names]) {
                const obj = refs[name];
                if (!obj) continue;
                obj.updateWorldMatrix(true, false);
                out[name] = Array.from(obj.matrixWorld.elements);
            }
            return out;
        }""",
        names,
    )
    if "/pendant/world" not in got:
        return {}
    # three.js stores matrices column-major
    world_inv = np.linalg.inv(np.asarray(got.pop("/pendant/world")).reshape(4, 4).T)
    return {k: world_inv @ np.asarray(v).reshape(4, 4).T for k, v in got.items()}


def drawn_pixels(page: Any, names: list[str]) -> dict[str, np.ndarray]:
    """Where on the canvas three.js draws each named scene node's origin now: (x, y) [CSS px, y down, from the canvas's
    top-left], through the browser's own camera (window.__viserMutable.camera: its world inverse and projection
    matrices). Nodes the browser has not mounted are left out."""
    got = page.evaluate(
        """(names) => {
            const m = window.__viserMutable || {};
            const refs = m.nodeRefFromName || {}, cam = m.camera, canvas = m.canvas;
            if (!cam || !canvas) return null;
            cam.updateMatrixWorld(true);
            const out = {};
            for (const name of names) {
                const obj = refs[name];
                if (!obj) continue;
                obj.updateWorldMatrix(true, false);
                out[name] = Array.from(obj.matrixWorld.elements).slice(12, 15);
            }
            const box = canvas.getBoundingClientRect();
            return {nodes: out, view: Array.from(cam.matrixWorldInverse.elements),
                    proj: Array.from(cam.projectionMatrix.elements), size: [box.width, box.height]};
        }""",
        names,
    )
    if not got:
        return {}
    # three.js stores matrices column-major; normalised device coordinates run -1 … 1, y up
    M = np.asarray(got["proj"]).reshape(4, 4).T @ np.asarray(got["view"]).reshape(4, 4).T
    w, h = got["size"]
    out = {}
    for name, p in got["nodes"].items():
        clip = M @ np.array([*p, 1.0])
        ndc = clip[:3] / clip[3]
        out[name] = np.array([(ndc[0] + 1) / 2 * w, (1 - ndc[1]) / 2 * h])
    return out


def rgb(hex_color: str) -> np.ndarray:
    return np.array([int(hex_color[k : k + 2], 16) for k in (1, 3, 5)])


def png(data: bytes) -> np.ndarray:
    import imageio.v3 as iio

    return np.asarray(iio.imread(io.BytesIO(data)))[..., :3].astype(int)


def near(px: np.ndarray, color: np.ndarray, tol: int = 40) -> np.ndarray:
    """Mask of pixels within tol (sum of channel differences) of color: anti-aliased lines blend at their edges."""
    return np.abs(px - color).sum(axis=-1) < tol


def chart_canvases(page: Any) -> list[np.ndarray]:
    """What each uPlot chart has drawn on its canvas (curves, grid and axes; the legend is HTML below it), as
    (H, W, 3) read from the canvas itself: a screenshot of the page waits for the software-rendered 3D view."""
    import base64

    urls = page.evaluate(
        "() => Object.values(window.__viserTestpoints?.uplots ?? {}).map(({chart}) => chart.ctx.canvas.toDataURL())"
    )
    # a chart not laid out yet has a 0 × 0 canvas, whose data URL is "data:," (no image): left out
    return [png(base64.b64decode(u.split(",", 1)[1])) for u in urls if u != "data:,"]


def on_top(data: tuple[np.ndarray, ...]) -> list[int]:
    """Indices (from 0) of a chart's joint series that no later one covers: uPlot draws the series in order, so a
    curve equal to a later one is hidden under it. data: (t, y_1, …, y_k, playhead) as sent."""
    ys = data[1:-1]
    span = max(float(np.ptp(np.concatenate(ys))), 1e-9)
    return [k for k, y in enumerate(ys) if not any(np.allclose(y, z, atol=0.01 * span) for z in ys[k + 1 :])]


def curves_drawn(page: Any, plots: list[Any]) -> bool:
    """Every chart on the page shows the colour of each of its joint series that no later one covers (at least 30
    pixels of it). plots: the server's chart handles, in the order they were made."""
    from app.ui.plots import SERIES_COLORS

    shots = chart_canvases(page)
    return len(shots) == len(plots) and all(
        near(px, rgb(SERIES_COLORS[k])).sum() >= 30 for px, p in zip(shots, plots) for k in on_top(p.data)
    )
