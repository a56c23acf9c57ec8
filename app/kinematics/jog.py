"""Cartesian jogging: move the tool by a step along or about an axis of the world, base or tool frame, via IK.

A linear step moves the tool point along the chosen frame's axis; an angular step turns the tool about that axis
through the tool point (the position stays). The new joints come from a warm-started IK solve with the robot's task
mask; a step that would drive the arm into a singularity (manipulability below a fraction of its typical value, and
falling) is refused, so jogging never jumps through one.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from .chain import Array, Robot
from .fk import fk
from .ik import IKResult, ik
from .jacobian import manipulability
from .mask import sampling_range

Frame = Literal["world", "base", "tool"]
FRAMES: tuple[Frame, ...] = ("world", "base", "tool")
AXES: tuple[str, ...] = ("x", "y", "z", "rx", "ry", "rz")

# Manipulability below these fractions of the robot's typical (median) value: warn, and refuse steps that go lower.
WARN_RATIO = 0.05
REFUSE_RATIO = 0.01


@dataclass(frozen=True, eq=False)
class JogResult:
    """q (n,) after the step (the old q when refused); success; code: '' on success, else 'not_movable',
    'unreachable' (IK failed: reason says why) or 'singular'; reason: an English sentence; ratio = manipulability
    over the robot's typical value at the returned q."""

    q: Array
    success: bool
    code: str
    reason: str
    ratio: float


def _axis_in_world(robot: Robot, q: ArrayLike, frame: Frame, k: int) -> Array:
    """Unit vector (3,) of axis k (0 x, 1 y, 2 z) of `frame`, in world coordinates."""
    if frame == "world":
        R = np.eye(3)
    elif frame == "base":
        R = robot.base[:3, :3]
    elif frame == "tool":
        R = fk(robot, q)[:3, :3]
    else:
        raise ValueError(f"frame must be one of {', '.join(FRAMES)}, got {frame!r}")
    return np.array(R[:, k])


def jog_twist(robot: Robot, q: ArrayLike, frame: Frame, axis: str) -> Array:
    """The unit world twist (6,) [vx vy vz wx wy wz] of a jog along/about `axis` of `frame` at q (n,)."""
    if axis not in AXES:
        raise ValueError(f"axis must be one of {', '.join(AXES)}, got {axis!r}")
    k = AXES.index(axis)
    d = np.zeros(6)
    if k < 3:
        d[:3] = _axis_in_world(robot, q, frame, k)
    else:
        d[3:] = _axis_in_world(robot, q, frame, k - 3)
    return d


def movable(robot: Robot, q: ArrayLike, frame: Frame, axis: str, mask: ArrayLike | None = None) -> bool:
    """True when the jog direction lies in the task rows the robot controls (its mask); e.g. a SCARA cannot jog Rx."""
    m = robot.task_mask if mask is None else np.asarray(mask, dtype=np.float64)
    d = jog_twist(robot, q, frame, axis)
    return bool(np.linalg.norm(d[m == 0]) < 1e-9)


def movable_axes(robot: Robot, q: ArrayLike, frame: Frame, mask: ArrayLike | None = None) -> tuple[bool, ...]:
    """movable() for all six AXES at once: what a jog panel shows on every update, so it is cheap (one fk for the tool
    frame, nothing at all for the world and base frames, whose answer does not depend on q)."""
    m = tuple(float(x) for x in (robot.task_mask if mask is None else np.asarray(mask, dtype=np.float64)))
    if frame in ("world", "base"):
        return _movable_fixed(robot, frame, m)
    if frame != "tool":
        raise ValueError(f"frame must be one of {', '.join(FRAMES)}, got {frame!r}")
    return _movable(fk(robot, q)[:3, :3].tolist(), m)


@lru_cache(maxsize=256)
def _movable_fixed(robot: Robot, frame: Frame, m: tuple[float, ...]) -> tuple[bool, ...]:
    R = np.eye(3) if frame == "world" else robot.base[:3, :3]
    return _movable(R.tolist(), m)


def _movable(R: list[list[float]], m: tuple[float, ...]) -> tuple[bool, ...]:
    """Axis k of R (3 × 3 nested lists) is movable when it has no component in a row the mask leaves out."""
    out = []
    for k in range(6):
        rows = range(3) if k < 3 else range(3, 6)
        col = k % 3
        out.append(all(m[r] != 0 or abs(R[r % 3][col]) < 1e-9 for r in rows))
    return tuple(out)


def jog_target(robot: Robot, q: ArrayLike, frame: Frame, axis: str, amount: float) -> Array:
    """The tool pose (4, 4) after a step of `amount` [m for x y z | rad for rx ry rz] from fk(q)."""
    T = fk(robot, q)
    d = jog_twist(robot, q, frame, axis)
    out = T.copy()
    if axis in ("x", "y", "z"):
        out[:3, 3] += amount * d[:3]
    else:
        w = d[3:]
        K = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
        R = np.eye(3) + np.sin(amount) * K + (1 - np.cos(amount)) * K @ K  # Rodrigues
        out[:3, :3] = R @ T[:3, :3]
    return out


@lru_cache(maxsize=64)
def _reference(robot: Robot) -> float:
    rng = np.random.default_rng(0)
    lim = sampling_range(robot.qlim)
    values = [manipulability(robot, rng.uniform(lim[:, 0], lim[:, 1])) for _ in range(128)]
    return float(np.median(values)) or 1.0


def manipulability_ratio(robot: Robot, q: ArrayLike, known: float | None = None) -> float:
    """Manipulability at q over the robot's typical value (the median over random q within limits): ~1 is normal,
    below WARN_RATIO is close to a singularity. known: manipulability(robot, q) when the caller has it already."""
    return (manipulability(robot, q) if known is None else known) / _reference(robot)


def follow(
    robot: Robot, T_target: ArrayLike, q: ArrayLike, mask: ArrayLike | None = None, tol: float = 1e-9
) -> JogResult:
    """Move towards a target pose (a drag of the tool gizmo): IK warm-started at q, a few restarts near q only.

    On failure q is IK's nearest configuration when it lies within the limits, so the arm stays as close as it gets.
    """
    q = np.asarray(q, dtype=np.float64)
    res = ik(robot, T_target, q0=q, mask=mask, tol=tol, restarts=0)
    assert isinstance(res, IKResult)  # one target, one result
    q_new = res.q if robot.within_limits(res.q) else q
    code = "" if res.success else "unreachable"
    return JogResult(q_new, bool(res.success), code, res.reason, manipulability_ratio(robot, q_new))


def cartesian_step(
    robot: Robot, q: ArrayLike, frame: Frame, axis: str, amount: float, mask: ArrayLike | None = None
) -> JogResult:
    """One jog step from q (n,): exact to IK's tolerance, or refused with a reason (not movable with this mask, out of
    reach or at a limit, or into a singularity)."""
    q = np.asarray(q, dtype=np.float64)
    before = manipulability_ratio(robot, q)
    if not movable(robot, q, frame, axis, mask):
        return JogResult(
            q, False, "not_movable", f"{axis} cannot be jogged: this robot does not control that direction", before
        )
    res = ik(robot, jog_target(robot, q, frame, axis, amount), q0=q, mask=mask, restarts=0)
    assert isinstance(res, IKResult)
    if not res.success:
        return JogResult(q, False, "unreachable", res.reason, before)
    after = manipulability_ratio(robot, res.q)
    if after < REFUSE_RATIO and after < before:
        reason = f"refused: the step goes into a singularity (manipulability {after:.1%} of typical)"
        return JogResult(q, False, "singular", reason, before)
    return JogResult(res.q, True, "", "", after)
