"""Joint-space trajectories: the seed Cartesian robot's jtraj over 5 s, beside the trapezoidal and linear profiles.

MATLAB (Robotics Toolbox 10):  t = linspace(0, 5, 100);  [q, qd, qdd] = jtraj(q_start, q_goal, t);
Pendant:                       q, qd, qdd = app.jtraj(q0, q1, t)        # q in rad | m, t in s

Run: python examples/03_jtraj.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import app

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def main() -> None:
    robot = app.load_robot(ROBOTS / "cartesian.yaml")  # X Y Z prismatic [mm], U revolute [deg]
    q0 = robot.from_file_units([0, 0, 0, 0])
    q1 = robot.from_file_units([300, 200, 150, 45])  # the seed's [300, 200, 150, pi/4]
    t = np.linspace(0.0, 5.0, 100)  # 5 s in 100 samples

    q, qd, qdd = app.jtraj(q0, q1, t)  # each (100, 4): m and rad, per s, per s²
    print(f"jtraj: q {q.shape}, qd {qd.shape}, qdd {qdd.shape} over {t[-1]:g} s")
    for k in (0, 25, 50, 99):
        print(f"  t = {t[k]:4.2f} s  q = {np.round(robot.to_file_units(q[k]), 2)} (mm, mm, mm, deg)")
    print(f"  peak speed of X: {np.max(qd[:, 0]) * 1000:.1f} mm/s (quintic: 1.875 × the mean {300 / 5:.0f} mm/s)")
    print(f"  qd and qdd at both ends: {np.abs(qd[[0, -1]]).max():.1e}, {np.abs(qdd[[0, -1]]).max():.1e}")

    # An integer is a step count (T = 1 and velocities per unit of τ), as in the toolbox.
    q_steps, _, _ = app.jtraj(q0, q1, 100)
    print(f"  jtraj(q0, q1, 100) samples the same path: {np.allclose(q_steps, q)}")

    # The other profiles on the same move.
    qt, qdt, _ = app.trapezoidal(q0, q1, t)  # lspb: cruise at 1.5 × the mean speed
    _, qdl, _ = app.linear(q0, q1, t)  # plain linspace (the seed's SCARA animation)
    print(f"peak X speed: trapezoidal {np.max(qdt[:, 0]) * 1000:.1f} mm/s, linear {np.max(qdl[:, 0]) * 1000:.1f} mm/s")

    # mtraj applies a 1-D profile per axis (MATLAB mtraj(@tpoly, ...) / mtraj(@lspb, ...)).
    qm, _, _ = app.mtraj(app.trapezoidal, q0, q1, t)
    print(f"mtraj(trapezoidal) equals trapezoidal per axis: {np.allclose(qm, qt)}")

    # The tool along the path: a batch fk of the (100, 4) trajectory.
    p = app.fk(robot, q)[:, :3, 3] * 1000
    print(
        f"tool from {np.round(p[0], 1)} mm to {np.round(p[-1], 1)} mm; within limits all the way: "
        f"{all(robot.within_limits(row) for row in q)}"
    )


if __name__ == "__main__":
    main()
