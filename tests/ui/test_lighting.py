"""The scene is lit without image-based lighting (issue #19): viser's default environment map cost headless Chromium
(software WebGL) ~20 s of a blocked page before the sliders were drawn, measured 2026-12-17 (33 s -> 15 s from spawn to
drawn sliders at load ~5). A hemisphere light from the scene's up lights the robots instead."""

from __future__ import annotations

import numpy as np
import pytest

from app.ui.server import PendantServer

from .conftest import ROBOTS, connect


@pytest.mark.parametrize(("default", "up"), [("scara.yaml", (0, 0, 1)), ("walker.yaml", (0, 0, -1))])
def test_no_environment_map_and_a_sky_light_from_up(default: str, up: tuple[float, float, float]) -> None:
    server = PendantServer([ROBOTS], port=0, watch=False, default=default)
    try:
        client, _session = connect(server)
        try:
            assert client.wait_for(lambda: "/pendant/light" in client.nodes)
            # viser's client draws its built-in map unless told otherwise: the message must come, without an image
            assert client.environment is not None
            assert client.environment["hdri_data"] is None
            light = client.nodes["/pendant/light"]
            assert light["type"] == "HemisphereLightMessage"
            assert light["props"]["intensity"] > 0
            np.testing.assert_allclose(client.positions["/pendant/light"], up)
        finally:
            client.close()
    finally:
        server.stop()
