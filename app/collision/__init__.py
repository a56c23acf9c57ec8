"""Collision checking of robots and scenes: self-collision, robots against each other and against a scene's bodies.

The public functions take a Robot (q as app.fk takes it) or a Scene (a list with one q per robot). Units are SI.
A robot or scene is compiled once (CollisionWorld) and kept while it is alive, so repeated queries pay nothing for
set-up. The collision library (coal) is used through app.collision.backend only.
"""

from __future__ import annotations

import threading
import weakref
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from app.kinematics import Robot, warm
from app.robotfile.scene import Scene, scene_of_robot

from .collision_world import CollisionWorld, Contact, PathCheck, Status

_worlds: weakref.WeakKeyDictionary[Robot | Scene, CollisionWorld] = weakref.WeakKeyDictionary()
_lock = threading.Lock()


def world(robot_or_scene: Robot | Scene, mesh_root: str | None = None) -> CollisionWorld:
    """The compiled collision world of a robot (alone, at the origin of its base) or a scene, built once per object."""
    with _lock:
        w = _worlds.get(robot_or_scene)
    if w is None:
        scene = robot_or_scene if isinstance(robot_or_scene, Scene) else scene_of_robot(robot_or_scene)
        w = CollisionWorld(scene, mesh_root)
        with _lock:
            w = _worlds.setdefault(robot_or_scene, w)
    return w


def _qs(robot_or_scene: Robot | Scene, q: ArrayLike | Sequence[ArrayLike]) -> list[np.ndarray]:
    if isinstance(robot_or_scene, Scene):
        return [np.asarray(x, dtype=np.float64) for x in q]  # type: ignore[union-attr]
    return [np.asarray(q, dtype=np.float64)]


def in_collision(robot_or_scene: Robot | Scene, q: ArrayLike | Sequence[ArrayLike]) -> bool:
    """True when any checked pair touches: q (n,) [rad | m] for a robot, a list of one q per robot for a scene."""
    return world(robot_or_scene).in_collision(_qs(robot_or_scene, q))


def collisions(robot_or_scene: Robot | Scene, q: ArrayLike | Sequence[ArrayLike]) -> list[Contact]:
    """Every pair of parts in contact at q, one Contact(a, b, depth [m], point (3,) [m], world frame) each."""
    return world(robot_or_scene).collisions(_qs(robot_or_scene, q))


def clearance(robot_or_scene: Robot | Scene, q: ArrayLike | Sequence[ArrayLike]) -> tuple[float, str, str]:
    """(distance [m], a, b): the smallest distance between any checked pair at q (≤ 0 in contact) and which pair."""
    return world(robot_or_scene).clearance(_qs(robot_or_scene, q))


def check_path(robot_or_scene: Robot | Scene, Q: ArrayLike | Sequence[ArrayLike]) -> PathCheck:
    """The first colliding sample of a path: Q (N, n) [rad | m] for a robot, a list of one (N, n_i) per robot for a
    scene. PathCheck.index is None when every sample is free; PathCheck.contacts are that sample's contacts."""
    if isinstance(robot_or_scene, Scene):
        return world(robot_or_scene).check_path([np.asarray(x, dtype=np.float64) for x in Q])  # type: ignore[union-attr]
    return world(robot_or_scene).check_path([np.asarray(Q, dtype=np.float64)])


def contact_mask(robot_or_scene: Robot | Scene, Q: ArrayLike | Sequence[ArrayLike]) -> NDArray[np.bool_]:
    """(N,) bool, True for the samples in contact: Q (N, n) [rad | m] for a robot; for a scene a list with one entry
    per robot, (N, n_i) samples or one q (n_i,) that robot keeps for every sample (a workspace of one robot among
    others standing still). Batch: one bounds call per chunk, the library only where a bound cannot decide."""
    if isinstance(robot_or_scene, Scene):
        return world(robot_or_scene).contact_mask([np.asarray(x, dtype=np.float64) for x in Q])  # type: ignore[union-attr]
    return world(robot_or_scene).contact_mask([np.atleast_2d(np.asarray(Q, dtype=np.float64))])


__all__ = [
    "CollisionWorld",
    "Contact",
    "PathCheck",
    "Status",
    "check_path",
    "clearance",
    "collisions",
    "contact_mask",
    "in_collision",
    "world",
]


def _exercise() -> None:
    """The query kernels (app/collision/_query.py) called once, single and batch, for warm-up and the background
    compile (warm.register): a 3-link arm whose first and last links are a checked pair."""
    from app.kinematics.dh import dh_rows, robot_from_dh

    robot = robot_from_dh(dh_rows("standard", [0, 0, 0], [0, 0, 0], [0.3, 0.3, 0.3], [0, 0, 0]), name="warm-up")
    q = np.zeros(3)
    clearance(robot, q)
    check_path(robot, np.stack([q, q]))


warm.register(_exercise)
