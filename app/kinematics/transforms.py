"""Homogeneous transforms, RPY angles and quaternions.

Every function is vectorised: an angle may be a float or an array of shape (N,), a matrix (3, 3)/(4, 4) or
(N, 3, 3)/(N, 4, 4). Angles are radians, lengths metres. Quaternions are always ordered w, x, y, z.

RPY follows URDF and spatialmath's default: roll, pitch, yaw about the fixed x, y, z axes,
R = Rz(yaw) · Ry(pitch) · Rx(roll).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

Array = NDArray[np.float64]

# Below this |cos(pitch)| the yaw and roll of an RPY triple are not separable (gimbal lock); roll is then reported as 0.
_GIMBAL_EPS = 1e-10


def _rot(axis: int, angle: ArrayLike) -> Array:
    """Rotation (3, 3) or (N, 3, 3) about coordinate axis 0/1/2 by angle [rad]."""
    a = np.asarray(angle, dtype=np.float64)
    c, s = np.cos(a), np.sin(a)
    R = np.zeros((*a.shape, 3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def rotx(angle: ArrayLike) -> Array:
    """Rotation matrix about x: angle [rad] scalar or (N,) -> (3, 3) or (N, 3, 3)."""
    return _rot(0, angle)


def roty(angle: ArrayLike) -> Array:
    """Rotation matrix about y: angle [rad] scalar or (N,) -> (3, 3) or (N, 3, 3)."""
    return _rot(1, angle)


def rotz(angle: ArrayLike) -> Array:
    """Rotation matrix about z: angle [rad] scalar or (N,) -> (3, 3) or (N, 3, 3)."""
    return _rot(2, angle)


def homogeneous(R: ArrayLike | None = None, p: ArrayLike | None = None) -> Array:
    """Build T from R (3, 3)/(N, 3, 3) and p (3,)/(N, 3) [m]; a missing part is identity/zero."""
    Ra = None if R is None else np.asarray(R, dtype=np.float64)
    pa = None if p is None else np.asarray(p, dtype=np.float64)
    lead = np.broadcast_shapes(() if Ra is None else Ra.shape[:-2], () if pa is None else pa.shape[:-1])
    T = np.zeros((*lead, 4, 4))
    T[..., :3, :3] = np.eye(3) if Ra is None else Ra
    if pa is not None:
        T[..., :3, 3] = pa
    T[..., 3, 3] = 1.0
    return T


def transl(x: ArrayLike, y: ArrayLike | None = None, z: ArrayLike | None = None) -> Array:
    """Pure translation: transl(x, y, z) or transl(p) with p (3,)/(N, 3) [m] -> (4, 4)/(N, 4, 4)."""
    if y is None or z is None:
        p = np.asarray(x, dtype=np.float64)
    else:
        p = np.stack(np.broadcast_arrays(x, y, z), axis=-1)
    return homogeneous(None, p)


def trotx(angle: ArrayLike) -> Array:
    """Homogeneous rotation about x, (4, 4)/(N, 4, 4)."""
    return homogeneous(rotx(angle))


def troty(angle: ArrayLike) -> Array:
    """Homogeneous rotation about y, (4, 4)/(N, 4, 4)."""
    return homogeneous(roty(angle))


def trotz(angle: ArrayLike) -> Array:
    """Homogeneous rotation about z, (4, 4)/(N, 4, 4)."""
    return homogeneous(rotz(angle))


def rpy_to_matrix(rpy: ArrayLike) -> Array:
    """RPY (3,)/(N, 3) [rad] -> R (3, 3)/(N, 3, 3) = Rz(yaw) · Ry(pitch) · Rx(roll)."""
    a = np.asarray(rpy, dtype=np.float64)
    return rotz(a[..., 2]) @ roty(a[..., 1]) @ rotx(a[..., 0])


def matrix_to_rpy(R: ArrayLike) -> Array:
    """R (3, 3)/(N, 3, 3) (or the rotation part of a 4 × 4) -> RPY (3,)/(N, 3) [rad], pitch in [-π/2, π/2].

    At gimbal lock (|pitch| = π/2) only yaw ∓ roll is defined: roll is set to 0 and yaw carries the whole turn, so
    rpy_to_matrix(matrix_to_rpy(R)) == R still holds.
    """
    M = np.asarray(R, dtype=np.float64)[..., :3, :3]
    if M.ndim == 2:
        # one matrix (the live readout, on every slider message): the same formulas on floats, without the array
        # machinery that costs ~15 µs here
        (r00, r01, _), (r10, r11, _), (r20, r21, r22) = M.tolist()
        c = math.hypot(r00, r10)
        if c < _GIMBAL_EPS:
            return np.array([0.0, math.atan2(-r20, c), math.atan2(-r01, r11)])
        return np.array([math.atan2(r21, r22), math.atan2(-r20, c), math.atan2(r10, r00)])
    cp = np.hypot(M[..., 0, 0], M[..., 1, 0])
    pitch = np.arctan2(-M[..., 2, 0], cp)
    lock = cp < _GIMBAL_EPS
    roll = np.where(lock, 0.0, np.arctan2(M[..., 2, 1], M[..., 2, 2]))
    yaw = np.where(lock, np.arctan2(-M[..., 0, 1], M[..., 1, 1]), np.arctan2(M[..., 1, 0], M[..., 0, 0]))
    return np.stack([roll, pitch, yaw], axis=-1)


def quat_to_matrix(q_wxyz: ArrayLike) -> Array:
    """Quaternion (4,)/(N, 4), w x y z, any non-zero norm -> R (3, 3)/(N, 3, 3)."""
    q = np.asarray(q_wxyz, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    w, x, y, z = (q[..., i] for i in range(4))
    R = np.empty((*q.shape[:-1], 3, 3))
    R[..., 0, 0] = 1 - 2 * (y * y + z * z)
    R[..., 0, 1] = 2 * (x * y - w * z)
    R[..., 0, 2] = 2 * (x * z + w * y)
    R[..., 1, 0] = 2 * (x * y + w * z)
    R[..., 1, 1] = 1 - 2 * (x * x + z * z)
    R[..., 1, 2] = 2 * (y * z - w * x)
    R[..., 2, 0] = 2 * (x * z - w * y)
    R[..., 2, 1] = 2 * (y * z + w * x)
    R[..., 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def matrix_to_quat(R: ArrayLike) -> Array:
    """R (3, 3)/(N, 3, 3) (or a 4 × 4) -> unit quaternion (4,)/(N, 4), w x y z, with w >= 0.

    Shepperd's method: divide by the largest of the four diagonal combinations, so no branch loses precision.
    """
    M = np.asarray(R, dtype=np.float64)[..., :3, :3]
    m00, m11, m22 = M[..., 0, 0], M[..., 1, 1], M[..., 2, 2]
    cand = np.stack([1 + m00 + m11 + m22, 1 + m00 - m11 - m22, 1 - m00 + m11 - m22, 1 - m00 - m11 + m22], axis=-1)
    k = np.argmax(cand, axis=-1)
    s = np.sqrt(np.maximum(np.take_along_axis(cand, k[..., None], axis=-1)[..., 0], 1e-300)) * 2.0
    d21, d02, d10 = M[..., 2, 1] - M[..., 1, 2], M[..., 0, 2] - M[..., 2, 0], M[..., 1, 0] - M[..., 0, 1]
    a01, a02, a12 = M[..., 0, 1] + M[..., 1, 0], M[..., 0, 2] + M[..., 2, 0], M[..., 1, 2] + M[..., 2, 1]
    q = np.select(
        [k[..., None] == 0, k[..., None] == 1, k[..., None] == 2],
        [
            np.stack([s / 4, d21 / s, d02 / s, d10 / s], axis=-1),
            np.stack([d21 / s, s / 4, a01 / s, a02 / s], axis=-1),
            np.stack([d02 / s, a01 / s, s / 4, a12 / s], axis=-1),
        ],
        np.stack([d10 / s, a02 / s, a12 / s, s / 4], axis=-1),
    )
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def rotation_log(R: ArrayLike) -> Array:
    """Axis-angle vector ω (3,)/(N, 3) [rad] with exp([ω]×) = R, |ω| in [0, π].

    Computed via the quaternion, which stays accurate near 0 and π."""
    q = matrix_to_quat(R)
    v = q[..., 1:]
    sin_half = np.linalg.norm(v, axis=-1)
    angle = 2.0 * np.arctan2(sin_half, q[..., 0])
    # angle / sin(angle / 2) -> 2 as the angle -> 0
    scale = np.where(sin_half > 1e-12, angle / np.maximum(sin_half, 1e-300), 2.0)
    return v * scale[..., None]


def inv(T: ArrayLike) -> Array:
    """Inverse of a rigid transform (4, 4)/(N, 4, 4), using Rᵀ (exact for orthonormal R)."""
    M = np.asarray(T, dtype=np.float64)
    R = np.swapaxes(M[..., :3, :3], -1, -2)
    return homogeneous(R, -(R @ M[..., :3, 3:4])[..., 0])


def pose_to_matrix(xyz: ArrayLike, rpy: ArrayLike) -> Array:
    """T = transl(xyz) · Rz(yaw) · Ry(pitch) · Rx(roll); xyz (3,)/(N, 3) [m], rpy (3,)/(N, 3) [rad]."""
    return homogeneous(rpy_to_matrix(rpy), xyz)
