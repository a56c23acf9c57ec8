"""The live readout: tool pose (file units and metres, RPY, quaternion, 4 × 4), q, manipulability and condition."""

from __future__ import annotations

import html

import numpy as np

from app.kinematics import Robot, fk
from app.kinematics.jacobian import task_measures
from app.kinematics.poses import frame_poses
from app.kinematics.transforms import matrix_to_rpy

from ..state import Snapshot
from .base import Panel


def fmt(values: np.ndarray, digits: int = 3) -> str:
    """Numbers with a fixed number of decimals; a value that rounds to zero is shown as 0, never -0."""
    out = []
    for v in np.atleast_1d(values):
        s = f"{float(v):.{digits}f}"
        out.append(s.lstrip("-") if float(s) == 0 else s)
    return ", ".join(out)


def pose_snippet(robot: Robot, q: np.ndarray) -> str:
    """The pose as a YAML/Python line in file units, ready to paste into a robot file or script."""
    return f"q = [{fmt(robot.to_file_units(q), 4)}]  # {robot.name}, {robot.units.length}/{robot.units.angle}"


def copy_html(label: str, text: str) -> str:
    """A read-only text field with a one-click copy button (clipboard API, falling back to execCommand)."""
    t = html.escape(text)
    return (
        '<div style="display:flex;gap:4px;align-items:center">'
        f'<input readonly value="{t}" style="flex:1;font-family:monospace;font-size:11px" '
        'onclick="this.select()"/>'
        '<button style="font-size:11px" onclick="const i=this.previousElementSibling;i.select();'
        "if(navigator.clipboard){navigator.clipboard.writeText(i.value)}else{document.execCommand('copy')}\">"
        f"{html.escape(label)}</button></div>"
    )


class ReadoutPanel(Panel):
    def build(self, snap: Snapshot) -> None:
        self.items = []
        if snap.scene is None:
            return
        gui = self.gui
        self.folder = gui.add_folder(self.tr("readout.title"))
        with self.folder:
            for sr in snap.scene.robots:
                md = gui.add_markdown("")
                cp = gui.add_html("")
                self.items.append((sr.robot, md, cp))

    def refresh(self, snap: Snapshot) -> None:
        tr = self.tr
        for (robot, md, cp), q in zip(self.items, snap.q):
            T = fk(robot, q)
            tool = frame_poses(robot, q)[-1]  # position and quaternion in one compiled call
            L = robot.units.length
            p = tool[:3]
            rpy = np.rad2deg(matrix_to_rpy(T))
            w, c = task_measures(robot, q)
            mask = "".join(ax if m else "·" for ax, m in zip(("x", "y", "z", "rx", "ry", "rz"), robot.task_mask))
            matrix = "\n".join("  ".join(f"{v:9.4f}" for v in row) for row in T)
            md.content = "\n".join(
                [
                    f"**{html.escape(robot.name)}** — {tr('readout.tool')}",
                    "",
                    f"| | |\n|---|---|\n| xyz [{L}] | {fmt(p / robot.units.length_scale, 2 if L == 'mm' else 4)} |",
                    *([f"| xyz [m] | {fmt(p, 4)} |"] if L != "m" else []),
                    f"| RPY [°] | {fmt(rpy, 2)} |",
                    f"| quat wxyz | {fmt(tool[3:], 4)} |",
                    f"| q | {fmt(robot.to_file_units(q), 2)} |",
                    f"| {tr('readout.manipulability')} | {w:.4g} |",
                    f"| {tr('readout.condition')} | {'∞' if not np.isfinite(c) else f'{c:.3g}'} |",
                    f"| {tr('readout.task_rows')} | {mask}"
                    + (f" ({tr('readout.derived')})" if robot.task_mask_derived else "")
                    + " |",
                    "",
                    "```\n" + matrix + "\n```",
                ]
            )
            cp.content = copy_html(tr("readout.copy"), pose_snippet(robot, q))
