"""URDF in: a URDF file -> Robot, its tip candidates and its links' elements (writing URDF is urdf_export.py).

This module and urdf_export.py are the ones that touch yourdfpy, trimesh's mesh loading and lxml; all three are
imported inside the functions that need them, because importing yourdfpy and trimesh costs about a second at start-up.

We parse the XML ourselves (lxml, for line numbers) so that a malformed file names the element and line; the
chain is then checked against yourdfpy's get_transform in the tests. Fixed joints fold into the origin of the next
movable joint (or into the tool); every movable joint of a tree becomes a Joint with its parent index; mimic joints
follow their master (a mimic of a mimic is composed; yourdfpy would assume 0 there). URDF is SI, so lengths are metres
and sliders show degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal, NamedTuple

import numpy as np

from ..kinematics.chain import Array, Joint, Mimic, Robot, Units
from ..kinematics.transforms import homogeneous, rpy_to_matrix
from .errors import RobotFileError, register
from .urdf_dynamics import joint_dynamics, read_inertial, read_joint_drive
from .xacro_in import SIDECAR_SUFFIX, expand
from .xacro_in import SUFFIX as XACRO_SUFFIX

SIDECAR_KEYS = ("tip", "xacro_args")
# Speed limits given to imported joints whose <limit> has no velocity [rad/s | m/s].
DEFAULT_QD_REVOLUTE = math.pi
DEFAULT_QD_PRISMATIC = 0.5
# Travel given to a prismatic joint without <limit> whose mimic master is missing (it moves on its own) [m].
DEFAULT_PRISMATIC_TRAVEL = 0.1


# --- errors -----------------------------------------------------------------------------------------------------
# code -> English template for URDF problems, registered into errors.TEMPLATES (codes already there are reused:
# duplicate_name, qlim_order, yaml_syntax, unknown_key, wrong_type, file_unreadable).
URDF_TEMPLATES: dict[str, str] = {
    "urdf_xml": "not well-formed XML: {reason}",
    "urdf_xacro": "this is a xacro file; name it .xacro (Pendant expands those) or expand it: "
    "xacro {name} > robot.urdf",
    "urdf_root": "the root element must be <robot>, got <{tag}>",
    "urdf_missing_attr": "missing attribute '{attr}'",
    "urdf_numbers": '{attr}="{text}": expected {count} finite number(s)',
    "urdf_geometry": "expected one geometry: box, cylinder, sphere or mesh",
    "urdf_joint_type": "type '{type}' is not supported; expected revolute, continuous, prismatic or fixed",
    "urdf_missing_element": "missing <{what}>",
    "urdf_prismatic_limit": "a prismatic joint needs <limit lower=... upper=... effort=... velocity=...>",
    "urdf_zero_axis": "the joint axis must be a non-zero vector",
    "urdf_unknown_link": "{role} link '{link}' is not defined by any <link>",
    "urdf_two_parents": "link '{link}' already has parent joint '{other}'; a URDF is a tree",
    "urdf_no_root": "no root link: the joints form a cycle",
    "urdf_no_links": "<robot> has no <link>: nothing to load",
    "urdf_xacro_macros": "this xacro file defines no link at its top level (a file of macros or properties, which "
    "a robot's xacro includes); open the robot's own .xacro, the one that calls its macros",
    "urdf_many_roots": "several root links {roots}; connect them with joints",
    "urdf_disconnected": "the joint is not connected to the root link",
    "urdf_unknown_tip": "tip link '{tip}' is not a link of this URDF; candidates: {allowed}",
    "urdf_tip_fixed": "tip link '{tip}' is not moved by any joint; candidates: {allowed}",
    "urdf_mimic_cycle": "the mimic joints form a cycle",
    "urdf_mesh_escape": "mesh '{filename}' resolves to {resolved}, outside the upload's directory {root}; "
    "meshes must live inside it",
    "urdf_mesh_missing": "mesh '{filename}' not found (looked at {resolved}); the link is drawn without it",
    "urdf_mesh_bad": "cannot read mesh '{filename}': {reason}; the link is drawn without it",
    "urdf_mesh_repaired": "mesh '{filename}': {extra} bytes after its closing </COLLADA> were not read (drawn from "
    "the file up to that tag)",
    "urdf_package_missing": "mesh '{filename}': package '{package}' not found (searched {searched}); "
    "the link is drawn without it",
    "urdf_no_name": "<robot> has no name; using the file name '{name}'",
    "urdf_mimic_missing": "mimics '{target}', which is not a movable joint of this file; the joint moves on its own",
    "urdf_none_found": "no .urdf file in this folder or its urdf/ folder",
    "urdf_several": "several URDF files {names}; name the one to load",
}
register(URDF_TEMPLATES)


def _error(
    code: str, file: str | Path | None = None, line: int | None = None, element: str = "", **params: Any
) -> RobotFileError:
    """A RobotFileError for a URDF problem; element ("<joint name='j2'> <origin>") goes where a YAML key path would."""
    return RobotFileError(code, params, file=None if file is None else str(file), line=line, path=element)


# --- import: parsing --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class UrdfGeometry:
    """A <geometry>: box size (x, y, z); cylinder (radius, length) along z; sphere (radius,) [m]; or a mesh's filename
    as written (package://, file:// or relative) and its scale."""

    kind: Literal["box", "cylinder", "sphere", "mesh"]
    size: tuple[float, ...] = ()
    filename: str = ""
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)


