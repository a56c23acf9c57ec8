"""Seed Cartesian robot: modified DH with three prismatic axes, a workspace cloud, jtraj and a ctraj line by IK.

The 4-axis Cartesian robot of the seed tutorial (../shared/seeds/001), ported from its MATLAB snippets (the same
robot as a file is robots/cartesian.yaml). Lengths in mm, converted to SI; the GUI shows mm and degrees. The ctraj
targets carry the identity rotation, which a 4-axis arm cannot meet in full: cartesian_path solves the rows the robot
can move (its task mask: position and yaw), warm-started sample by sample. The last line printed is the final pose
as JSON (tests/test_examples.py checks it).
"""

from __future__ import annotations

import json
from math import pi

import numpy as np

import app
from app.kinematics import DHRow, DHTable, Units, cartesian_path, ctraj, fk, jtraj, robot_from_dh, workspace
from app.kinematics.transforms import transl

mm = 1e-3


def main() -> dict[str, object]:
    # L(1) = Link('theta', pi/2, 'a', 0, 'alpha', -pi/2, 'qlim', [0 500], 'modified');   % X
    # L(2) = Link('theta', pi/2, 'a', 0, 'alpha', pi/2, 'qlim', [0 400], 'modified');    % Y
    # L(3) = Link('theta', -pi/2, 'a', 0, 'alpha', -pi/2, 'qlim', [0 300], 'modified');  % Z
    # L(4) = Link('revolute', 'a', 300, 'qlim', [-100 100]*pi/180, 'modified');          % U
    L = (
        DHRow(theta=pi / 2, d=0, a=0, alpha=-pi / 2, kind="prismatic", qlim=(0, 500 * mm), name="X"),
        DHRow(theta=pi / 2, d=0, a=0, alpha=pi / 2, kind="prismatic", qlim=(0, 400 * mm), name="Y"),
        DHRow(theta=-pi / 2, d=0, a=0, alpha=-pi / 2, kind="prismatic", qlim=(0, 300 * mm), name="Z"),
        DHRow(theta=0, d=0, a=300 * mm, alpha=0, qlim=(-100 * pi / 180, 100 * pi / 180), name="U"),
    )
    # robot = SerialLink(L, 'name', ...); robot.base = transl(0, 0, 0);
    robot = robot_from_dh(
        DHTable("modified", L), name="Cartesian", base=transl(0, 0, 0), units=Units(length="mm", angle="deg")
    )
    view = app.show(robot)  # robot.teach('degrees'): the GUI shows this robot's degrees and mm

    # workspace: 10,000 Monte-Carlo samples within the limits, fk of each; plot3(..., 'b.')
    cloud = workspace(robot, 10_000, seed=0)
    view.add_points(cloud.points, colors="b", name="workspace")
    view.q = [0, 0, 0, 0]  # robot.plot([0 0 0 0])
    lo, hi = cloud.points.min(axis=0), cloud.points.max(axis=0)

    view.wait_for_browser(timeout=60)  # headless: no wait
    # jtraj from [0, 0, 0, 0] to [300, 200, 150, pi/4] over 5 s in 100 steps; robot.plot(q, 'trail', 'r')
    q_start = np.array([0, 0, 0, 0])
    q_goal = np.array([300 * mm, 200 * mm, 150 * mm, pi / 4])
    t = np.linspace(0, 5, 100)
    q, qd, qdd = jtraj(q_start, q_goal, t)
    view.plot_trajectory(t, q, qd, qdd, title="jtraj")
    view.animate(q, dt=float(t[1] - t[0]), trail=True)
    q_jtraj_end = [float(x) for x in view.q]

    # ctraj: a straight tool line, turned into joint values by IK at each sample (the seed's ikunc)
    p_start = transl(300 * mm, 0, 150 * mm)
    p_goal = transl(300 * mm, 200 * mm, 150 * mm)
    T = ctraj(p_start, p_goal, len(t))
    path = cartesian_path(robot, T, np.zeros(4), mask=robot.task_mask)
    if not path.success:
        raise SystemExit(f"ctraj: {path.reason}")
    view.animate(path.q, dt=float(t[1] - t[0]), trail=True)  # robot.plot(q_ik, 'trail', 'b--')

    view.serve_forever()  # keep the view up until Ctrl-C (headless: returns at once)
    q_end = [float(x) for x in view.q]
    tool = [float(x) for x in fk(robot, view.q)[:3, 3]]
    view.close()
    return {
        "q": q_end,
        "tool_m": tool,
        "q_jtraj_end": q_jtraj_end,
        "workspace_lo_m": lo.tolist(),
        "workspace_hi_m": hi.tolist(),
    }


if __name__ == "__main__":
    print(json.dumps({"example": "13_seed_cartesian", **main()}))
