"""A planned teach program checked for collisions sample by sample: the first contact with its move, the move's line in
the program file, the time and the pair (what `pendant traj`, the Program panel and playback report)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from app.kinematics.chain import Array
from app.robotfile.plan import Trajectory
from app.robotfile.program import Program
from app.robotfile.scene import Scene

from . import world
from .collision_world import Contact


@dataclass(frozen=True)
class ProgramContact:
    """The first sample of a planned program in contact. move: its index (0-based) into program.moves; kind and to: the
    move's kind and waypoint; line: the move's line in the program file (None for a program not read from a file);
    file: that file; time [s] and sample: where in the trajectory; contacts: every pair in contact there."""

    move: int
    kind: str
    to: str
    line: int | None
    file: str | None
    time: float
    sample: int
    contacts: tuple[Contact, ...]

    def message(self) -> str:
        """'file:line: move 2 (MoveJ to p2) at t = 1.234 s: J2 touches table' (the file part when known)."""
        where = f"{self.file}:{self.line}: " if self.file and self.line else ""
        pairs = ", ".join(f"{c.a} touches {c.b}" for c in self.contacts)
        return f"{where}move {self.move + 1} ({self.kind} to {self.to}) at t = {self.time:.3f} s: {pairs}"


def check_program(
    scene: Scene, robot: int, program: Program, traj: Trajectory, others: Sequence[Array] | None = None
) -> ProgramContact | None:
    """Check every sample of traj (planned from program for scene robot `robot`) against the scene, the other robots
    standing at `others` (one q per robot; default: their start poses in the scene). None when no sample touches."""
    qs = [np.asarray(r.q) for r in scene.robots] if others is None else [np.asarray(q) for q in others]
    N = traj.q.shape[0]
    Q = [traj.q if i == robot else np.repeat(q[None], N, axis=0) for i, q in enumerate(qs)]
    found = world(scene).check_path(Q)
    if found.index is None:
        return None
    k = found.index
    seg = next((s for s in traj.segments if s.i0 <= k <= s.i1), None)
    move = seg.index if seg is not None else 0
    m = program.moves[move] if program.moves else None
    return ProgramContact(
        move=move,
        kind=m.kind if m is not None else "",
        to=m.to if m is not None else "",
        line=m.line if m is not None else None,
        file=program.source,
        time=float(traj.t[k]),
        sample=k,
        contacts=found.contacts,
    )