@dataclass(frozen=True)
class UrdfElement:
    """A <visual> or <collision>: T (4, 4) its origin in the link frame [m], its geometry, the <material> colour
    (rgba 0..1; None for none, always None on a collision) and its line in the file."""

    T: Array
    geom: UrdfGeometry
    rgba: tuple[float, float, float, float] | None
    line: int | None


@dataclass(frozen=True)
class _ULink:
    name: str
    line: int | None
    visuals: tuple[UrdfElement, ...]
    collisions: tuple[UrdfElement, ...]
    inertial: tuple[float, Array, Array] | None = None  # mass [kg], com [m], inertia [kg·m²] (urdf_dynamics)


@dataclass(frozen=True)
class _UJoint:
    name: str
    type: str
    parent: str
    child: str
    origin: Array
    axis: Array
    lower: float | None
    upper: float | None
    velocity: float | None
    has_limit: bool
    mimic: tuple[str, float, float] | None
    line: int | None
    mimic_line: int | None = None
    drive: tuple[float, float, float] = (math.inf, 0.0, 0.0)  # tau_max, damping, friction (urdf_dynamics)


@dataclass(frozen=True)
class _UModel:
    name: str
    links: tuple[_ULink, ...]
    joints: tuple[_UJoint, ...]
    path: Path
    warnings: tuple[RobotFileError, ...] = ()
    expanded: bool = False  # read from a .xacro (_Parser.expanded)


