"""Transform helpers: closed forms, round trips, gimbal lock."""

import numpy as np
import pytest

from app.kinematics import transforms as tf

RNG = np.random.default_rng(7)


def test_elementary_rotations_closed_form() -> None:
    # Rz(90°) maps x to y and y to -x (right-hand rule).
    np.testing.assert_allclose(tf.rotz(np.pi / 2) @ [1, 0, 0], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(tf.rotx(np.pi / 2) @ [0, 1, 0], [0, 0, 1], atol=1e-15)
    np.testing.assert_allclose(tf.roty(np.pi / 2) @ [0, 0, 1], [1, 0, 0], atol=1e-15)


def test_vectorised_shapes() -> None:
    a = RNG.uniform(-3, 3, 5)
    assert tf.rotx(a).shape == (5, 3, 3)
    assert tf.trotz(a).shape == (5, 4, 4)
    assert tf.transl(RNG.normal(size=(5, 3))).shape == (5, 4, 4)
    np.testing.assert_allclose(tf.rotz(a)[2], tf.rotz(a[2]))


def test_rpy_is_fixed_axis_zyx() -> None:
    r, p, y = 0.3, -0.7, 1.9
    expected = tf.rotz(y) @ tf.roty(p) @ tf.rotx(r)
    np.testing.assert_allclose(tf.rpy_to_matrix([r, p, y]), expected, atol=1e-15)


def test_rpy_round_trip() -> None:
    rpy = np.column_stack(
        [RNG.uniform(-np.pi, np.pi, 200), RNG.uniform(-1.5, 1.5, 200), RNG.uniform(-np.pi, np.pi, 200)]
    )
    back = tf.matrix_to_rpy(tf.rpy_to_matrix(rpy))
    np.testing.assert_allclose(back, rpy, atol=1e-12)


def test_rpy_of_one_matrix_equals_the_batch() -> None:
    # one matrix takes a float path of its own: it must give the batch's numbers, gimbal lock included
    rpy = np.column_stack([RNG.uniform(-np.pi, np.pi, 50), RNG.uniform(-1.5, 1.5, 50), RNG.uniform(-np.pi, np.pi, 50)])
    rpy[:2, 1] = [np.pi / 2, -np.pi / 2]
    Rs = tf.rpy_to_matrix(rpy)
    batch = tf.matrix_to_rpy(Rs)
    for R, expected in zip(Rs, batch):
        np.testing.assert_allclose(tf.matrix_to_rpy(R), expected, atol=1e-15)
        np.testing.assert_allclose(tf.matrix_to_rpy(tf.homogeneous(R, [1, 2, 3])), expected, atol=1e-15)


@pytest.mark.parametrize("pitch", [np.pi / 2, -np.pi / 2])
def test_rpy_gimbal_lock_reconstructs_matrix(pitch: float) -> None:
    R = tf.rpy_to_matrix([0.4, pitch, -1.1])
    rpy = tf.matrix_to_rpy(R)
    assert rpy[0] == 0.0
    np.testing.assert_allclose(tf.rpy_to_matrix(rpy), R, atol=1e-12)


def test_quaternion_round_trip_and_known_value() -> None:
    # 90° about z: q = (cos 45°, 0, 0, sin 45°).
    np.testing.assert_allclose(tf.matrix_to_quat(tf.rotz(np.pi / 2)), [np.sqrt(0.5), 0, 0, np.sqrt(0.5)], atol=1e-15)
    q = RNG.normal(size=(500, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    q[q[:, 0] < 0] *= -1
    np.testing.assert_allclose(tf.matrix_to_quat(tf.quat_to_matrix(q)), q, atol=1e-12)
    # 180° turns exercise every Shepperd branch
    for R in (tf.rotx(np.pi), tf.roty(np.pi), tf.rotz(np.pi)):
        np.testing.assert_allclose(tf.quat_to_matrix(tf.matrix_to_quat(R)), R, atol=1e-12)


def test_rotation_log() -> None:
    w = np.array([0.1, -0.4, 0.25])
    R = tf.quat_to_matrix(np.r_[np.cos(np.linalg.norm(w) / 2), np.sin(np.linalg.norm(w) / 2) * w / np.linalg.norm(w)])
    np.testing.assert_allclose(tf.rotation_log(R), w, atol=1e-12)
    np.testing.assert_allclose(tf.rotation_log(np.eye(3)), 0.0, atol=1e-15)
    assert np.linalg.norm(tf.rotation_log(tf.rotx(np.pi))) == pytest.approx(np.pi)


def test_inverse() -> None:
    T = tf.pose_to_matrix(RNG.normal(size=(20, 3)), RNG.uniform(-1, 1, (20, 3)))
    np.testing.assert_allclose(T @ tf.inv(T), np.broadcast_to(np.eye(4), T.shape), atol=1e-12)
