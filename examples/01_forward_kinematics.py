"""Forward kinematics: the seed SCARA's tool pose, a batch of poses, the link frames, and the same arm in modified DH.

MATLAB (Robotics Toolbox 10):  T = Scara.fkine([pi/6 0 pi/3 0])
Pendant:                       T = app.fk(robot, q)      # q in rad and m, T in m

Run: python examples/01_forward_kinematics.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import app
from app.kinematics.transforms import matrix_to_rpy

ROBOTS = Path(__file__).resolve().parent.parent / "robots"


def main() -> None:
    robot = app.load_robot(ROBOTS / "scara.yaml")  # written in mm and deg; the model inside is SI
    print(f"{robot.name}: {robot.n} joints {robot.joint_names}, file units {robot.units.length}/{robot.units.angle}")

    # One configuration. The file's units are converted at the edge: q_si = q_file * robot.q_scale.
    q_file = np.array([30.0, 0.0, 60.0, 0.0])  # the seed animation's start: deg, deg, deg, mm
    q = robot.from_file_units(q_file)
    T = app.fk(robot, q)  # (4, 4), metres
    rpy_deg = np.degrees(matrix_to_rpy(T)) + 0.0  # + 0.0 prints -0 as 0
    print(f"q = {q_file} (deg, deg, deg, mm)")
    print(f"  tool xyz = {np.round(T[:3, 3] * 1000, 3)} mm, rpy = {np.round(rpy_deg, 3)} deg")

    # The offset belongs to the joint: at q = 0 J2 already stands at its 90° offset, so the elbow is bent.
    home = robot.pose("home")
    T_home = app.fk(robot, home)
    print(f"home q = {robot.to_file_units(home)}: tool xyz = {np.round(T_home[:3, 3] * 1000, 3)} mm")

    # A batch: (N, n) -> (N, 4, 4). The seed's 100-step linspace from seed_start to seed_end.
    qs = np.linspace(robot.pose("seed_start"), robot.pose("seed_end"), 100)
    Ts = app.fk(robot, qs)
    path_mm = Ts[:, :3, 3] * 1000
    length = np.sum(np.linalg.norm(np.diff(path_mm, axis=0), axis=1))
    print(
        f"batch of {qs.shape[0]}: fk -> {Ts.shape}; tool path {length:.1f} mm long, "
        f"ends at {np.round(path_mm[-1], 3)} mm"
    )
    assert np.allclose(Ts[17], app.fk(robot, qs[17]))  # a batch row equals the single call

    # Every link frame: [base, frame 1, ..., frame n, tool].
    frames = app.fk_frames(robot, q)
    for name, F in zip(("base", *robot.joint_names, "tool"), frames, strict=True):
        print(f"  {name:>4}: origin {np.round(F[:3, 3] * 1000, 3)} mm")

    # The same arm as a modified (Craig) DH table: different numbers, the same tool pose at every q.
    mod = app.to_modified(robot)
    assert mod.dh is not None
    print(
        "modified DH rows (a mm, alpha deg):",
        [(round(r.a * 1000, 3), round(float(np.degrees(r.alpha)), 3)) for r in mod.dh.rows],
    )
    rng = np.random.default_rng(0)
    q_rand = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1], size=(1000, robot.n))
    err = np.max(np.abs(app.fk(mod, q_rand) - app.fk(robot, q_rand)))
    print(f"standard vs modified table over 1000 random q: max |ΔT| = {err:.2e}")


if __name__ == "__main__":
    main()
