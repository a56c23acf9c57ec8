"""Pendant's kinematics core: plain functions over numpy arrays (SI: metres, radians), compiled single-configuration
kernels; it imports nothing else of app."""

from .chain import DHRow, DHTable, Joint, Mimic, Robot, Units
from .dh import convert, robot_from_dh, to_modified, to_standard
from .fk import fk, fk_frames, fk_positions
from .ik import BatchIKResult, IKResult, ik, ik_batch, ik_solutions
from .jacobian import condition_number, derive_mask, jacobian, manipulability
from .trajectory import PathResult, cartesian_path, ctraj, jtraj, linear, mtraj, trapezoidal
from .workspace import WorkspaceCancelled, WorkspaceCloud, WorkspaceStats, workspace, workspace_stats

__all__ = [
    "BatchIKResult",
    "DHRow",
    "DHTable",
    "IKResult",
    "Joint",
    "Mimic",
    "PathResult",
    "Robot",
    "Units",
    "WorkspaceCancelled",
    "WorkspaceCloud",
    "WorkspaceStats",
    "cartesian_path",
    "condition_number",
    "convert",
    "ctraj",
    "derive_mask",
    "fk",
    "fk_frames",
    "fk_positions",
    "ik",
    "ik_batch",
    "ik_solutions",
    "jacobian",
    "jtraj",
    "linear",
    "manipulability",
    "mtraj",
    "robot_from_dh",
    "to_modified",
    "to_standard",
    "trapezoidal",
    "workspace",
    "workspace_stats",
]