class _Parser:
    """Reads the subset of URDF Pendant uses, naming element and line in every complaint."""

    def __init__(self, path: Path, xacro_args: dict[str, str]) -> None:
        self.path = path
        self.xacro_args = xacro_args  # the sidecar's, for a .xacro
        # a .xacro is read as the URDF it expands to; its elements' lines are the expansion's, so none is named
        self.expanded = path.suffix.lower() == XACRO_SUFFIX
        self.materials: dict[str, tuple[float, float, float, float]] = {}
        self.warnings: list[RobotFileError] = []

    def line(self, el: Any) -> int | None:
        """The element's line in the file (None in an expanded xacro: its lines are the expansion's)."""
        return None if self.expanded or el is None else getattr(el, "sourceline", None)

    def fail(self, el: Any, code: str, **params: Any) -> RobotFileError:
        return _error(code, self.path, self.line(el), _describe(el), **params)

    def floats(self, el: Any, attr: str, n: int, default: str | None = None) -> tuple[float, ...]:
        text = el.get(attr, default)
        if text is None:
            raise self.fail(el, "urdf_missing_attr", attr=attr)
        try:
            values = tuple(float(v) for v in text.replace(",", " ").split())
        except ValueError:
            raise self.fail(el, "urdf_numbers", attr=attr, text=text, count=n) from None
        if len(values) != n or not all(math.isfinite(v) for v in values):
            raise self.fail(el, "urdf_numbers", attr=attr, text=text, count=n)
        return values

    def opt_float(self, el: Any, attr: str) -> float | None:
        return None if el.get(attr) is None else self.floats(el, attr, 1)[0]

    def origin(self, parent: Any) -> Array:
        el = parent.find("origin")
        if el is None:
            return np.eye(4)
        xyz = self.floats(el, "xyz", 3, "0 0 0")
        rpy = self.floats(el, "rpy", 3, "0 0 0")
        return homogeneous(rpy_to_matrix(rpy), xyz)

    def name(self, el: Any) -> str:
        name = el.get("name")
        if not name:
            raise self.fail(el, "urdf_missing_attr", attr="name")
        return str(name)

    def color(self, el: Any) -> tuple[float, float, float, float] | None:
        mat = el.find("material")
        if mat is None:
            return None
        c = mat.find("color")
        if c is not None:
            r, g, b, a = self.floats(c, "rgba", 4)
            return (r, g, b, a)
        ref = mat.get("name")
        return self.materials.get(ref) if ref else None

    def geometry(self, owner: Any) -> UrdfGeometry:
        g = owner.find("geometry")
        if g is None or len(g) == 0:
            raise self.fail(owner, "urdf_geometry")
        shape = g[0]
        tag = shape.tag
        if tag == "box":
            return UrdfGeometry("box", self.floats(shape, "size", 3))
        if tag == "cylinder":
            return UrdfGeometry("cylinder", (self.floats(shape, "radius", 1)[0], self.floats(shape, "length", 1)[0]))
        if tag == "sphere":
            return UrdfGeometry("sphere", self.floats(shape, "radius", 1))
        if tag == "mesh":
            filename = shape.get("filename")
            if not filename:
                raise self.fail(shape, "urdf_missing_attr", attr="filename")
            sx, sy, sz = self.floats(shape, "scale", 3, "1 1 1")
            return UrdfGeometry("mesh", filename=str(filename), scale=(sx, sy, sz))
        raise self.fail(shape, "urdf_geometry")

    def link(self, el: Any) -> _ULink:
        name = self.name(el)
        visuals = tuple(
            UrdfElement(self.origin(v), self.geometry(v), self.color(v), self.line(v)) for v in el.findall("visual")
        )
        collisions = tuple(
            UrdfElement(self.origin(v), self.geometry(v), None, self.line(v)) for v in el.findall("collision")
        )
        return _ULink(name, self.line(el), visuals, collisions, read_inertial(self, el))

    def joint(self, el: Any) -> _UJoint:
        name = self.name(el)
        jtype = el.get("type")
        if jtype not in ("revolute", "continuous", "prismatic", "fixed"):
            # floating and planar joints are valid URDF but not 1-DOF: the chain model has no place for them.
            raise self.fail(el, "urdf_joint_type", type=jtype)
        ends = []
        for tag in ("parent", "child"):
            sub = el.find(tag)
            if sub is None or not sub.get("link"):
                raise self.fail(el, "urdf_missing_element", what=f"{tag} link=...")
            ends.append(str(sub.get("link")))
        axis_el = el.find("axis")
        axis = np.array(self.floats(axis_el, "xyz", 3, "1 0 0") if axis_el is not None else (1.0, 0.0, 0.0))
        if jtype != "fixed" and not np.linalg.norm(axis) > 1e-12:
            raise self.fail(axis_el, "urdf_zero_axis")
        lim = el.find("limit")
        lower = upper = velocity = None
        if lim is not None:
            lower, upper, velocity = (self.opt_float(lim, a) for a in ("lower", "upper", "velocity"))
            if jtype in ("revolute", "prismatic"):
                # URDF: lower and upper default to 0.
                lower, upper = lower or 0.0, upper or 0.0
                if lower > upper:
                    raise self.fail(lim, "qlim_order", low=lower, high=upper)
        elif jtype == "prismatic" and el.find("mimic") is None:
            raise self.fail(el, "urdf_prismatic_limit")
        mimic = None
        m = el.find("mimic")
        if m is not None:
            if not m.get("joint"):
                raise self.fail(m, "urdf_missing_attr", attr="joint")
            mult = self.opt_float(m, "multiplier")
            off = self.opt_float(m, "offset")
            mimic = (str(m.get("joint")), 1.0 if mult is None else mult, 0.0 if off is None else off)
        return _UJoint(
            name, jtype, ends[0], ends[1], self.origin(el), axis, lower, upper, velocity, lim is not None, mimic,
            self.line(el), self.line(m), read_joint_drive(self, el),
        )  # fmt: skip

    def parse(self) -> _UModel:
        from lxml import etree

        try:
            if self.expanded:
                xml = expand(self.path, self.xacro_args)
                root = etree.fromstring(xml, etree.XMLParser(remove_comments=True))
            else:
                root = etree.parse(str(self.path), etree.XMLParser(remove_comments=True)).getroot()
        except OSError as e:
            raise _error("file_unreadable", self.path, reason=str(e)) from None
        except etree.XMLSyntaxError as e:
            raise _error("urdf_xml", self.path, e.lineno, reason=e.msg) from None
        for el in root.iter():
            tag = el.tag if isinstance(el.tag, str) else ""
            if "xacro" in tag or any("xacro" in str(k) for k in el.attrib) or "${" in " ".join(el.attrib.values()):
                raise self.fail(el, "urdf_xacro", name=self.path.name)
        if root.tag != "robot":
            raise self.fail(root, "urdf_root", tag=root.tag)
        name = root.get("name")
        if not name:  # ROS tools and pinocchio load such files; so do we, under the file's name
            name = self.path.stem
            self.warnings.append(self.fail(root, "urdf_no_name", name=name))
        for mat in root.findall("material"):
            c = mat.find("color")
            if mat.get("name") and c is not None:
                r, g, b, a = self.floats(c, "rgba", 4)
                self.materials[str(mat.get("name"))] = (r, g, b, a)
        links = tuple(self.link(el) for el in root.findall("link"))
        joints = tuple(self.joint(el) for el in root.findall("joint"))
        return _UModel(str(name), links, joints, self.path, tuple(self.warnings), self.expanded)


