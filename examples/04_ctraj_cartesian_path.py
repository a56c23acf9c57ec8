"""A straight tool line: ctraj poses turned into joint values by IK (the seed Cartesian robot's ctraj + ikunc).

MATLAB (Robotics Toolbox 10):  T = ctraj(transl(300, 0, 150), transl(300, 200, 150), 100);  q = robot.ikunc(T);
Pendant:                       T = app.ctraj(T0, T1, 100);  path = cartesian_path(robot, T, q0)

The seed's targets carry the identity rotation. That happens to be this arm's tool orientation at U = 0, so they are
reachable even as full poses; a target that tilts the tool is not (four joints cannot turn it about x or y). The
robot file's ik_mask [1, 1, 1, 0, 0, 1] makes IK, paths and jogging solve position and yaw only.

Run: python examples/04_ctraj_cartesian_path.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import app
from app.kinematics import cartesian_path
from app.kinematics.transforms import transl, trotx, trotz

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def main() -> None:
    robot = app.load_robot(ROBOTS / "cartesian.yaml")
    T0 = transl(0.300, 0.0, 0.150)  # metres inside: the seed's transl(300, 0, 150) in mm
    T1 = transl(0.300, 0.200, 0.150)
    Ts = app.ctraj(T0, T1, 100)  # (100, 4, 4), path fraction from a trapezoidal profile
    s = np.linalg.norm(Ts[:, :3, 3] - T0[:3, 3], axis=1) / 0.2
    print(f"ctraj: {Ts.shape}; path fraction at samples 0, 10, 50, 99: {np.round(s[[0, 10, 50, 99]], 4)}")

    # All six rows: the seed's identity-rotation pose is reachable, a tilted one is refused with the reason.
    full = app.ik(robot, Ts[0], mask=[1, 1, 1, 1, 1, 1])
    assert isinstance(full, app.IKResult)
    print(f"6-row IK of the seed's first pose: success={full.success}")
    tilted = T0 @ trotx(np.radians(10)) @ trotz(np.radians(30))
    full = app.ik(robot, tilted, mask=[1, 1, 1, 1, 1, 1], restarts=5)
    assert isinstance(full, app.IKResult)
    print(f"6-row IK of a pose tilted 10° about x: success={full.success}: {full.reason}")
    masked = app.ik(robot, tilted)  # default mask: the robot's task rows
    assert isinstance(masked, app.IKResult)
    print(f"  with the task rows x y z rz: success={masked.success}, U = {np.degrees(masked.q[3]):.3f}°")

    # The line itself, on the robot's task rows (its file's ik_mask): position and yaw.
    print(f"task rows x y z rx ry rz = {robot.task_mask}")
    q0 = robot.pose("home")
    path = cartesian_path(robot, Ts, q0)
    print(f"cartesian_path: success={path.success}, q {path.q.shape}")
    q_file = robot.to_file_units(path.q)
    for k in (0, 50, 99):
        print(f"  sample {k:2d}: q = {np.round(q_file[k] + 0.0, 3)} (X, Y, Z mm; U deg)")
    err = np.linalg.norm(app.fk(robot, path.q)[:, :3, 3] - Ts[:, :3, 3], axis=1)
    print(f"  worst position error along the line: {err.max():.1e} m")
    print(f"  Y stays at its lower limit 0 (x = 300 mm is the edge of the reach): {np.allclose(q_file[:, 1], 0)}")

    # A line that leaves the workspace stops at the first sample it cannot reach, and names it.
    T_out = transl(0.300, 0.600, 0.150)  # y = 600 mm: X travels only 500 mm
    bad = cartesian_path(robot, app.ctraj(T0, T_out, 50), q0)
    print(f"line to y = 600 mm: success={bad.success}, solved {bad.q.shape[0]} samples; {bad.reason}")


if __name__ == "__main__":
    main()
