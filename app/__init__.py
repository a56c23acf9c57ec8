"""Pendant: a robot teach pendant in the browser.

The public Python API: load robots and scenes, forward kinematics, Jacobians (later issues add ik, trajectories,
workspace and show/teach to this namespace). Units are SI throughout: metres and radians.
"""

from .kinematics import (
    Robot,
    condition_number,
    fk,
    fk_frames,
    fk_positions,
    jacobian,
    manipulability,
    to_modified,
    to_standard,
)

__all__ = [
    "Robot",
    "condition_number",
    "fk",
    "fk_frames",
    "fk_positions",
    "jacobian",
    "manipulability",
    "to_modified",
    "to_standard",
]
