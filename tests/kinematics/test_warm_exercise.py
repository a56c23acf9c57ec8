"""warm.exercise (and the floors' registered exercises) call every kernel with every argument type the public API
passes it (issue #19): `pendant warm-up` and a Docker build compile exactly those signatures, and a signature the
exercise misses is compiled on its first use, after the warm-up, while that call runs as plain Python (seen
2026-12-17: a first numerical IK on the Stanford arm took 1.7 s after a complete warm-up, and started a compile).

The test records the argument types (numba.typeof) of every call from Python into a kernel, with every kernel run as
plain Python (nothing is compiled): those of the exercises, then those of the API on the seed robots; the second set
must lie in the first."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import app.collision
from app import load_robot, load_scene
from app.kinematics import _jit, cartesian_path, fk, fk_frames, ik, ik_batch, ik_solutions, jacobian
from app.kinematics.dynamics import accel, coriolis, fall, gravload, inertia, rne
from app.kinematics.jacobian import task_measures
from app.kinematics.jog import cartesian_step, follow
from app.kinematics.poses import frame_poses

ROBOTS = Path(__file__).parents[2] / "robots"


@pytest.fixture
def calls(monkeypatch: pytest.MonkeyPatch) -> Iterator[set[tuple[str, tuple[Any, ...]]]]:
    from numba import typeof

    seen: set[tuple[str, tuple[Any, ...]]] = set()
    run = _jit.Kernel.run_python

    def recording(self: _jit.Kernel, *args: Any) -> Any:
        seen.add((f"{self.module}.{self.name}", tuple(typeof(a) for a in args)))
        return run(self, *args)

    monkeypatch.setattr(_jit.Kernel, "run_python", recording)
    with _jit.interpreted():
        yield seen


def _exercised(calls: set[tuple[str, tuple[Any, ...]]]) -> set[tuple[str, tuple[Any, ...]]]:
    """The calls every registered exercise makes (warm.exercise, app.collision's); calls is emptied for what follows."""
    for exercise in list(_jit._exercises):
        exercise()
    exercised = set(calls)
    calls.clear()
    return exercised


def _missing(calls: set[tuple[str, tuple[Any, ...]]], exercised: set[tuple[str, tuple[Any, ...]]]) -> str:
    return "\n".join(sorted(f"{name}{sig}" for name, sig in calls - exercised))


def _api(robot_file: str) -> None:
    """What a server, a script or a command calls on one robot: FK, frames, Jacobian, each IK path, a jog step and a
    gizmo drag, a Cartesian path."""
    robot = load_robot(ROBOTS / robot_file)
    q = robot.home + 0.1
    T = fk(robot, q)
    fk_frames(robot, q)
    frame_poses(robot, q)
    frame_poses(robot, q, relative=True)
    jacobian(robot, q)
    task_measures(robot, q)
    ik(robot, T)  # cold
    ik(robot, T, q)  # warm, already there
    ik(robot, T, robot.home)  # warm, from elsewhere
    ik(robot, T, method="numerical")
    far = T.copy()
    far[:3, 3] += 10.0  # beyond reach
    ik(robot, far, restarts=2)
    follow(robot, far, q)  # a gizmo dragged beyond reach: warm from q, no restarts
    follow(robot, T, robot.home)
    cartesian_step(robot, q, "world", "x", 0.001)
    cartesian_step(robot, q, "tool", "z", 0.01)
    ik_batch(robot, np.stack([T, T]))
    ik_solutions(robot, T)
    cartesian_path(robot, np.stack([T, T]), q)


@pytest.mark.parametrize("robot_file", ["puma560.yaml", "stanford.yaml", "scara.yaml", "cartesian.yaml"])
def test_the_exercise_covers_what_the_api_passes_the_kernels(
    calls: set[tuple[str, tuple[Any, ...]]], robot_file: str
) -> None:
    assert app.collision.world is not None  # its exercise is registered beside warm.exercise
    exercised = _exercised(calls)
    _api(robot_file)
    missing = _missing(calls, exercised)
    assert not missing, missing


def test_the_exercise_covers_dynamics_and_collision_calls(calls: set[tuple[str, tuple[Any, ...]]]) -> None:
    exercised = _exercised(calls)
    robot = load_robot(ROBOTS / "puma560.yaml")  # has link masses
    q, Q, z = robot.home + 0.1, np.stack([robot.home, robot.home + 0.1]), np.zeros(robot.n)
    tau = rne(robot, q, z, z)
    rne(robot, Q, np.zeros_like(Q), np.zeros_like(Q))
    gravload(robot, q)
    gravload(robot, Q)
    inertia(robot, q)
    inertia(robot, Q)
    coriolis(robot, q, z)
    accel(robot, q, z, tau)
    fall(robot, q, duration=0.002)
    scene = load_scene(ROBOTS / "scara_table.yaml")
    qs = [sr.q for sr in scene.robots]
    app.collision.collisions(scene, qs)
    app.collision.clearance(scene, qs)
    app.collision.check_path(scene, [np.stack([q, q]) for q in qs])
    missing = _missing(calls, exercised)
    assert not missing, missing
