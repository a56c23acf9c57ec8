"""Scene files: several robots (each from a robot file, with its own base, name and start pose), static boxes, the
view's up direction and named motions. A file with a top-level `robots:` key is a scene; docs/robot-format.md
documents the keys. Everything is converted to SI (m, rad, s).
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Literal

import numpy as np
import yaml

from app.kinematics.chain import Array, Robot, frozen_array
from app.kinematics.shapes import CollisionShape, MeshData, ShapeKind

from . import expr
from .collision import BASE_NAME, BODY_SHAPES, read_allowed, read_shape_of
from .errors import Collector, RobotFileError
from .filestate import kept_per_file_state
from .loader import ROBOT_KEYS, check_limits, load_robot, robot_from_node
from .nodes import V, compile_quantity, compose, is_scene, read_color, read_text, read_transform, read_units

LoopMode = Literal["none", "loop", "pingpong"]

SCENE_KEYS = ("name", "description", "units", "up", "robots", "bodies", "motions", "allowed_collisions")
SCENE_ROBOT_KEYS = ("file", "name", "base", "q", "color")
BODY_KEYS = ("name", *BODY_SHAPES, "color", "opacity", "collide")
MOTION_KEYS = ("name", "loop", "dt", "keyframes", "sweep", "pose")
SWEEP_KEYS = ("var", "from", "to", "step", "count")
LOOP_MODES: tuple[str, ...] = ("none", "loop", "pingpong")

DEFAULT_DT = 0.1  # s between keyframes that give no time (the seed's GIF frame delay)
DEFAULT_BODY_COLOR = (0.7, 0.7, 0.7)
MAX_FRAMES = 100_000
_VAR_NAME = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")


@dataclass(frozen=True, eq=False)
class SceneRobot:
    """A robot placed in a scene. robot: the model with the scene's base, name and colour applied; q: (n,) start
    configuration [rad | m]."""

    name: str
    robot: Robot
    q: Array


@dataclass(frozen=True, eq=False)
class Body:
    """A static body in the world. T: (4, 4) pose of its centre [m] (a plane's point nearest the origin, z its
    normal); size: its dimensions [m] as CollisionShape has them (a box's (3,) edge lengths along its own x, y, z);
    color: rgb 0..1; opacity: 0..1; kind: box, sphere, cylinder, capsule, mesh or plane; mesh: a mesh body's
    triangles; collide: False for a body that is only drawn."""

    name: str
    T: Array
    size: Array
    color: tuple[float, float, float]
    opacity: float
    kind: ShapeKind = "box"
    mesh: MeshData | None = None
    collide: bool = True

    @property
    def shape(self) -> CollisionShape:
        """The body as a collision shape in the world frame."""
        return CollisionShape(self.kind, tuple(float(x) for x in self.size), self.T, self.mesh)


@dataclass(frozen=True, eq=False)
class Motion:
    """A keyframed joint path. times: (M,) [s] from 0, increasing; q: robot name -> (M, n) [rad | m];
    loop: "none" (play once), "loop" (restart) or "pingpong" (forward, then back)."""

    name: str
    loop: LoopMode
    times: Array
    q: Mapping[str, Array]

    @property
    def robots(self) -> tuple[str, ...]:
        return tuple(self.q)

    @property
    def duration(self) -> float:
        """[s] from the first frame to the last."""
        return float(self.times[-1] - self.times[0])


@dataclass(frozen=True, eq=False)
class Scene:
    """What a scene file describes. up: (3,) unit view-up axis; source: the file it came from."""

    name: str
    robots: tuple[SceneRobot, ...]
    bodies: tuple[Body, ...]
    up: Array
    motions: tuple[Motion, ...]
    source: str | None = None
    description: str = ""
    allowed_collisions: tuple[tuple[str, str], ...] = ()  # pairs of part names (collision_names) never checked
    warnings: tuple[RobotFileError, ...] = ()  # problems the file loaded despite (RobotFileError values, file:line)

    @property
    def collision_names(self) -> tuple[str, ...]:
        """The names contacts use: each robot's links ("base" and its joint names, prefixed "robot/" when the scene
        holds several robots), then the bodies that collide."""
        several = len(self.robots) > 1
        out = [
            f"{r.name}/{link}" if several else link
            for r in self.robots
            for link in (BASE_NAME, *(j.name for j in r.robot.joints))
        ]
        return (*out, *(b.name for b in self.bodies if b.collide))

    def robot(self, name: str) -> SceneRobot:
        for r in self.robots:
            if r.name == name:
                return r
        raise KeyError(f"scene {self.name} has no robot {name!r}")

    def motion(self, name: str) -> Motion:
        for m in self.motions:
            if m.name == name:
                return m
        raise KeyError(f"scene {self.name} has no motion {name!r}")


def scene_of_robot(robot: Robot, source: str | None = None, warnings: tuple[RobotFileError, ...] = ()) -> Scene:
    """A scene holding one robot at its home pose (what load_scene returns for a plain robot file)."""
    return Scene(
        name=robot.name,
        robots=(SceneRobot(robot.name, robot, robot.home),),
        bodies=(),
        up=frozen_array([0.0, 0.0, 1.0]),
        motions=(),
        source=source,
        description=robot.description,
        warnings=warnings,
    )


# --------------------------------------------------------------------------------------------------------------------
def _resolve(v: V, base_dir: Path) -> str:
    """A scene's robot `file`, relative to the scene's folder and not leaving it -> the path to open."""
    rel = v.text()
    p = Path(rel)
    root = base_dir.resolve()
    target = (base_dir / p).resolve()
    if p.is_absolute() or not (target == root or root in target.parents):
        raise v.error("path_escape", file=rel)
    return os.path.normpath(base_dir / p)


def _joint_kinds(robot: Robot) -> list[str]:
    return ["angle" if r else "length" for r in robot.is_revolute]


def _read_q(v: V, robot: Robot) -> Array:
    """n joint values in the scene file's units -> (n,) [rad | m], within the robot's limits."""
    vals = v.quantities(_joint_kinds(robot), robot.n)
    _check(v, vals, robot)
    return np.array(vals)


def _check(v: V, vals: list[float], robot: Robot) -> None:
    kinds = ["revolute" if r else "prismatic" for r in robot.is_revolute]
    check_limits(v, vals, kinds, [(float(a), float(b)) for a, b in robot.qlim], v.ctx.units)


def _read_robots(v: V, base_dir: Path, c: Collector) -> tuple[list[SceneRobot], bool]:
    """The scene's robot entries, each read on its own: an entry's mistakes (and those of the robot file it names)
    go to `c` and the entry is left out. Also whether every entry read."""
    items = v.items(what="a list of robots ({file: ..., name: ..., base: ..., q: ...})")
    if not items:
        raise v.error("empty_list", item="robot")
    out: list[SceneRobot] = []
    seen: dict[str, str] = {}
    for item in items:
        with c.part():
            out.append(_read_robot(item, base_dir, seen, c))
    return out, len(out) == len(items)


def _read_robot(item: V, base_dir: Path, seen: dict[str, str], c: Collector) -> SceneRobot:
    """One robot entry; seen: name -> key path of the entries read before. Its independent keys are read apart, so
    a wrong base and a wrong colour are both reported; the first error is raised once all are read."""
    e = item.mapping(SCENE_ROBOT_KEYS, required=("file",), what="a robot entry ({file: ..., ...})", collect=c)
    mine = Collector()
    robot: Robot | None = None
    with mine.part():
        robot = load_robot(_resolve(e["file"], base_dir))
    name = robot.name if robot is not None else item.path
    with mine.part():
        name = e["name"].text() if "name" in e else name
        if name in seen:
            at = e["name"] if "name" in e else item
            raise at.error("duplicate_name", name=name, first=seen[name], path=item.child_path("name"))
        seen[name] = item.path
    changes: dict[str, object] = {"name": name}
    with mine.part():
        if "base" in e:  # replaces the robot file's base, like SerialLink(leg, 'base', ...)
            changes["base"] = read_transform(e["base"])
    with mine.part():
        if "color" in e:
            changes["color"] = read_color(e["color"])
    q = None
    if robot is not None and mine.ok:  # q is checked against the robot's limits: only once the robot reads
        robot = robot.replace(**changes)
        with mine.part():
            q = _read_q(e["q"], robot) if "q" in e else robot.home
    mine.raise_any()
    assert robot is not None and q is not None
    return SceneRobot(name, robot, frozen_array(q))


def _read_bodies(v: V, c: Collector) -> tuple[list[Body], bool]:
    """The scene's static bodies, each read on its own (a body's mistakes go to `c` and the body is left out). Also
    whether every body read."""
    out: list[Body] = []
    seen: dict[str, str] = {}
    items = v.items(what="a list of bodies")
    for i, item in enumerate(items):
        with c.part():
            out.append(_read_body(item, i, seen, c))
    return out, len(out) == len(items)


def _read_body(item: V, i: int, seen: dict[str, str], c: Collector) -> Body:
    e = item.mapping(BODY_KEYS, what="a body ({name: ..., box: ...})", collect=c)
    mine = Collector()
    name = f"body{i + 1}"
    with mine.part():
        name = e["name"].text() if "name" in e else name
        if name in seen:
            raise (e["name"] if "name" in e else item).error("duplicate_name", name=name, first=seen[name])
        seen[name] = item.path
    shape = None
    with mine.part():
        kinds = [k for k in BODY_SHAPES if k in e]
        if len(kinds) != 1:
            raise item.error("shape_form", allowed=", ".join(BODY_SHAPES))
        shape = read_shape_of(kinds[0], e[kinds[0]])
    color, opacity, collide = DEFAULT_BODY_COLOR, 1.0, True
    with mine.part():
        color = read_color(e["color"]) if "color" in e else DEFAULT_BODY_COLOR
    with mine.part():
        opacity = e["opacity"].quantity("plain") if "opacity" in e else 1.0
        if not 0.0 <= opacity <= 1.0:
            raise e["opacity"].error("out_of_range", low=0, high=1, value=f"{opacity:.12g}")
    with mine.part():
        collide = e["collide"].boolean() if "collide" in e else True
    mine.raise_any()
    assert shape is not None
    size = frozen_array(shape.size)
    return Body(name, frozen_array(shape.T), size, color, opacity, shape.kind, shape.mesh, collide)


def _read_up(v: V) -> Array:
    up = v.quantities("plain", 3)
    if sorted(abs(c) for c in up) != [0.0, 0.0, 1.0]:
        raise v.error("bad_up", value=str([float(c) for c in up]))
    return np.array(up, dtype=np.float64)


def _read_loop(v: V) -> LoopMode:
    val = v.scalar()
    if isinstance(val, bool):  # YAML 1.1 reads "loop: no" / "off" as false
        return "loop" if val else "none"
    return v.choice(LOOP_MODES)  # type: ignore[return-value]


def _robot_entries(
    e: Mapping[str, V], robots: Mapping[str, SceneRobot], skip: tuple[str, ...], c: Collector
) -> dict[str, V]:
    """The entries of a keyframe / pose mapping that name robots; any other key is an unknown robot, recorded in `c`
    and left out."""
    out: dict[str, V] = {}
    for key, val in e.items():
        if key in skip:
            continue
        if key not in robots:
            params = {"name": key, "allowed": ", ".join(robots)}
            sugg = difflib.get_close_matches(key, list(robots), n=1, cutoff=0.6)
            if sugg:
                c.add(val.error("unknown_robot", "did_you_mean", suggestion=sugg[0], **params))
            else:
                c.add(val.error("unknown_robot", **params))
            continue
        out[key] = val
    return out


def _read_sweep(v: V) -> tuple[str, str, list[float]]:
    """sweep: {var, from, to, step | count} -> (variable name, its kind, values in SI)."""
    e = v.mapping(SWEEP_KEYS, required=("var", "from", "to"), what="a sweep ({var, from, to, step})")
    if ("step" in e) == ("count" in e):
        raise v.error("sweep_form")
    var = e["var"].text()
    if not _VAR_NAME.fullmatch(var) or var in expr.UNITS or var.lower() in ("pi", "nan", "inf", "infinity"):
        raise e["var"].error(
            "bad_expression", text=var, reason="a variable name is a word like i or s (not pi or a unit)"
        )
    # The variable's kind comes from the first unit written on from/to/step; values without a unit use the
    # file's unit of that kind, as every other number in the file does.
    kind = "plain"
    for key in ("from", "to", "step"):
        if key in e:
            unit = _unit_of(e[key])
            if unit is not None:
                kind = expr.UNITS[unit][0]
                break
    start = e["from"].quantity(kind)
    stop = e["to"].quantity(kind)
    if "count" in e:
        cv = e["count"]
        count = cv.scalar()
        if isinstance(count, bool) or not isinstance(count, int) or count < 1:
            raise cv.error("wrong_type", expected="a whole number >= 1", got=cv.describe())
        if count > MAX_FRAMES:
            raise cv.error("sweep_too_long", count=count, limit=MAX_FRAMES)
        values = [start] if count == 1 else list(np.linspace(start, stop, count))
        return var, kind, [float(x) for x in values]
    step = e["step"].quantity(kind)
    # MATLAB's colon a:s:b: a + k·s for k = 0, 1, ... while not past b (a relative tolerance absorbs rounding).
    span = (stop - start) / step if step != 0 else -1.0
    if step == 0 or span < -1e-9:
        raise e["step"].error("sweep_empty", start=_show(e["from"]), stop=_show(e["to"]), step=_show(e["step"]))
    count = math.floor(span + 1e-9) + 1
    if count > MAX_FRAMES:
        raise e["step"].error("sweep_too_long", count=count, limit=MAX_FRAMES)
    return var, kind, [start + k * step for k in range(count)]


def _show(v: V) -> str:
    return str(v.scalar())


def _unit_of(v: V) -> str | None:
    if not isinstance(v.node, yaml.ScalarNode):
        return None
    val = v.scalar()
    if not isinstance(val, str):
        return None
    try:
        return expr.parse(val).unit
    except expr.ExprError:
        return None  # reported when the value itself is read


def _read_motion(v: V, robots: Mapping[str, SceneRobot], seen: dict[str, str], c: Collector) -> Motion:
    """One motion; seen: name -> key path of the motions before. Its independent parts (name, loop, dt, each
    keyframe's time and each robot's joint values in it, each robot of a sweep) are read apart: the first error is
    raised once all are read, the others in its `more`; unknown keys go to `c`."""
    e = v.mapping(MOTION_KEYS, required=("name",), what="a motion ({name, keyframes | sweep, ...})", collect=c)
    mine = Collector()
    name = ""
    with mine.part():
        name = e["name"].text()
        if name in seen:
            raise v.error("duplicate_name", name=name, first=seen[name], path=v.child_path("name"))
        seen[name] = v.path
    loop: LoopMode = "none"
    dt = DEFAULT_DT
    with mine.part():
        loop = _read_loop(e["loop"]) if "loop" in e else "none"
    with mine.part():
        dt = e["dt"].quantity("time") if "dt" in e else DEFAULT_DT
        if not dt > 0:
            raise e["dt"].error("not_positive", value=f"{dt:.12g}")
    has_kf, has_sweep = "keyframes" in e, "sweep" in e
    if has_kf == has_sweep or (has_kf and "pose" in e):
        mine.add(v.error("motion_form"))
        mine.raise_any()

    rows: dict[str, list[list[float]]] = {}
    times: list[float] = []
    if has_kf:
        frames: list[V] = []
        with mine.part():
            frames = e["keyframes"].items(what="a list of keyframes ({t: ..., <robot>: [...]})")
            if not frames:
                raise e["keyframes"].error("empty_list", item="keyframe")
        if not frames:
            mine.raise_any()
        current = {n: [float(x) for x in r.q] for n, r in robots.items()}
        moved: set[str] = set()
        for frame in frames:
            t = times[-1] + dt if times else 0.0
            entries: dict[str, V] = {}
            with mine.part():
                fe = frame.mapping(None, what="a keyframe ({t: ..., <robot>: [...]})")
                entries = _robot_entries(fe, robots, ("t",), mine)
                if "t" in fe:
                    t = fe["t"].quantity("time")
                    if times and not t > times[-1]:
                        raise fe["t"].error("times_order", t=f"{t:.12g}", prev=f"{times[-1]:.12g}")
            times.append(t)
            for rname, qv in entries.items():
                with mine.part():
                    current[rname] = [float(x) for x in _read_q(qv, robots[rname].robot)]
                    moved.add(rname)
            for rname in robots:
                rows.setdefault(rname, []).append(list(current[rname]))
        rows = {k: val for k, val in rows.items() if k in moved}
        if times[0] != 0.0:  # times count from the first keyframe
            t0 = times[0]
            times = [t - t0 for t in times]
    else:
        sweep: tuple[str, str, list[float]] | None = None
        with mine.part():
            sweep = _read_sweep(e["sweep"])
        entries = {}
        with mine.part():
            if "pose" not in e:
                raise e["sweep"].error("missing_key", key="pose", path=v.child_path("pose"))
            entries = _robot_entries(
                e["pose"].mapping(None, what="a mapping of robot -> joint values"), robots, (), mine
            )
        if sweep is None:
            mine.raise_any()
        assert sweep is not None
        for rname, qv in entries.items():
            with mine.part():
                rows[rname] = _sweep_rows(qv, robots[rname].robot, *sweep)
        times = [k * dt for k in range(len(sweep[2]))]
    mine.raise_any()
    if not rows:
        raise v.error("motion_no_robot")
    q_map = {k: frozen_array(np.array(val, dtype=np.float64)) for k, val in rows.items()}
    return Motion(name, loop, frozen_array(times), MappingProxyType(q_map))


def _sweep_rows(qv: V, robot: Robot, var: str, kind: str, values: list[float]) -> list[list[float]]:
    """A sweep's joint values of one robot: its expressions in `var` evaluated at every value [rad | m]."""
    items = qv.items(robot.n, what="a list of joint values")
    fns = [compile_quantity(item, k) for item, k in zip(items, _joint_kinds(robot), strict=True)]
    out: list[list[float]] = []
    for x in values:
        env = {**qv.ctx.variables, var: (x, kind)}
        q = [fn(env) for fn in fns]
        _check(qv, q, robot)
        out.append(q)
    return out


