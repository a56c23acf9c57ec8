"""Who may see and drive the pendant: an optional password, and in shared mode an optional presenter password.

A browser that has not signed in sees only a sign-in box, built on its own client.gui (viser sends server.gui and
server.scene to every browser, so nothing goes there). Passwords are compared in constant time and a failed attempt
costs a short delay. Roles: "user" (drives its own robot, or the shared one when there is no presenter password),
"presenter" (drives the shared robot), "watcher" (sees the shared robot, cannot move it).
"""

from __future__ import annotations

import asyncio
import hmac
import threading
from collections.abc import Callable
from dataclasses import dataclass

import viser

from .i18n import Translator

FAIL_DELAY = 1.0  # seconds a wrong password costs (slows guessing: one attempt at a time per browser)
MAX_PASSWORD = 256  # characters: anything longer is refused unread


def _same(given: str, expected: str) -> bool:
    return hmac.compare_digest(given.encode("utf-8", "replace"), expected.encode("utf-8"))


@dataclass(frozen=True)
class Access:
    """The server's access rules. password: needed to see anything; presenter_password: needed to drive in
    shared mode (everyone else watches)."""

    password: str | None = None
    presenter_password: str | None = None

    @property
    def open(self) -> bool:
        """True when a browser needs no sign-in to see the pendant."""
        return not self.password

    def default_role(self) -> str:
        """The role of a browser that has not signed in (when it may see the pendant at all)."""
        return "watcher" if self.presenter_password else "user"

    def check(self, given: object) -> str | None:
        """The role a password gives, or None. Both passwords are always compared (no timing hint which matched)."""
        if not isinstance(given, str) or len(given) > MAX_PASSWORD:
            return None
        presenter = bool(self.presenter_password) and _same(given, self.presenter_password or "")
        user = bool(self.password) and _same(given, self.password or "")
        if presenter:
            return "presenter"
        if user:
            return self.default_role()
        return None


class SignInBox:
    """The sign-in form on one client's private GUI. on_success(role) runs once the password is right."""

    def __init__(
        self,
        client: viser.ClientHandle,
        access: Access,
        tr: Translator,
        on_success: Callable[[str], None],
        presenter_only: bool = False,
    ) -> None:
        self.client, self.access, self.tr, self.on_success = client, access, tr, on_success
        self._busy = False
        self._done = False
        gui = client.gui
        title = tr("access.presenter_title") if presenter_only else tr("access.title")
        self.folder = gui.add_folder(title, order=-100)
        with self.folder:
            if not presenter_only:
                gui.add_markdown(tr("access.intro"))
            self.password = gui.add_text(tr("access.password"), "", hint=tr("access.password_hint"))
            self.button = gui.add_button(tr("access.sign_in"))
            self.status = gui.add_markdown("")
        self.button.on_click(self._submit)

    async def _submit(self, event: viser.GuiEvent) -> None:
        """A click, on viser's event loop: a wrong password waits out its delay there (asyncio.sleep), so a room of
        guessing browsers holds none of viser's worker threads, which every other tab's callbacks need."""
        if self._busy or self._done:  # one attempt at a time per browser; the loop runs one callback at a time
            return
        self._busy = True
        try:
            role = self.access.check(self.password.value)
            self.password.value = ""
            if role is None:
                await asyncio.sleep(FAIL_DELAY)
                self.status.content = self.tr("access.wrong")
                return
            self._done = True
            self.folder.remove()
        finally:
            self._busy = False
        # building the pendant takes tens of milliseconds: not on the loop that serves every tab
        threading.Thread(target=self.on_success, args=(role,), name="pendant-sign-in", daemon=True).start()