def _tag(tag: str, name: str) -> str:
    return f"<{tag} name='{name}'>"


def _describe(el: Any) -> str:
    if el is None:
        return ""
    tag = el.tag if isinstance(el.tag, str) else "?"
    text = _tag(tag, el.get("name")) if el.get("name") else f"<{tag}>"
    parent = el.getparent()
    while parent is not None and parent.getparent() is not None and parent.get("name") is None:
        parent = parent.getparent()
    if parent is not None and parent.get("name") and parent.tag != "robot":
        text = f"{_tag(parent.tag, parent.get('name'))} {text}"
    return text


# --- import: the tree -------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Tree:
    """The URDF folded into the chain model: joints in Pendant order and, per link, the frame that carries it."""

    model: _UModel
    order: tuple[int, ...]  # URDF joint indices of the movable joints, in Pendant joint order
    parents: tuple[int, ...]  # Pendant parent index per movable joint
    origins: tuple[Array, ...]  # folded origin per movable joint
    link_frame: dict[str, tuple[int, Array]]  # link -> (Pendant joint index or -1, T_frame_link)
    depth: dict[str, int]  # link -> movable joints from the root
    hops: dict[str, int]  # link -> joints from the root, fixed ones too


def _build_tree(model: _UModel) -> _Tree:
    where = model.path
    link_line = {lk.name: lk.line for lk in model.links}
    if len(link_line) != len(model.links):
        dup = next(lk for i, lk in enumerate(model.links) if lk.name in {m.name for m in model.links[:i]})
        first_line = next(lk.line for lk in model.links if lk.name == dup.name)
        raise _error(
            "duplicate_name", where, dup.line, _tag("link", dup.name), name=dup.name, first=f"line {first_line}"
        )
    seen_joints: set[str] = set()
    child_of: dict[str, int] = {}
    for k, j in enumerate(model.joints):
        key = _tag("joint", j.name)
        if j.name in seen_joints:
            first_line = next(o.line for o in model.joints if o.name == j.name)
            raise _error("duplicate_name", where, j.line, key, name=j.name, first=f"line {first_line}")
        seen_joints.add(j.name)
        for role, ln in (("parent", j.parent), ("child", j.child)):
            if ln not in link_line:
                raise _error("urdf_unknown_link", where, j.line, key, role=role, link=ln)
        if j.child in child_of:
            other = model.joints[child_of[j.child]].name
            raise _error("urdf_two_parents", where, j.line, key, link=j.child, other=other)
        child_of[j.child] = k
    if not model.links:
        raise _error("urdf_xacro_macros" if model.expanded else "urdf_no_links", where, None, "<robot>")
    roots = [lk.name for lk in model.links if lk.name not in child_of]
    if len(roots) != 1:
        raise _error("urdf_many_roots" if roots else "urdf_no_root", where, None, "<robot>", roots=roots)

    link_frame: dict[str, tuple[int, Array]] = {roots[0]: (-1, np.eye(4))}
    depth = {roots[0]: 0}
    hops = {roots[0]: 0}
    order: list[int] = []
    parents: list[int] = []
    origins: list[Array] = []
    pending = list(range(len(model.joints)))
    # Stable topological order: the first joint in file order whose parent link is placed goes next, so a file
    # written root-first keeps its order (and yourdfpy's actuated-joint order).
    while pending:
        ready = next((k for k in pending if model.joints[k].parent in link_frame), None)
        if ready is None:
            j = model.joints[pending[0]]
            raise _error("urdf_disconnected", where, j.line, _tag("joint", j.name))
        k = ready
        pending.remove(k)
        j = model.joints[k]
        frame, T = link_frame[j.parent]
        hops[j.child] = hops[j.parent] + 1
        if j.type == "fixed":
            link_frame[j.child] = (frame, T @ j.origin)
            depth[j.child] = depth[j.parent]
        else:
            order.append(k)
            parents.append(frame)
            origins.append(T @ j.origin)
            link_frame[j.child] = (len(order) - 1, np.eye(4))
            depth[j.child] = depth[j.parent] + 1
    return _Tree(model, tuple(order), tuple(parents), tuple(origins), link_frame, depth, hops)


