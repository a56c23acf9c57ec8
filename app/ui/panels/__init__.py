"""The panels of a tab, one a module. Each is built from a snapshot and refreshed on every state change."""

from __future__ import annotations

from typing import TYPE_CHECKING

from .base import Panel
from .picker import PickerPanel
from .readout import ReadoutPanel
from .teach import TeachPanel
from .view import ViewPanel

if TYPE_CHECKING:
    pass

# Order of the folders in the control panel.
PANELS: tuple[type[Panel], ...] = (PickerPanel, TeachPanel, ReadoutPanel, ViewPanel)

__all__ = ["PANELS", "Panel"]
