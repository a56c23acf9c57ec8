"""For watchers of a shared pendant: a read-only banner and the presenter sign-in."""

from __future__ import annotations

from ..access import SignInBox
from ..state import Snapshot
from .base import Panel


class AccessPanel(Panel):
    def build(self, snap: Snapshot) -> None:
        if not self.session.read_only:
            return
        self.gui.add_markdown("👁 " + self.tr("access.watching"), order=-50)
        if self.session.server.access.presenter_password:
            SignInBox(self.session.client, self.session.server.access, self.tr, self._signed_in, presenter_only=True)

    def _signed_in(self, role: str) -> None:
        if role == "presenter":
            self.session.promote(role)