def _read_motions(v: V, robots: Mapping[str, SceneRobot], c: Collector) -> list[Motion]:
    """The scene's motions, each read on its own (a motion's mistakes go to `c` and the motion is left out)."""
    out: list[Motion] = []
    seen: dict[str, str] = {}
    for mv in v.items(what="a list of motions"):
        with c.part():
            out.append(_read_motion(mv, robots, seen, c))
    return out


def scene_from_node(root: V, base_dir: Path, *, default_name: str = "scene", source: str | None = None) -> Scene:
    """Read a scene file's root value (or a plain robot file's, giving a scene of one). Every independent mistake
    is found: the first (by line) is raised with the others in its `more`. units stop the read (the rest is read in
    them); motions are read only when every robot reads, the allowed collisions only when the bodies do too (their
    names would be missing)."""
    if not is_scene(root):
        return scene_of_robot(robot_from_node(root, default_name=default_name, source=source), source)
    c = Collector()
    try:
        top = root.mapping(SCENE_KEYS, required=("robots",), what="a scene file", collect=c)
        root.ctx.units = read_units(top.get("units"))
    except RobotFileError as err:
        c.add(err)
        c.raise_any()
        raise
    name, description = default_name, ""
    up = np.array([0.0, 0.0, 1.0])
    with c.part():
        name = top["name"].text() if "name" in top else default_name
    with c.part():
        description = top["description"].text() if "description" in top else ""
    with c.part():
        up = _read_up(top["up"]) if "up" in top else up
    robots: list[SceneRobot] = []
    bodies: list[Body] = []
    robots_ok = bodies_ok = False
    with c.part():
        robots, robots_ok = _read_robots(top["robots"], base_dir, c)
    with c.part():
        bodies, bodies_ok = _read_bodies(top["bodies"], c) if "bodies" in top else ([], True)
    motions: list[Motion] = []
    if robots_ok and "motions" in top:
        with c.part():
            motions = _read_motions(top["motions"], {r.name: r for r in robots}, c)
    scene = Scene(
        name=name,
        robots=tuple(robots),
        bodies=tuple(bodies),
        up=frozen_array(up),
        motions=tuple(motions),
        source=source,
        description=description,
    )
    if robots_ok and bodies_ok and "allowed_collisions" in top:
        with c.part():
            allowed = read_allowed(top["allowed_collisions"], scene.collision_names)
            scene = dataclasses.replace(scene, allowed_collisions=allowed)
    c.raise_any()
    return scene


