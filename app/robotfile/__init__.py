"""Robot and scene files -> the chain model: YAML robot files (docs/robot-format.md), scenes, the writer.

load_robot(path) -> Robot and load_scene(path) -> Scene are the entry points; every problem in a file is a
RobotFileError (a ValueError) that names file:line, the key path and the fix, with a stable code and params.
"""

from .errors import HINTS, TEMPLATES, RobotFileError
from .loader import load_robot, robot_from_yaml
from .scene import Body, Motion, Scene, SceneRobot, load_scene, scene_from_yaml
from .writer import atomic_write_text, robot_to_yaml

__all__ = [
    "HINTS",
    "TEMPLATES",
    "Body",
    "Motion",
    "RobotFileError",
    "Scene",
    "SceneRobot",
    "atomic_write_text",
    "load_robot",
    "load_scene",
    "robot_from_yaml",
    "robot_to_yaml",
    "scene_from_yaml",
]
