"""Frame poses as position + quaternion (the viewer's kernel) against fk_frames and the numpy helpers."""

from pathlib import Path

import numpy as np
import pytest

from app.kinematics import fk_frames
from app.kinematics.poses import frame_poses
from app.kinematics.transforms import homogeneous, inv, matrix_to_quat, quat_to_matrix
from app.robotfile import load_robot

ROBOTS = Path(__file__).resolve().parents[2] / "robots"


@pytest.mark.parametrize("name", ["fanuc.yaml", "scara.yaml", "panda.yaml", "desk_arm/urdf/desk_arm.urdf"])
def test_world_and_relative_poses(name: str) -> None:
    robot = load_robot(ROBOTS / name)
    rng = np.random.default_rng(5)
    lim = np.where(np.isfinite(robot.qlim), robot.qlim, np.array([-np.pi, np.pi]))
    for _ in range(10):
        q = rng.uniform(lim[:, 0], lim[:, 1])
        F = fk_frames(robot, q)
        world = frame_poses(robot, q)
        np.testing.assert_allclose(world[:, :3], F[:, :3, 3], atol=1e-12)
        np.testing.assert_allclose(world[:, 3:], matrix_to_quat(F), atol=1e-12)
        rel = frame_poses(robot, q, relative=True)
        for k in range(1, len(robot.joints) + 1):
            parent = robot.joints[k - 1].parent + 1
            local = homogeneous(quat_to_matrix(rel[k, 3:]), rel[k, :3])
            np.testing.assert_allclose(F[parent] @ local, F[k], atol=1e-12)
        np.testing.assert_allclose(rel[[0, -1]], world[[0, -1]])
        assert np.allclose(inv(F[0]) @ F[0], np.eye(4))