def scene_from_yaml(text: str, file: str = "<text>", base_dir: str | os.PathLike[str] = ".") -> Scene:
    """A Scene from scene-file YAML text; robot files are resolved relative to base_dir."""
    return scene_from_node(compose(text, file), Path(base_dir), source=None)


_OWN_KEYS = frozenset(k.lower() for k in (*ROBOT_KEYS, *SCENE_KEYS))
_LISTED_UNREAD = 1 << 20  # [bytes] a YAML file larger than this is listed without being read


@kept_per_file_state
def may_be_pendant_yaml(path: str, size: int) -> bool:
    """Whether a .yaml file in a served folder may be a Pendant robot or scene file (the picker lists it): a mapping
    with `joints` or `robots`, or two other of their top-level keys (any case), or a file that does not read as YAML,
    is empty, or is large (listed, so that its error is shown). Any other mapping, or a list, is another program's
    file: a ROS package's joint_limits.yaml, inertial.yaml or rosdoc.yaml, a CI workflow (whose `name` is one of
    ours). Called with the path alone; read again only when the file changed (filestate)."""
    if size > _LISTED_UNREAD:
        return True
    try:
        with open(path, encoding="utf-8") as f:
            data = yaml.load(f, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except (OSError, UnicodeDecodeError, yaml.YAMLError):
        return True
    if isinstance(data, dict):
        keys = {str(k).lower() for k in data} & _OWN_KEYS
        return not data or "joints" in keys or "robots" in keys or len(keys) >= 2
    return not isinstance(data, list) or not data


def load_scene(path: str | os.PathLike[str]) -> Scene:
    """Load a scene file, or a plain robot file (.yaml/.yml/.urdf/.xacro) as a scene of one robot. SI units.

    Raises RobotFileError naming file:line and the key path."""
    file = str(path)
    p = Path(path)
    if p.suffix.lower() in (".urdf", ".xacro"):
        from .urdf import read_urdf

        robot, warnings = read_urdf(p)
        return scene_of_robot(robot, file, warnings)
    if p.suffix.lower() not in (".yaml", ".yml"):
        return scene_of_robot(load_robot(path), file)
    root = compose(read_text(path), file)
    return scene_from_node(root, p.parent, default_name=p.stem, source=file)


__all__ = [
    "Body",
    "Motion",
    "RobotFileError",
    "Scene",
    "SceneRobot",
    "load_scene",
    "may_be_pendant_yaml",
    "scene_from_yaml",
]