def _sidecar(path: Path) -> dict[str, Any]:
    """The keys of `<stem>.pendant.yaml` beside a URDF or xacro file ({} without one), checked: tip (a link name),
    xacro_args (a mapping of the xacro file's argument names to values, as `xacro FILE name:=value` takes them)."""
    side = path.with_suffix(SIDECAR_SUFFIX)
    if not side.is_file():
        return {}
    import yaml

    try:
        data = yaml.safe_load(side.read_text(encoding="utf-8")) or {}
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        raise _error("yaml_syntax", side, mark.line + 1 if mark else None, problem=str(e)) from None
    if not isinstance(data, dict):
        raise _error("wrong_type", side, expected="a mapping such as 'tip: tool0'", got=type(data).__name__)
    for key in data:
        if key not in SIDECAR_KEYS:
            raise _error("unknown_key", side, element=str(key), key=key, allowed=list(SIDECAR_KEYS))
    tip = data.get("tip")
    if tip is not None and not isinstance(tip, str):
        raise _error("wrong_type", side, element="tip", expected="a link name", got=type(tip).__name__)
    args = data.get("xacro_args", {})
    if not isinstance(args, dict) or not all(
        isinstance(k, str) and isinstance(v, (str, int, float, bool)) for k, v in args.items()
    ):
        raise _error(
            "wrong_type", side, element="xacro_args", expected="a mapping such as 'robot_model: ur5'", got=repr(args)
        )
    return {"tip": tip, "xacro_args": {k: str(v).lower() if isinstance(v, bool) else str(v) for k, v in args.items()}}


def _candidates(tree: _Tree) -> list[str]:
    parents = {j.parent for j in tree.model.joints}
    file_order = {lk.name: i for i, lk in enumerate(tree.model.links)}
    leaves = [lk.name for lk in tree.model.links if lk.name not in parents and tree.depth.get(lk.name, 0) > 0]
    # ties: the link farthest from its joint's frame first (Franka's panda_link8, 0.107 m out, before the
    # panda_link7_sc that only turns link 7's frame for self-collision), then the one more joints down the tree (UR's
    # ROS 2 tool0, after flange, before ft_frame, both at wrist 3's origin), then file order
    reach = {n: round(float(np.linalg.norm(tree.link_frame[n][1][:3, 3])), 9) for n in leaves}
    return sorted(leaves, key=lambda n: (-tree.depth[n], -reach[n], -tree.hops[n], file_order[n]))


