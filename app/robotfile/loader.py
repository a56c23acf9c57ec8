"""Robot files (YAML) -> the chain model, with every error naming file:line, the key path and the fix.

The YAML is composed into a node tree (yaml.compose with the SafeLoader, so exactly yaml.safe_load's types), and
read here node by node with nodes.V: each value keeps its line, so "robots/scara.yaml:14: joints[3].qlim: ..." can
be said. This module knows the robot-file keys; nodes.py the values every file shares (units, transforms, colours).
Values are converted to SI (m, rad) as they are read; the file's units are kept in Robot.units.
The format is documented in docs/robot-format.md.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import yaml

from app.kinematics.chain import Array, ControllerMap, DHRow, DHTable, Robot, Units
from app.kinematics.dh import robot_from_dh

from .collision import read_robot_collision
from .defaults import (
    DEFAULT_QD_MAX_PRISMATIC,
    DEFAULT_QD_MAX_REVOLUTE,
    DEFAULT_QLIM_REVOLUTE,
    DEFAULT_V_MAX,
    DEFAULT_W_MAX,
)
from .dynamics import DYNAMICS_KEYS, read_dynamics
from .errors import Collector, RobotFileError
from .nodes import V, compose, fmt_num, is_scene, read_color, read_text, read_transform, read_units

ROBOT_KEYS = (
    "name",
    "description",
    "units",
    "convention",
    "base",
    "tool",
    "joints",
    "home",
    "poses",
    "ik_mask",
    "v_max",
    "w_max",
    "color",
    "base_collision",
    "allowed_collisions",
    "controller",
)
CONTROLLER_KEYS = ("joint_offsets", "joint_signs")
JOINT_KEYS = (
    "name",
    "type",
    "theta",
    "d",
    "a",
    "alpha",
    "offset",
    "qlim",
    "qd_max",
    "continuous",
    "convention",
    "modified",
    "collision",
    *DYNAMICS_KEYS,
)
RESERVED_POSES = ("home", "zero")


# --------------------------------------------------------------------------------------------------------------------
# Robot files
# --------------------------------------------------------------------------------------------------------------------
def _joint_conv(entries: Mapping[str, V], convention: str, index: int) -> None:
    """A per-joint `convention:` or `modified:` must agree with the robot's (a table never mixes conventions)."""
    if "convention" in entries:
        value = entries["convention"].choice(("standard", "modified"))
        if value != convention:
            raise entries["convention"].error("mixed_convention", joint=index + 1, value=value, robot=convention)
    if "modified" in entries:
        value = "modified" if entries["modified"].boolean() else "standard"
        if value != convention:
            raise entries["modified"].error("mixed_convention", joint=index + 1, value=value, robot=convention)


def _in_file_units(si: float, kind: str, units: Units) -> str:
    return fmt_num(si / (units.angle_scale if kind == "revolute" else units.length_scale))


def read_joint(v: V, index: int, convention: str | None) -> tuple[DHRow, V]:
    """One entry of `joints` -> DHRow (SI). convention None: the robot's is unknown (not checked). Every independent
    mistake of the joint is found: the first is raised with the others in its `more`."""
    c = Collector()
    try:
        e = v.mapping(JOINT_KEYS, required=("type",), what="a joint (a mapping with type, d, a, alpha, ...)", collect=c)
        kind = e["type"].choice(("revolute", "prismatic"))
    except RobotFileError as err:  # without its type nothing else of the joint can be read
        c.add(err)
        c.raise_any()
        raise
    if convention is not None:
        with c.part():
            _joint_conv(e, convention, index)
    name = f"q{index + 1}"
    with c.part():
        name = e["name"].text() if "name" in e else name
    q_kind = "angle" if kind == "revolute" else "length"
    theta = d = a = alpha = offset = 0.0
    with c.part():
        theta = e["theta"].quantity("angle") if "theta" in e else 0.0
        if kind == "revolute" and theta != 0.0:
            raise e["theta"].error("revolute_theta", joint=index + 1)
    with c.part():
        d = e["d"].quantity("length") if "d" in e else 0.0
        if kind == "prismatic" and d != 0.0:
            raise e["d"].error("prismatic_d", joint=index + 1)
    with c.part():
        a = e["a"].quantity("length") if "a" in e else 0.0
    with c.part():
        alpha = e["alpha"].quantity("angle") if "alpha" in e else 0.0
    with c.part():
        offset = e["offset"].quantity(q_kind) if "offset" in e else 0.0

    continuous = False
    qlim = DEFAULT_QLIM_REVOLUTE
    with c.part():
        continuous = e["continuous"].boolean() if "continuous" in e else False
        if continuous and kind == "prismatic":
            raise e["continuous"].error("prismatic_continuous")
        if continuous and "qlim" in e:
            raise e["qlim"].error("continuous_with_qlim")
        if "qlim" in e:
            low, high = e["qlim"].quantities(q_kind, 2)
            if low > high:
                units = v.ctx.units
                raise e["qlim"].error(
                    "qlim_order", low=_in_file_units(low, kind, units), high=_in_file_units(high, kind, units)
                )
            qlim = (low, high)
        elif continuous:
            qlim = (-math.inf, math.inf)
        elif kind == "prismatic":
            raise v.error("prismatic_needs_qlim", "qlim_example", path=v.child_path("qlim"))

    qd_max = DEFAULT_QD_MAX_REVOLUTE if kind == "revolute" else DEFAULT_QD_MAX_PRISMATIC
    with c.part():
        qd_max = e["qd_max"].quantity(q_kind) if "qd_max" in e else qd_max
        if not qd_max > 0:
            raise e["qd_max"].error("not_positive", value=_in_file_units(qd_max, kind, v.ctx.units))
    dyn = None
    with c.part():
        dyn = read_dynamics(e)
    c.raise_any()
    row = DHRow(
        theta=theta,
        d=d,
        a=a,
        alpha=alpha,
        kind=kind,  # type: ignore[arg-type]
        offset=offset,
        qlim=qlim,
        name=name,
        qd_max=qd_max,
        continuous=continuous,
        dyn=dyn,
    )
    return row, e["name"] if "name" in e else v


