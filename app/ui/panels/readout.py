"""The live readout: tool pose (file units and metres, RPY, quaternion, 4 × 4), q, manipulability and condition."""

from __future__ import annotations

import html

import numpy as np
import viser

from app.kinematics import Robot, fk, fk_frames
from app.kinematics.ik_analytic import label
from app.kinematics.poses import frame_poses
from app.kinematics.transforms import matrix_to_rpy
from app.robotfile.xacro_in import is_urdf_source

from ..state import Snapshot
from .base import Panel, show
from .solutions import config_text
from .torques import TorqueView


def fixed(v: float, digits: int, width: int = 0) -> str:
    """One number with a fixed number of decimals, right-aligned in `width`; a value that rounds to zero is shown as 0,
    never -0."""
    return f"{round(v, digits) + 0.0:{width}.{digits}f}"  # rounded first, so -0.00001 is -0.0, and -0.0 + 0.0 is 0.0


def fmt(values: np.ndarray, digits: int = 3) -> str:
    """Numbers with a fixed number of decimals, comma-separated (see fixed)."""
    return ", ".join(fixed(v, digits) for v in np.atleast_1d(np.asarray(values, dtype=np.float64)).tolist())


def pose_snippet(robot: Robot, q: np.ndarray) -> str:
    """The pose as a YAML/Python line in file units, ready to paste into a robot file or script."""
    return f"q = [{fmt(robot.to_file_units(q), 4)}]  # {robot.name}, {robot.units.length}/{robot.units.angle}"


COPY_ROW_CHARS = 30  # characters of 11 px monospace in a row of the copy field at the default width (with margin)


