"""The task rows a robot controls (its IK mask), derived from the rank of its Jacobian.

Robot.task_mask uses it when a robot file gives no ik_mask, so this module sits below the model (chain.py): it reads
the robot through the few attributes it needs (the Chained protocol) and computes the Jacobian with the kernel
jacobian.jacobian_and_pose calls, never importing chain.py.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from . import _kernels
from .compiled import Array, CompiledChain


class Chained(Protocol):
    """What derive_mask reads from a robot (chain.Robot has it)."""

    @property
    def n(self) -> int: ...

    @property
    def qlim(self) -> Array: ...

    @property
    def compiled(self) -> CompiledChain: ...


def sampling_range(qlim: Array) -> Array:
    """(n, 2) [rad | m] the range random configurations are drawn from: qlim (n, 2), with ±π where a limit is infinite
    (a continuous revolute joint; a prismatic joint always has finite limits, robotfile checks it)."""
    return np.where(np.isfinite(qlim), qlim, np.array([-np.pi, np.pi]))


def derive_mask(robot: Chained, samples: int = 16, seed: int = 0) -> Array:
    """The task rows (six 0/1 weights, world x y z rx ry rz) a robot can control, from the rows its geometric Jacobian
    spans at `samples` random q inside the limits (±π where a limit is infinite).

    A row is kept when it is not a combination of the others the robot already controls. The test is greedy in the order
    x y z rx ry rz, so a 4-axis SCARA gets x y z rz and a 3-joint leg x y z.
    """
    rng = np.random.default_rng(seed)
    lim = sampling_range(robot.qlim)
    lo, hi = lim[:, 0], lim[:, 1]
    P, path, BT = robot.compiled.packed
    T = np.empty((4, 4))
    Js = []
    for _ in range(samples):
        J = np.empty((6, robot.n))
        _kernels.jacobian_world(P, path, BT, np.ascontiguousarray(rng.uniform(lo, hi)), T, J)
        Js.append(J)
    keep: list[int] = []
    for r in range(6):
        trial = [*keep, r]
        # rank over all samples: a row is controllable when adding it raises the rank at generic configurations
        ranks = [np.linalg.matrix_rank(J[trial], tol=1e-8) for J in Js]
        if max(ranks) == len(trial):
            keep.append(r)
    mask = np.zeros(6)
    mask[keep] = 1.0
    return mask