def read_configuration(v: V, rows: Sequence[DHRow | tuple[str, tuple[float, float]]], units: Units) -> Array:
    """A joint configuration (list of n values in the file's units) -> (n,) [rad | m], checked against the limits.
    rows: the robot's DH rows, or (kind, qlim) pairs."""
    kinds = [r.kind if isinstance(r, DHRow) else r[0] for r in rows]
    lims = [r.qlim if isinstance(r, DHRow) else r[1] for r in rows]
    vals = v.quantities(["angle" if k == "revolute" else "length" for k in kinds], len(rows))
    check_limits(v, vals, kinds, lims, units)
    return np.array(vals, dtype=np.float64)


def check_limits(
    v: V, vals: Sequence[float], kinds: Sequence[str], lims: Sequence[tuple[float, float]], units: Units
) -> None:
    """Raise outside_qlim at the first value outside its inclusive limits."""
    items = v.items() if v.is_list else [v] * len(vals)
    for i, (q, kind, (lo, hi)) in enumerate(zip(vals, kinds, lims, strict=True)):
        if not lo <= q <= hi:
            raise items[i].error(
                "outside_qlim",
                joint=i + 1,
                value=_in_file_units(q, kind, units),
                low=_in_file_units(lo, kind, units),
                high=_in_file_units(hi, kind, units),
            )


def robot_from_node(root: V, *, default_name: str = "robot", source: str | None = None) -> Robot:
    """Read a robot file's root value into a Robot (SI). Every independent mistake is found: the first (by line)
    is raised with the others in its `more` (units and convention come first: the rest is read in them, so a mistake
    there stops the read; what needs the joints is checked only when every joint reads)."""
    if is_scene(root):
        raise root.error("scene_not_robot")
    c = Collector()
    try:
        top = root.mapping(
            ROBOT_KEYS, required=("joints",), what="a robot file (a mapping with name, joints, ...)", collect=c
        )
        ctx = root.ctx
        units = read_units(top.get("units"))
        ctx.units = units
        convention = top["convention"].choice(("standard", "modified")) if "convention" in top else "standard"
    except RobotFileError as err:
        c.add(err)
        c.raise_any()
        raise
    name, description = default_name, ""
    with c.part():
        name = top["name"].text() if "name" in top else default_name
    with c.part():
        description = top["description"].text() if "description" in top else ""
    base = tool = np.eye(4)
    with c.part():
        base = read_transform(top.get("base"))
    with c.part():
        tool = read_transform(top.get("tool"))

    joint_items: list[V] = []
    with c.part():
        joint_items = top["joints"].items(what="a list of joints")
        if not joint_items:
            raise top["joints"].error("empty_list", item="joint")
    rows: list[DHRow] = []
    seen: dict[str, str] = {}
    for i, jv in enumerate(joint_items):
        with c.part():
            row, name_v = read_joint(jv, i, convention)
            if row.name in seen:
                raise name_v.error("duplicate_name", name=row.name, first=seen[row.name], path=jv.child_path("name"))
            seen[row.name] = jv.path
            rows.append(row)
    joints_ok = c.ok and len(rows) == len(joint_items) and bool(rows)

    home = np.zeros(len(rows))
    poses: list[tuple[str, Array]] = []
    if joints_ok:
        if "home" in top:
            with c.part():
                home = read_configuration(top["home"], rows, units)
        else:  # zero, moved into the limits where zero is outside them (e.g. a prismatic joint with qlim [0.3, 1.2])
            home = np.clip(np.zeros(len(rows)), [r.qlim[0] for r in rows], [r.qlim[1] for r in rows])
        if "poses" in top:
            with c.part():
                for pname, pv in top["poses"].mapping(None, what="a mapping of pose name -> joint values").items():
                    with c.part():
                        if pname in RESERVED_POSES:
                            raise pv.error("reserved_pose", name=pname)
                        poses.append((pname, read_configuration(pv, rows, units)))

    ik_mask = None
    v_max, w_max, color = DEFAULT_V_MAX, DEFAULT_W_MAX, None
    with c.part():
        ik_mask = read_mask(top["ik_mask"]) if "ik_mask" in top else None
    with c.part():
        v_max = _positive(top, "v_max", "length", DEFAULT_V_MAX)
    with c.part():
        w_max = _positive(top, "w_max", "angle", DEFAULT_W_MAX)
    with c.part():
        color = read_color(top["color"]) if "color" in top else None
    collision = controller = None
    if joints_ok:
        with c.part():
            collision = read_robot_collision(top, joint_items, JOINT_KEYS, [r.name for r in rows])
        with c.part():
            controller = read_controller(top["controller"], rows) if "controller" in top else None
    c.raise_any()

    return robot_from_dh(
        DHTable(convention, tuple(rows)),  # type: ignore[arg-type]
        name=name,
        base=base,
        tool=tool,
        home=home,
        poses=tuple(poses),
        ik_mask=ik_mask,
        v_max=v_max,
        w_max=w_max,
        units=units,
        source=source,
        color=color,
        description=description,
        collision=collision,
        controller=controller,
    )