def _read(path: str | Path) -> tuple[Path, _Tree, str | None]:
    """(path, its tree, the sidecar's tip or None): the sidecar read once, before the file (its xacro_args)."""
    p = Path(path)
    side = _sidecar(p)
    return p, _build_tree(_Parser(p, side.get("xacro_args", {})).parse()), side.get("tip")


def _default_tip(tree: _Tree) -> str:
    """The longest chain's last link; the root link when nothing moves (a fixture: the tool is the root frame)."""
    found = _candidates(tree)
    return found[0] if found else next(iter(tree.link_frame))


def tip_candidates(path: str | Path) -> list[str]:
    """Links that end a chain of movable joints, longest chain first, ties farthest from their joint's frame first,
    then the most joints (fixed ones too) from the root, then in file order: the default tip first, then the
    alternatives (any link name is accepted as a tip); empty when no joint moves."""
    return _candidates(_read(path)[1])


def default_tip(path: str | Path) -> str:
    """The tip link load_urdf uses without a `tip` argument: the sidecar's `tip`, else tip_candidates(path)[0] (the
    root link of a URDF without movable joints)."""
    _, tree, side_tip = _read(path)
    return side_tip or _default_tip(tree)


class UrdfRobot(NamedTuple):
    """What read_urdf makes of a file: the model, and the problems it was loaded despite (RobotFileError values with
    file, line and element: a <robot> without name, a mimic of a joint the file does not have)."""

    robot: Robot
    warnings: tuple[RobotFileError, ...]


def load_urdf(path: str | Path, tip: str | None = None) -> Robot:
    """A Robot from a URDF file (SI; Robot.units are m and deg for display); read_urdf(path, tip).robot."""
    return read_urdf(path, tip).robot


