"""Pendant: a robot teach pendant in the browser.

The public Python API: load robots and scenes, forward kinematics, Jacobians (later issues add ik, trajectories,
workspace and show/teach to this namespace). Units are SI throughout: metres and radians.
"""

from .kinematics import (
    IKResult,
    Robot,
    condition_number,
    ctraj,
    fk,
    fk_frames,
    fk_positions,
    ik,
    ik_solutions,
    jacobian,
    jtraj,
    linear,
    manipulability,
    mtraj,
    to_modified,
    to_standard,
    trapezoidal,
    workspace,
    workspace_stats,
)
from .robotfile import RobotFileError, load_robot, load_scene

__all__ = [
    "IKResult",
    "Robot",
    "RobotFileError",
    "condition_number",
    "ctraj",
    "fk",
    "fk_frames",
    "fk_positions",
    "ik",
    "ik_solutions",
    "jacobian",
    "jtraj",
    "linear",
    "load_robot",
    "load_scene",
    "manipulability",
    "mtraj",
    "to_modified",
    "to_standard",
    "trapezoidal",
    "workspace",
    "workspace_stats",
]