def read_controller(v: V, rows: Sequence[DHRow]) -> ControllerMap:
    """controller: {joint_offsets: [...], joint_signs: [...]}: the controller's joint value of coordinate i is
    joint_signs[i] · q_i + joint_offsets[i] (offsets in the file's units, default 0; signs 1 or -1, default 1)."""
    e = v.mapping(CONTROLLER_KEYS, what="a controller block {joint_offsets: [...], joint_signs: [...]}")
    n = len(rows)
    offsets = [0.0] * n
    if "joint_offsets" in e:
        offsets = e["joint_offsets"].quantities(["angle" if r.kind == "revolute" else "length" for r in rows], n)
    signs = [1.0] * n
    if "joint_signs" in e:
        for item in e["joint_signs"].items(n, what=f"a list of {n} signs (1 or -1)"):
            val = item.scalar() if isinstance(item.node, yaml.ScalarNode) else None
            if isinstance(val, bool) or val not in (1, -1):
                raise item.error("controller_signs", value=item.describe() if not isinstance(val, int) else val)
            signs.append(float(val))
        signs = signs[n:]
    return ControllerMap(np.array(offsets), np.array(signs))


def read_mask(v: V) -> Array:
    """ik_mask: six 0/1 weights (world x y z rx ry rz)."""
    items = v.items(6, what="a list of six 0/1 values")
    out = []
    for item in items:
        val = item.scalar() if isinstance(item.node, yaml.ScalarNode) else None
        if isinstance(val, bool) or val not in (0, 1):
            raise item.error("not_binary", value=item.describe() if not isinstance(val, (int, float)) else val)
        out.append(float(val))
    return np.array(out)


def _positive(top: Mapping[str, V], key: str, kind: str, default: float) -> float:
    if key not in top:
        return default
    val = top[key].quantity(kind)
    if not val > 0:  # said in the file's units, as it was written
        scale = top[key].ctx.units.length_scale if kind == "length" else top[key].ctx.units.angle_scale
        raise top[key].error("not_positive", value=fmt_num(val / scale))
    return val


def robot_from_yaml(
    text: str, file: str = "<text>", *, default_name: str = "robot", source: str | None = None
) -> Robot:
    """A Robot from robot-file YAML text; errors name `file`. The robot builder validates edits through this."""
    return robot_from_node(compose(text, file), default_name=default_name, source=source)


SUFFIXES = (".yaml", ".yml", ".urdf", ".xacro")


def load_robot(path: str | os.PathLike[str]) -> Robot:
    """Load a robot file: .yaml/.yml (this format), .urdf (app.robotfile.urdf) or .xacro (expanded to URDF first,
    app.robotfile.xacro_in). Model in SI (m, rad).

    Raises RobotFileError (a ValueError) naming file:line, the key path and the fix.
    """
    file = str(path)
    suffix = Path(path).suffix.lower()
    if suffix in (".urdf", ".xacro"):
        return _load_urdf(path)
    if suffix not in (".yaml", ".yml"):
        raise RobotFileError(
            "unknown_suffix", {"suffix": suffix or "(none)", "allowed": ", ".join(SUFFIXES)}, file=file
        )
    return robot_from_yaml(read_text(path), file, default_name=Path(path).stem, source=file)


def _load_urdf(path: str | os.PathLike[str]) -> Robot:
    # The URDF reader is another module (and heavier imports); load it only when a URDF is asked for. A plain import
    # (not importlib) so the edge loader -> urdf is visible to readers and to tests/test_architecture.py.
    try:
        from . import urdf
    except ModuleNotFoundError as exc:
        if exc.name not in ("app.robotfile.urdf", "app.robotfile"):
            raise
        raise RobotFileError("urdf_unavailable", {}, file=str(path)) from None
    return urdf.load_urdf(os.fspath(path))
