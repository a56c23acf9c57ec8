"""The password gate and presenter-only control, on a real server."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from app.ui import access
from app.ui.server import PendantServer
from app.ui.wsclient import WireClient

from .conftest import ROBOTS, connect, wait_until


@pytest.fixture(autouse=True)
def fast_failures(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(access, "FAIL_DELAY", 0.05)


def labels(client: WireClient) -> set[str]:
    return {str(p.get("label")) for p in client.gui.values() if p.get("label")}


def sign_in(client: WireClient, password: str) -> None:
    client.set_gui(client.find_gui("Password"), password)
    time.sleep(0.05)  # the text update and the click are separate messages, as in a browser
    client.click(client.find_gui("Sign in"))


def test_password_gate_shows_only_sign_in_until_correct() -> None:
    s = PendantServer([ROBOTS], port=0, watch=False, password="s3cret", default="scara.yaml")
    try:
        c = WireClient(s.port)
        assert c.wait_for(lambda: "Password" in labels(c))
        time.sleep(0.2)
        assert not s.sessions
        assert not any(str(n).startswith("/pendant") for n in c.nodes)  # no robot drawn
        assert not any(lab.startswith("J1") for lab in labels(c))
        sign_in(c, "wrong")
        assert c.wait_for(lambda: any("Wrong password" in str(p.get("_markdown", "")) for p in c.gui.values()))
        assert not s.sessions
        sign_in(c, "s3cret")
        assert wait_until(lambda: len(s.sessions) == 1)
        assert c.wait_for(lambda: any(lab.startswith("J1") for lab in labels(c)))
        # the server-wide GUI and scene stayed empty: nothing private went to every browser
        assert not s.viser.gui._container_handle_from_uuid["root"]._children
        c.close()
    finally:
        s.stop()


def test_presenter_drives_watchers_only_watch() -> None:
    s = PendantServer([ROBOTS], port=0, watch=False, shared=True, presenter_password="teach", default="scara.yaml")
    try:
        watcher, ws = connect(s)
        assert ws.read_only
        before = ws.state.snapshot().q[0].copy()
        j1 = watcher.find_gui("J1")
        with watcher._cond:
            watcher.gui[j1]["value"] = 77.0  # what the browser shows after its own move
        watcher.set_gui(j1, 77.0)  # a hostile watcher sends a slider value anyway
        # refused, and the slider is put back to the state's value in that browser
        assert watcher.wait_for(lambda: watcher.gui[j1]["value"] == pytest.approx(math.degrees(before[0])))
        np.testing.assert_array_equal(ws.state.snapshot().q[0], before)
        picker = watcher.find_gui("Robot file")
        shown = watcher.gui[picker]["value"]
        other = next(o for o in watcher.gui[picker]["options"] if o != shown)
        with watcher._cond:
            watcher.gui[picker]["value"] = other
        watcher.set_gui(picker, other)  # nor may it show the class another robot
        assert watcher.wait_for(lambda: watcher.gui[picker]["value"] == shown)
        assert ws.state.snapshot().key == ws.snapshot.key and ws.snapshot.scene.robots[0].robot.name == "SCARA"
        presenter, ps = connect(s)
        watching_j1 = presenter.find_gui("J1")  # it watches until it signs in
        sign_in(presenter, "teach")
        assert wait_until(lambda: ps.role == "presenter")

        def rebuilt() -> bool:  # the widgets were made again with the presenter's rights: a new J1 slider
            try:
                return presenter.find_gui("J1") != watching_j1
            except KeyError:
                return False

        assert presenter.wait_for(rebuilt)
        presenter.set_gui(presenter.find_gui("J1"), 33.0)
        assert wait_until(lambda: abs(ws.state.snapshot().q[0][0] - math.radians(33)) < 1e-12)
        uuid = watcher.find_gui("J1")
        assert watcher.wait_for(lambda: watcher.gui[uuid]["value"] == pytest.approx(33.0))
        watcher.close()
        presenter.close()
    finally:
        s.stop()


def test_presenter_password_needs_shared() -> None:
    with pytest.raises(ValueError, match="--shared"):
        PendantServer([ROBOTS], port=0, watch=False, presenter_password="x")


def test_check_is_exact() -> None:
    a = access.Access("pw", "boss")
    assert a.check("pw") == "watcher" and a.check("boss") == "presenter"
    assert a.check("pw ") is None and a.check(None) is None and a.check("x" * 10_000) is None


def test_guessing_browsers_hold_no_worker_threads(monkeypatch: pytest.MonkeyPatch) -> None:
    """40 browsers guessing at once (more than viser's 32 worker threads) wait out their delay without a thread:
    a signed-in tab's button, a callback on those workers, still answers at once, and every guess still costs the
    full delay."""
    monkeypatch.setattr(access, "FAIL_DELAY", 3.0)
    s = PendantServer([ROBOTS], port=0, watch=False, password="s3cret", default="scara.yaml")
    guessers: list[WireClient] = []
    try:
        me = WireClient(s.port)
        assert me.wait_for(lambda: "Password" in labels(me))
        sign_in(me, "s3cret")
        assert wait_until(lambda: len(s.sessions) == 1)
        assert me.wait_for(lambda: "Pose" in labels(me))
        session = next(iter(s.sessions.values()))
        robot = session.snapshot.scene.robots[0].robot
        session.set_q(0, np.array(robot.home) + 0.1)
        guessers = [WireClient(s.port) for _ in range(40)]
        for g in guessers:
            assert g.wait_for(lambda g=g: "Password" in labels(g))
            g.set_gui(g.find_gui("Password"), "guess")
        time.sleep(0.2)
        t_guess = time.monotonic()
        for g in guessers:
            g.click(g.find_gui("Sign in"))
        time.sleep(0.3)  # every guess is waiting out its delay now
        t0 = time.monotonic()
        me.click(me.find_gui("Pose"), "Home")
        assert wait_until(lambda: np.allclose(session.state.snapshot().q[0], robot.home), timeout=1.5)
        assert time.monotonic() - t0 < 1.5
        for g in guessers:
            assert g.wait_for(lambda g=g: any("Wrong password" in str(p.get("_markdown", "")) for p in g.gui.values()))
        assert time.monotonic() - t_guess >= 3.0
        assert len(s.sessions) == 1
    finally:
        for g in guessers:
            g.close()
        s.stop()