def read_urdf(path: str | Path, tip: str | None = None) -> UrdfRobot:
    """A Robot from a URDF file (SI; Robot.units are m and deg for display), with the file's warnings.

    tip: the link whose pose is the tool (readout, IK, workspace); default the `tip` key of `<stem>.pendant.yaml`
    beside the file, else tip_candidates(path)[0]. Robot.tool is the fixed transform from the tip joint's frame to that
    link. Joints keep their URDF names; q order is the file order of the non-mimic movable joints (root first). A URDF
    without movable joints gives a robot with no joints (its tool is the tip link's pose in the root frame).
    """
    p, tree, side_tip = _read(path)
    model = tree.model
    warnings = list(model.warnings)
    tip_name = tip or side_tip or _default_tip(tree)
    if tip_name not in tree.link_frame:
        raise _error("urdf_unknown_tip", p, element="tip", tip=tip_name, allowed=_candidates(tree))
    tip_frame, tool = tree.link_frame[tip_name]
    if tip_frame < 0 and tree.order:
        raise _error("urdf_tip_fixed", p, element="tip", tip=tip_name, allowed=_candidates(tree))

    ujoints = [model.joints[k] for k in tree.order]
    index = {j.name: i for i, j in enumerate(ujoints)}
    # A mimic of a joint this file does not move (a gripper's mimic copied from a bigger description) is a warning:
    # the joint gets its own coordinate, as ROS tools treat it.
    mimics: dict[int, tuple[str, float, float]] = {}
    for i, j in enumerate(ujoints):
        if j.mimic is None:
            continue
        if j.mimic[0] in index:
            mimics[i] = j.mimic
        else:
            key = _tag("joint", j.name) + " <mimic>"
            warnings.append(_error("urdf_mimic_missing", p, j.mimic_line or j.line, key, target=j.mimic[0]))
    active = [i for i in range(len(ujoints)) if i not in mimics]
    coord = {ji: c for c, ji in enumerate(active)}

    def master_of(i: int, hops: int = 0) -> tuple[int, float, float]:
        j = ujoints[i]
        target, mult, off = mimics[i]
        if hops > len(ujoints):
            raise _error("urdf_mimic_cycle", p, j.line, _tag("joint", j.name) + " <mimic>")
        t = index[target]
        if t not in mimics:
            return coord[t], mult, off
        # v_t = m_t · q + o_t, v = m · v_t + o  ->  v = (m · m_t) · q + (m · o_t + o)
        c, mt, ot = master_of(t, hops + 1)
        return c, mult * mt, mult * ot + off

    inertials = {lk.name: lk.inertial for lk in model.links if lk.inertial is not None}
    dyns = joint_dynamics(inertials, tree.link_frame, [j.drive for j in ujoints])
    joints: list[Joint] = []
    for i, j in enumerate(ujoints):
        prismatic = j.type == "prismatic"
        mimic = Mimic(*master_of(i)) if i in mimics else None
        if j.type == "continuous" or (not prismatic and not j.has_limit):
            # Continuous joints show ±180° on the sliders (and may wrap); a revolute joint without <limit> gets the
            # toolbox default ±180°.
            qlim = (-math.pi, math.pi)
        elif not j.has_limit:
            # a prismatic mimic without <limit> follows its master; one whose master is missing needs a range
            qlim = (-math.inf, math.inf) if mimic is not None else (-DEFAULT_PRISMATIC_TRAVEL, DEFAULT_PRISMATIC_TRAVEL)
        else:
            assert j.lower is not None and j.upper is not None
            qlim = (j.lower, j.upper)
        vel = j.velocity if j.velocity and j.velocity > 0 else None
        joints.append(
            Joint(
                name=j.name,
                kind="prismatic" if prismatic else "revolute",
                origin=tree.origins[i],
                axis=j.axis,
                qlim=np.array(qlim),
                parent=tree.parents[i],
                mimic=mimic,
                qd_max=vel or (DEFAULT_QD_PRISMATIC if prismatic else DEFAULT_QD_REVOLUTE),
                continuous=j.type == "continuous",
                dyn=dyns[i],
            )
        )
    lim = np.array([joints[i].qlim for i in active]).reshape(-1, 2)
    home = np.clip(np.zeros(len(active)), lim[:, 0], lim[:, 1])
    robot = Robot(
        name=model.name,
        joints=tuple(joints),
        tool=tool,
        tip=tip_frame,
        home=home,
        units=Units(length="m", angle="deg"),
        source=str(p),
    )
    return UrdfRobot(robot, tuple(warnings))


# --- import: links, for drawing and collision ------------------------------------------------------------------
class LinkElements(NamedTuple):
    """One URDF link where the chain model puts it: its pose is fk_frames(robot, q)[frame] @ T_frame_link.

    frame indexes fk_frames' output (0 = base, i + 1 = joint i's frame), whatever tip is chosen; visuals and
    collisions are the link's <visual> and <collision> elements as parsed (origin in the link frame, geometry, line).
    """

    name: str
    line: int | None
    frame: int
    T_frame_link: Array
    visuals: tuple[UrdfElement, ...]
    collisions: tuple[UrdfElement, ...]


def link_elements(path: str | Path) -> list[LinkElements]:
    """Every link of the URDF at path, in file order, with the frame that carries it and its visual and collision
    elements (meshes are named, not read: see app.robotfile.urdf_visuals)."""
    _, tree, _ = _read(path)
    out = []
    for lk in tree.model.links:
        frame, T = tree.link_frame[lk.name]
        out.append(LinkElements(lk.name, lk.line, frame + 1, T, lk.visuals, lk.collisions))
    return out


def find_urdf(directory: str | Path) -> Path:
    """The URDF in a robot directory (a `urdf/` folder is searched first); RobotFileError if none or several."""
    d = Path(directory)
    for folder in (d / "urdf", d):
        found = sorted(folder.glob("*.urdf")) if folder.is_dir() else []
        if len(found) == 1:
            return found[0]
        if len(found) > 1:
            raise _error("urdf_several", folder, names=[f.name for f in found])
    raise _error("urdf_none_found", d)
