"""Subcommands of the `pendant` command line, one a module."""

from __future__ import annotations

import numpy as np

from app.kinematics import Robot


def pick_robot(path: str, name: str | None) -> tuple[Robot, np.ndarray]:
    """The robot of a robot or scene file (by name when there are several) and its start pose in file units."""
    from app.robotfile import load_scene

    scene = load_scene(path)
    names = [r.name for r in scene.robots]
    if name is None:
        if len(scene.robots) != 1:
            raise ValueError(f"{path} holds several robots ({', '.join(names)}): choose one with --robot")
        chosen = scene.robots[0]
    else:
        matches = [r for r in scene.robots if r.name == name]
        if not matches:
            raise ValueError(f"{path} has no robot {name!r}; it has {', '.join(names)}")
        chosen = matches[0]
    return chosen.robot, chosen.robot.to_file_units(chosen.q)
