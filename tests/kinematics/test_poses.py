"""Frame poses as position + quaternion (the viewer's kernel) against fk_frames and the numpy helpers."""

from pathlib import Path

import numpy as np
import pytest

from app.kinematics import fk_frames
from app.kinematics.poses import compose_poses, frame_poses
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
        np.testing.assert_allclose(rel[0], world[0])
        tool_local = homogeneous(quat_to_matrix(rel[-1, 3:]), rel[-1, :3])
        np.testing.assert_allclose(F[robot.tip + 1] @ tool_local, F[-1], atol=1e-12)
        # composed along the tip's path, the nested poses give the tool's world pose back
        path = [0, *(k + 1 for k in robot.tip_path), len(robot.joints) + 1]
        np.testing.assert_allclose(compose_poses(rel[path]), world[-1], atol=1e-12)
        assert np.allclose(inv(F[0]) @ F[0], np.eye(4))