def copy_html(label: str, text: str) -> str:
    """A read-only text field with a one-click copy button (clipboard API, falling back to execCommand). The field
    wraps (a textarea of as many rows as the text needs, COPY_ROW_CHARS a row): a one-line field hid most of a
    6-axis q."""
    t = html.escape(text)
    rows = max(1, -(-len(text) // COPY_ROW_CHARS))
    return (
        '<div style="display:flex;gap:4px;align-items:center">'
        f'<textarea readonly rows="{rows}" onclick="this.select()">{t}</textarea>'
        '<button style="font-size:11px" onclick="const i=this.previousElementSibling;i.select();'
        "if(navigator.clipboard){navigator.clipboard.writeText(i.value)}else{document.execCommand('copy')}\">"
        f"{html.escape(label)}</button></div>"
    )


# One HTML widget (a markdown table plus a second widget for the copy field cost twice the messages and a markdown parse
# on every slider move), styled by one <style> block: the widget is re-sent on every move, and inline styles on every
# cell made it twice as long (2.5 kB).
_CSS = (
    "<style>.pendant-readout{font-size:12px;line-height:1.35}"
    ".pendant-readout table{border-collapse:collapse;width:100%;margin:4px 0}"
    # values wrap between numbers (a 6-axis q row was cut after its fifth value); the key column does not
    ".pendant-readout td{padding:1px 0}"
    ".pendant-readout td:first-child{padding-right:8px;opacity:0.7;vertical-align:top;white-space:nowrap}"
    ".pendant-readout td+td{font-family:monospace;font-size:11px}"
    ".pendant-readout pre{font-size:11px;margin:4px 0;overflow-x:auto}</style>"
)


def rows_html(rows: list[tuple[str, str]]) -> str:
    """A two-column key/value table (keys and values are escaped)."""
    body = "".join(f"<tr><td>{html.escape(k)}</td><td>{html.escape(v)}</td></tr>" for k, v in rows)
    return f"<table>{body}</table>"


def frames_html(robot: Robot, q: np.ndarray, title: str) -> str:
    """Every frame of a robot with nothing to move, as a table: a URDF's links (name, xyz [m], RPY [°] in the world),
    otherwise its base and tool frames."""
    F = fk_frames(robot, q)
    if robot.source is not None and is_urdf_source(robot.source):
        from app.robotfile.urdf import link_elements

        poses = [(lk.name, F[lk.frame] @ lk.T_frame_link) for lk in link_elements(robot.source)]
    else:
        poses = [("base", F[0]), ("tool", F[-1])]
    rows = [(name, f"{fmt(T[:3, 3], 4)} | {fmt(np.rad2deg(matrix_to_rpy(T)), 2)}") for name, T in poses]
    return (
        f'{_CSS}<div class="pendant-readout"><b>{html.escape(robot.name)}</b> — {html.escape(title)}'
        + rows_html(rows)
        + "</div>"
    )


class ReadoutPanel(Panel):
    def build(self, snap: Snapshot) -> None:
        self.items: list[tuple[Robot, viser.GuiHtmlHandle]] = []
        if snap.scene is None:
            return
        gui = self.gui
        self.folder = self.add_folder(self.tr("readout.title"))
        with self.folder:
            for sr, q in zip(snap.scene.robots, snap.q):
                if sr.robot.n == 0:  # nothing moves: the frames, once
                    gui.add_html(frames_html(sr.robot, q, self.tr("readout.frames")))
                self.items.append((sr.robot, gui.add_html("", visible=sr.robot.n > 0)))
            self.contact = gui.add_html("")
            self.torques = TorqueView(self, snap)
        self.units = snap.scene.robots[0].robot.units  # the clearance is shown in the (first) robot file's length unit

    def _contact_html(self, snap: Snapshot) -> str:
        """The clearance and its pair, or the pairs in contact (in red), in the file's length unit."""
        st = snap.collision()
        tr, L = self.tr, self.units.length
        scale = self.units.length_scale
        digits = 1 if L == "mm" else 4

        def dist(x: float) -> str:
            return f"{fixed(x / scale, digits)} {L}"

        if st.contacts:
            pairs = ", ".join(f"{c.a} – {c.b} ({dist(c.depth)})" for c in st.contacts)
            text = html.escape(tr("collision.contacts", pairs=pairs))
            return f'{_CSS}<div class="pendant-readout"><b style="color:#d00">⚠ {text}</b></div>'
        if not st.a:
            return f'{_CSS}<div class="pendant-readout">{html.escape(tr("collision.nothing"))}</div>'
        rows = [(tr("collision.clearance", unit=L), f"{fixed(st.distance / scale, digits)} ({st.a} – {st.b})")]
        return f'{_CSS}<div class="pendant-readout">{rows_html(rows)}</div>'

    def refresh(self, snap: Snapshot) -> None:
        tr = self.tr
        if self.items:
            self.torques.refresh(snap)
            if self.fresh("contact", b"".join(q.tobytes() for q in snap.q)):
                show(self.contact, self._contact_html(snap))
        for i, ((robot, widget), q) in enumerate(zip(self.items, snap.q)):
            if robot.n == 0 or not self.fresh(i, q.tobytes()):
                continue
            T = fk(robot, q)
            tool = frame_poses(robot, q)[-1]  # position and quaternion in one compiled call
            L = robot.units.length
            p = tool[:3]
            rpy = np.rad2deg(matrix_to_rpy(T))
            w, c = snap.measures(i)
            mask = "".join(ax if m else "·" for ax, m in zip(("x", "y", "z", "rx", "ry", "rz"), robot.task_mask))
            configuration = label(robot, q)  # '' on a robot without a closed-form geometry
            rows = [(f"xyz [{L}]", fmt(p / robot.units.length_scale, 2 if L == "mm" else 4))]
            if L != "m":
                rows.append(("xyz [m]", fmt(p, 4)))
            rows += [
                ("RPY [°]", fmt(rpy, 2)),
                ("quat wxyz", fmt(tool[3:], 4)),
                ("q", fmt(robot.to_file_units(q), 2)),
                *([(tr("readout.config"), config_text(tr, configuration))] if configuration else []),
                (tr("readout.manipulability"), f"{w:.4g}"),
                (tr("readout.condition"), "∞" if not np.isfinite(c) else f"{c:.3g}"),
                (tr("readout.task_rows"), mask + (f" ({tr('readout.derived')})" if robot.task_mask_derived else "")),
            ]
            # columns as wide as the widest value, not a fixed 9: on a phone's panel a fixed width cut the translation
            width = max(len(fixed(v, 4)) for v in T.ravel().tolist())
            matrix = "\n".join("  ".join(fixed(v, 4, width) for v in row) for row in T.tolist())
            show(
                widget,
                f'{_CSS}<div class="pendant-readout"><b>{html.escape(robot.name)}</b>'
                + f" — {html.escape(tr('readout.tool'))}"
                + rows_html(rows)
                + f"<pre>{matrix}</pre>"
                + copy_html(tr("readout.copy"), pose_snippet(robot, q))
                + "</div>",
            )
