"""URDF export and import, checked against yourdfpy's own forward kinematics (an independent implementation).

Export: robot -> URDF text -> yourdfpy -> get_transform(link, "world") equals fk_frames / fk to 1e-9 at random q.
Import: small URDFs written here -> load_urdf -> fk equals yourdfpy's get_transform at random q.
"""

from __future__ import annotations

import dataclasses
import io
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from app.kinematics import fk, fk_frames
from app.kinematics.chain import DHRow, DHTable, Joint, Mimic, Robot
from app.kinematics.dh import dh_rows, robot_from_dh
from app.kinematics.transforms import homogeneous, rpy_to_matrix, transl, trotx, troty, trotz
from app.robotfile.errors import RobotFileError
from app.robotfile.urdf import load_urdf, tip_candidates
from app.robotfile.urdf_export import export_urdf, robot_to_urdf, validate_urdf
from app.robotfile.urdf_visuals import Primitive, urdf_visuals

yourdfpy = pytest.importorskip("yourdfpy")

TOL = 1e-9
ROBOTS_DIR = Path(__file__).resolve().parents[2] / "robots"
deg = math.pi / 180.0


# --- helpers ----------------------------------------------------------------------------------------------------
def _load_text(text: str) -> Any:
    return yourdfpy.URDF.load(io.BytesIO(text.encode()), load_meshes=False)


def _random_q(robot: Robot, rng: np.random.Generator, count: int = 8) -> np.ndarray:
    lim = np.where(np.isfinite(robot.qlim), robot.qlim, np.array([-math.pi, math.pi]))
    return rng.uniform(lim[:, 0], lim[:, 1], size=(count, robot.n))


def _set(model: Any, robot: Robot, q: np.ndarray) -> None:
    """Drive yourdfpy with Pendant q, matched by joint name (URDF value = Pendant q after offset folding)."""
    model.update_cfg(dict(zip(robot.joint_names, q, strict=True)))


def _with_qlim(table: DHTable, index: int, qlim: tuple[float, float]) -> DHTable:
    rows = list(table.rows)
    rows[index] = dataclasses.replace(rows[index], qlim=qlim)
    return dataclasses.replace(table, rows=tuple(rows))


def _scara() -> Robot:
    """DESIGN.md §2 SCARA (standard DH, mm -> m): J2 offset 90°, J4 prismatic [0, 180] mm, base z 305, tool z 100."""
    t = dh_rows(
        "standard",
        [0, 0, 0, 0],
        [0, 0.086, -0.092, 0],
        [0.4, 0.25, 0, 0],
        [0, 0, math.pi, 0],
        kinds=["revolute", "revolute", "revolute", "prismatic"],
        offsets=[0, 90 * deg, 0, 0],
    )
    return robot_from_dh(_with_qlim(t, 3, (0.0, 0.18)), name="scara", base=transl(0, 0, 0.305), tool=transl(0, 0, 0.1))


def _fanuc() -> Robot:
    """DESIGN.md §2 FANUC 6-axis (modified DH, mm -> m), J2 offset −90°, tool z 100."""
    t = dh_rows(
        "modified",
        [0] * 6,
        [0.67, 0, 0, 1.28, 0, 0.215],
        [0, 0.312, 1.075, 0.225, 0, 0],
        [a * deg for a in (0, -90, 0, -90, 90, -90)],
        offsets=[0, -90 * deg, 0, 0, 0, 0],
    )
    return robot_from_dh(t, name="fanuc", tool=transl(0, 0, 0.1))


def _cartesian() -> Robot:
    """DESIGN.md §2 Cartesian 4-axis (modified DH): three prismatic joints with constant θ, then a revolute U."""
    rows = (
        DHRow(90 * deg, 0, 0, -90 * deg, "prismatic", qlim=(0, 0.5), name="X"),
        DHRow(90 * deg, 0, 0, 90 * deg, "prismatic", qlim=(0, 0.4), name="Y"),
        DHRow(-90 * deg, 0, 0, -90 * deg, "prismatic", qlim=(0, 0.3), name="Z"),
        DHRow(0, 0, 0.3, 0, "revolute", qlim=(-100 * deg, 100 * deg), name="U"),
    )
    return robot_from_dh(DHTable("modified", rows), name="cartesian")


def _walker_leg() -> Robot:
    """DESIGN.md §2 walking-robot leg 1 (standard DH, m) with its base and tool."""
    t = dh_rows("standard", [0, 0, 0], [0, 0, 0], [0, 0.15, -0.25], [90 * deg, 0, 0], offsets=[90 * deg, 0, -90 * deg])
    return robot_from_dh(
        t,
        name="walker leg",
        base=transl(0, 0, -0.05) @ trotz(90 * deg),
        tool=troty(90 * deg) @ trotx(-90 * deg) @ trotz(-90 * deg),
    )


def _prismatic_offsets() -> Robot:
    """Standard DH with prismatic offsets, a tilted base and a tool with rotation (arbitrary numbers)."""
    rows = (
        DHRow(0.3, 0, 0.1, 0.5, "prismatic", offset=0.05, qlim=(-0.1, 0.2), name="p1"),
        DHRow(0, 0.2, 0.3, -1.1, "revolute", offset=0.7, qlim=(-2.0, 2.5), name="r2"),
        DHRow(-0.4, 0, 0, 0.3, "prismatic", offset=-0.02, qlim=(0.0, 0.3), name="p3"),
    )
    base = homogeneous(rpy_to_matrix([0.1, -0.2, 0.3]), [0.5, -0.2, 0.1])
    tool = homogeneous(rpy_to_matrix([0.4, 0.5, -0.6]), [0.01, 0.02, 0.03])
    return robot_from_dh(DHTable("standard", rows), name="mixed", base=base, tool=tool)


def _tree_with_mimic() -> Robot:
    """A hand-built tree: a revolute trunk, two branches, a mimic finger (not DH) and an arbitrary axis."""
    a = np.array
    joints = (
        Joint("trunk", "revolute", origin=transl(0, 0, 0.2), offset=0.3),
        Joint(
            "left", "revolute", transl(0.1, 0.1, 0.1) @ trotx(0.4), axis=a([0.3, -0.5, 0.8]), parent=0, qlim=a([-1, 1])
        ),
        Joint(
            "right",
            "prismatic",
            transl(0.1, -0.1, 0.1),
            post=trotz(0.2),
            axis=a([1.0, 0, 0]),
            parent=0,
            qlim=a([0, 0.2]),
            offset=0.01,
        ),
        Joint("finger", "prismatic", transl(0.05, 0, 0), axis=a([0, 1.0, 0]), parent=2, mimic=Mimic(2, -0.5, 0.01)),
    )
    return Robot(name="tree", joints=joints, tip=1, tool=transl(0, 0, 0.05), base=trotz(0.5) @ transl(1, 2, 0))


EXPORT_ROBOTS = {
    "scara": _scara,
    "fanuc": _fanuc,
    "cartesian": _cartesian,
    "walker_leg": _walker_leg,
    "prismatic_offsets": _prismatic_offsets,
    "tree_with_mimic": _tree_with_mimic,
}


def _assert_export_matches(robot: Robot, seed: int = 0) -> None:
    text = robot_to_urdf(robot)
    validate_urdf(text)
    model = _load_text(text)
    assert model.base_link == "world"
    rng = np.random.default_rng(seed)
    for q in _random_q(robot, rng):
        _set(model, robot, q)
        frames = fk_frames(robot, q)
        np.testing.assert_allclose(model.get_transform("tool", "world"), fk(robot, q), atol=TOL, rtol=0)
        np.testing.assert_allclose(model.get_transform("base_link", "world"), frames[0], atol=TOL, rtol=0)
        for i in range(len(robot.joints)):
            # link<i> is exactly Pendant frame i
            np.testing.assert_allclose(model.get_transform(f"link{i + 1}", "world"), frames[i + 1], atol=TOL, rtol=0)


# --- export -----------------------------------------------------------------------------------------------------
@pytest.mark.parametrize("name", sorted(EXPORT_ROBOTS))
def test_export_round_trip_matches_fk(name: str) -> None:
    _assert_export_matches(EXPORT_ROBOTS[name]())


@pytest.mark.parametrize("name", ["scara", "fanuc", "walker_leg"])
def test_export_standard_and_modified_forms_agree(name: str) -> None:
    from app.kinematics.dh import to_modified, to_standard

    robot = EXPORT_ROBOTS[name]()
    for converted in (to_standard(robot), to_modified(robot)):
        _assert_export_matches(converted, seed=1)


def test_export_offsets_fold_into_origin_so_urdf_value_is_q() -> None:
    robot = _scara()
    model = _load_text(robot_to_urdf(robot))
    # At URDF joint values 0 the pose is Pendant q = 0 (J2's 90° offset lives in the joint origin).
    model.update_cfg(np.zeros(robot.n))
    np.testing.assert_allclose(model.get_transform("tool", "world"), fk(robot, np.zeros(robot.n)), atol=TOL, rtol=0)
    j2 = model.joint_map["q2"]
    assert j2.type == "revolute" and j2.limit.lower == -math.pi and j2.limit.upper == math.pi
    j4 = model.joint_map["q4"]
    assert j4.type == "prismatic" and (j4.limit.lower, j4.limit.upper) == (0.0, 0.18)
    assert j4.limit.velocity == pytest.approx(robot.joints[3].qd_max)


def test_export_continuous_and_mimic_elements() -> None:
    rows = (DHRow(0, 0.1, 0.2, 0, continuous=True, name="spin"), DHRow(0, 0, 0.1, 0, name="elbow"))
    robot = robot_from_dh(DHTable("standard", rows), name="c")
    model = _load_text(robot_to_urdf(robot))
    assert model.joint_map["spin"].type == "continuous"
    text = robot_to_urdf(_tree_with_mimic())
    assert '<mimic joint="right" multiplier="-0.5" offset="0.01"/>' in text
    assert _load_text(text).joint_map["finger"].mimic.joint == "right"


def test_export_without_geometry_and_primitives_scale_with_robot() -> None:
    robot = _fanuc()
    bare = _load_text(robot_to_urdf(robot, geometry=False))
    assert all(not lk.visuals and not lk.collisions for lk in bare.robot.links)
    model = _load_text(robot_to_urdf(robot))
    radii = [v.geometry.cylinder.radius for lk in model.robot.links for v in lk.visuals if v.geometry.cylinder]
    assert radii and all(0.01 < r < 0.5 for r in radii)  # a ~2.5 m arm: centimetres, not millimetres or metres
    kinds = {type(v.geometry.box).__name__ for lk in model.robot.links for v in lk.visuals if v.geometry.box}
    assert not kinds  # an all-revolute arm has no boxes
    assert any(v.geometry.box for lk in _load_text(robot_to_urdf(_cartesian())).robot.links for v in lk.visuals)


def test_export_urdf_writes_atomically(tmp_path: Path) -> None:
    out = export_urdf(_scara(), tmp_path / "scara.urdf")
    assert out.read_text().startswith("<?xml")
    assert [p.name for p in tmp_path.iterdir()] == ["scara.urdf"]  # no temporary file left behind
    validate_urdf(out.read_text())
    drawn = urdf_visuals(out)  # the exported primitives read back for the viewer
    assert drawn.items and all(isinstance(v.geometry, Primitive) for v in drawn.items) and not drawn.warnings


def test_export_rejects_unbounded_prismatic() -> None:
    rows = (DHRow(0, 0, 0, 0, "prismatic", qlim=(0.0, math.inf), name="z"),)
    with pytest.raises(ValueError, match="prismatic joint needs finite limits"):
        robot_to_urdf(robot_from_dh(DHTable("standard", rows), name="bad"))


# --- import -----------------------------------------------------------------------------------------------------
def _write(tmp_path: Path, body: str, name: str = "arm.urdf", robot: str = "arm") -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(f'<?xml version="1.0"?>\n<robot name="{robot}">\n{body}\n</robot>\n')
    return path


def _links(*names: str) -> str:
    return "\n".join(f'<link name="{n}"/>' for n in names)


def _joint(name: str, kind: str, parent: str, child: str, xyz: str = "0 0 0", rpy: str = "0 0 0", axis: str = "0 0 1",
           limit: str = '<limit lower="-2" upper="2" effort="1" velocity="1.5"/>', extra: str = "") -> str:  # fmt: skip
    return (
        f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz}" rpy="{rpy}"/><axis xyz="{axis}"/>{limit}{extra}</joint>'
    )


def _assert_import_matches(path: Path, robot: Robot, tip_link: str, seed: int = 0) -> None:
    model = yourdfpy.URDF.load(str(path), load_meshes=False)
    rng = np.random.default_rng(seed)
    for q in _random_q(robot, rng):
        _set(model, robot, q)
        np.testing.assert_allclose(fk(robot, q), model.get_transform(tip_link, model.base_link), atol=TOL, rtol=0)


SERIAL = "\n".join(
    [
        _links("base", "l1", "l2", "flange", "l3", "tool0"),
        _joint("j1", "revolute", "base", "l1", "0 0 0.3", "0 0 0.2"),
        _joint("j2", "revolute", "l1", "l2", "0.1 0 0.2", "1.5707963267948966 0 0", axis="0 1 0"),
        _joint("f", "fixed", "l2", "flange", "0.4 0.02 0", "0.1 0.2 0.3", limit=""),
        _joint("j3", "revolute", "flange", "l3", "0 0 0.05", "0 -0.3 0", axis="0.2 -0.7 0.4"),
        _joint("t", "fixed", "l3", "tool0", "0 0 0.12", "0 3.14159 0", limit=""),
    ]
)


def test_import_serial_with_fixed_joints_and_arbitrary_axis(tmp_path: Path) -> None:
    path = _write(tmp_path, SERIAL)
    robot = load_urdf(path)
    assert robot.joint_names == ("j1", "j2", "j3") and robot.n == 3
    assert robot.units.length == "m" and robot.units.angle == "deg"
    np.testing.assert_allclose(robot.qlim, [[-2, 2]] * 3)
    np.testing.assert_allclose(robot.qd_max, [1.5] * 3)
    np.testing.assert_allclose(robot.joints[2].axis, np.array([0.2, -0.7, 0.4]) / np.linalg.norm([0.2, -0.7, 0.4]))
    assert tip_candidates(path) == ["tool0"]
    _assert_import_matches(path, robot, "tool0")


def test_import_export_import_round_trip(tmp_path: Path) -> None:
    robot = load_urdf(_write(tmp_path, SERIAL))
    _assert_export_matches(robot)
    again = load_urdf(export_urdf(robot, tmp_path / "again.urdf"), tip="tool")
    rng = np.random.default_rng(3)
    for q in _random_q(robot, rng):
        np.testing.assert_allclose(fk(again, q), fk(robot, q), atol=TOL, rtol=0)


TREE = "\n".join(
    [
        _links("root", "torso", "la1", "la2", "ra1", "ra2", "ra3", "head", "cam"),
        _joint("waist", "revolute", "root", "torso", "0 0 0.5"),
        _joint("neck", "fixed", "torso", "head", "0 0 0.4", limit=""),
        _joint("l1", "revolute", "torso", "la1", "0 0.2 0.3", "1 0 0", axis="0 1 0"),
        _joint("r1", "revolute", "torso", "ra1", "0 -0.2 0.3", "-1 0 0", axis="0 1 0"),
        _joint("l2", "revolute", "la1", "la2", "0 0 0.3", axis="1 0 0"),
        _joint("r2", "revolute", "ra1", "ra2", "0 0 0.3", axis="1 0 0"),
        _joint("cam_tilt", "revolute", "head", "cam", "0.05 0 0.1", axis="0 1 0"),
        _joint("r3", "revolute", "ra2", "ra3", "0 0 0.2", axis="0 0 1"),
    ]
)


def test_import_tree_every_joint_and_longest_chain_tip(tmp_path: Path) -> None:
    path = _write(tmp_path, TREE)
    robot = load_urdf(path)
    assert robot.joint_names == ("waist", "l1", "r1", "l2", "r2", "cam_tilt", "r3")
    names = [j.name for j in robot.joints]
    parents = {j.name: (names[j.parent] if j.parent >= 0 else None) for j in robot.joints}
    assert parents == {"waist": None, "l1": "waist", "r1": "waist", "l2": "l1", "r2": "r1", "cam_tilt": "waist",
                       "r3": "r2"}  # fmt: skip
    # ra3 ends the longest chain (4 movable joints); la2 (3) and cam (2) are the alternatives, longest first.
    assert tip_candidates(path) == ["ra3", "la2", "cam"]
    _assert_import_matches(path, robot, "ra3")
    left = load_urdf(path, tip="la2")
    _assert_import_matches(path, left, "la2", seed=1)
    head = load_urdf(path, tip="head")  # any moved link works, not only a candidate
    assert head.tip_path == (0,)
    _assert_import_matches(path, head, "head", seed=2)


def test_import_tree_frames_and_tie_broken_by_file_order(tmp_path: Path) -> None:
    body = "\n".join(
        [
            _links("b", "x", "y"),
            _joint("jy", "revolute", "b", "y", "0 -1 0"),
            _joint("jx", "revolute", "b", "x", "0 1 0"),
        ]
    )
    path = _write(tmp_path, body)
    assert tip_candidates(path) == ["x", "y"]  # equal chains: the link that comes first in the file wins
    robot = load_urdf(path)
    assert robot.joints[robot.tip].name == "jx"


def test_import_tie_broken_by_the_link_farthest_from_its_joint(tmp_path: Path) -> None:
    # Franka's descriptions (franka_ros panda.urdf.xacro, fr3) give link 7 two fixed children: panda_link7_sc, which
    # only turns its frame (rpy 0 0 pi/4: a self-collision capsule), written first, and the flange panda_link8,
    # 0.107 m out along z. The flange is the tool a user means.
    body = "\n".join(
        [
            _links("b", "l7", "l7_sc", "l8"),
            _joint("j7", "revolute", "b", "l7", "0 0 0.3"),
            _joint("j7_sc", "fixed", "l7", "l7_sc", rpy="0 0 0.7853981633974483"),
            _joint("j8", "fixed", "l7", "l8", "0 0 0.107"),
        ]
    )
    path = _write(tmp_path, body)
    assert tip_candidates(path) == ["l8", "l7_sc"]
    robot = load_urdf(path)
    np.testing.assert_allclose(robot.tool[:3, 3], [0, 0, 0.107], atol=1e-15)
    _assert_import_matches(path, robot, "l8")
    # Universal Robots' ROS 2 ur_macro.xacro: wrist_3_link's children ft_frame (turned by pi about x) and flange
    # (turned), whose child is tool0 (turned back): all at wrist 3's origin. tool0, two joints down, is the tool.
    ur = "\n".join(
        [
            _links("b", "w3", "ft_frame", "flange", "tool0"),
            _joint("j6", "revolute", "b", "w3", "0 0 0.1"),
            _joint("ft", "fixed", "w3", "ft_frame", rpy="3.141592653589793 0 0"),
            _joint("fl", "fixed", "w3", "flange", rpy="0 -1.5707963267948966 -1.5707963267948966"),
            _joint("t0", "fixed", "flange", "tool0", rpy="1.5707963267948966 0 1.5707963267948966"),
        ]
    )
    assert tip_candidates(_write(tmp_path, ur, name="ur.urdf")) == ["tool0", "ft_frame"]


def test_import_sidecar_chooses_tip(tmp_path: Path) -> None:
    path = _write(tmp_path, TREE)
    (tmp_path / "arm.pendant.yaml").write_text("tip: la2\n")
    robot = load_urdf(path)
    assert robot.joints[robot.tip].name == "l2"
    assert load_urdf(path, tip="cam").joints[load_urdf(path, tip="cam").tip].name == "cam_tilt"  # argument wins
    (tmp_path / "arm.pendant.yaml").write_text("tipp: la2\n")
    with pytest.raises(RobotFileError, match="unknown key 'tipp'") as err:
        load_urdf(path)
    assert err.value.file is not None and err.value.file.endswith("arm.pendant.yaml")


def test_import_unknown_or_unmoved_tip(tmp_path: Path) -> None:
    path = _write(tmp_path, TREE)
    with pytest.raises(RobotFileError, match="tip link 'hand' is not a link") as err:
        load_urdf(path, tip="hand")
    assert err.value.code == "urdf_unknown_tip" and "ra3" in str(err.value)
    with pytest.raises(RobotFileError, match="not moved by any joint"):
        load_urdf(path, tip="root")


def test_import_prismatic_and_continuous(tmp_path: Path) -> None:
    body = "\n".join(
        [
            _links("base", "slider", "wheel", "tip"),
            _joint(
                "slide",
                "prismatic",
                "base",
                "slider",
                "0.1 0 0",
                "0 0.5 0",
                axis="0 0.6 0.8",
                limit='<limit lower="-0.1" upper="0.4" effort="10" velocity="0.2"/>',
            ),
            _joint(
                "spin",
                "continuous",
                "slider",
                "wheel",
                "0 0 0.1",
                axis="1 0 0",
                limit='<limit effort="1" velocity="3"/>',
            ),
            _joint("t", "fixed", "wheel", "tip", "0 0.3 0", limit=""),
        ]
    )
    path = _write(tmp_path, body)
    robot = load_urdf(path)
    slide, spin = robot.joints
    assert slide.kind == "prismatic" and tuple(slide.qlim) == (-0.1, 0.4) and slide.qd_max == 0.2
    assert spin.kind == "revolute" and spin.continuous and tuple(spin.qlim) == (-math.pi, math.pi)
    assert list(robot.is_revolute) == [False, True]
    _assert_import_matches(path, robot, "tip")


def test_import_mimic_follows_master(tmp_path: Path) -> None:
    body = "\n".join(
        [
            _links("base", "hand", "left", "right", "knuckle"),
            _joint("wrist", "revolute", "base", "hand", "0 0 0.1"),
            _joint(
                "right_finger",
                "prismatic",
                "hand",
                "right",
                "0 -0.02 0.05",
                axis="0 -1 0",
                limit='<limit lower="0" upper="0.04" effort="1" velocity="1"/>',
                extra='<mimic joint="left_finger" multiplier="1.5" offset="0.002"/>',
            ),
            _joint(
                "left_finger",
                "prismatic",
                "hand",
                "left",
                "0 0.02 0.05",
                axis="0 1 0",
                limit='<limit lower="0" upper="0.04" effort="1" velocity="1"/>',
            ),
            _joint(
                "knuckle_joint",
                "revolute",
                "left",
                "knuckle",
                "0 0 0.03",
                axis="1 0 0",
                extra='<mimic joint="wrist" multiplier="-2"/>',
            ),
        ]
    )
    path = _write(tmp_path, body)
    robot = load_urdf(path, tip="right")
    assert robot.joint_names == ("wrist", "left_finger")  # mimic joints own no coordinate
    right = next(j for j in robot.joints if j.name == "right_finger")
    assert right.mimic == Mimic(joint=1, multiplier=1.5, offset=0.002)
    knuckle = next(j for j in robot.joints if j.name == "knuckle_joint")
    assert knuckle.mimic == Mimic(joint=0, multiplier=-2.0, offset=0.0)
    _assert_import_matches(path, robot, "right")
    _assert_import_matches(path, load_urdf(path, tip="knuckle"), "knuckle", seed=1)


# --- malformed files --------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("body", "element", "message"),
    [
        (
            _links("a", "b") + '\n<joint name="j1" type="revolute"><parent link="a"/></joint>',
            "<joint name='j1'>",
            "missing <child link=...>",
        ),
        (
            _links("a", "b") + "\n" + _joint("j1", "revolute", "a", "b", xyz="0 0"),
            "<joint name='j1'> <origin>",
            'xyz="0 0": expected 3 finite number(s)',
        ),
        (_links("a", "b") + "\n" + _joint("j1", "ball", "a", "b"), "<joint name='j1'>", "type 'ball' is not supported"),
        (_links("a", "b") + "\n" + _joint("j1", "revolute", "a", "c"), "<joint name='j1'>", "child link 'c' is not"),
        (_links("a", "b") + "\n" + _joint("j1", "prismatic", "a", "b", limit=""), "<joint name='j1'>", "needs <limit"),
        (
            _links("a", "b") + "\n" + _joint("j1", "revolute", "a", "b", limit='<limit lower="1" upper="0"/>'),
            "<joint name='j1'> <limit>",
            "lower limit 1.0 is above the upper limit 0.0",
        ),
        (_links("a", "b", "a"), "<link name='a'>", "name 'a' is used twice"),
        (_links("a", "b", "c") + "\n" + _joint("j1", "revolute", "a", "b"), "<robot>", "several root links"),
        (
            '<link name="a"><visual><geometry><cone/></geometry></visual></link>',
            "<link name='a'> <cone>",
            "expected one geometry",
        ),
    ],
)
def test_malformed_urdf_names_the_element(tmp_path: Path, body: str, element: str, message: str) -> None:
    path = _write(tmp_path, body)
    with pytest.raises(RobotFileError) as err:
        load_urdf(path)
    text = str(err.value)
    assert element in text and message in text, text
    assert err.value.file == str(path)


def test_malformed_urdf_reports_the_line(tmp_path: Path) -> None:
    path = _write(tmp_path, _links("a", "b") + "\n\n" + _joint("j1", "revolute", "a", "b", axis="0 0 0"))
    with pytest.raises(RobotFileError, match="axis must be a non-zero vector") as err:
        load_urdf(path)
    assert err.value.line == 6  # line 1 <?xml>, 2 <robot>, 3-4 the links, 5 blank, 6 the joint (and its <axis>)
    assert str(err.value).startswith(f"{path}:6: <joint name='j1'> <axis>")


def test_not_xml_and_xacro(tmp_path: Path) -> None:
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="x">\n<link name="a">\n</robot>\n')
    with pytest.raises(RobotFileError, match="not well-formed XML") as err:
        load_urdf(bad)
    assert err.value.line == 3
    xacro = tmp_path / "x.urdf"
    xacro.write_text(
        '<robot name="x" xmlns:xacro="http://www.ros.org/wiki/xacro"><xacro:include filename="a"/></robot>'
    )
    with pytest.raises(RobotFileError, match="xacro file"):
        load_urdf(xacro)


# --- every robot file in robots/ ----------------------------------------------------------------------------------
def _robot_files() -> list[Path]:
    if not ROBOTS_DIR.is_dir():
        return []
    return sorted(p for p in ROBOTS_DIR.glob("*.yaml") if not p.name.endswith(".program.yaml"))  # not robots


def _robots_in(path: Path) -> list[Robot]:
    """The robot(s) a YAML file holds: a robot file gives one, a scene file each of its robots."""
    loader = pytest.importorskip("app.robotfile.loader")
    try:
        return [loader.load_robot(path)]
    except RobotFileError as e:
        if e.code != "scene_not_robot":
            raise
    scene_mod = pytest.importorskip("app.robotfile.scene")
    scene = scene_mod.load_scene(path)
    return [placed.robot for placed in scene.robots]


@pytest.mark.parametrize("path", _robot_files(), ids=lambda p: p.name)
def test_every_robot_file_round_trips(path: Path) -> None:
    robots = _robots_in(path)
    assert robots, f"{path.name} holds no robot"
    for robot in robots:
        _assert_export_matches(robot, seed=7)


@pytest.mark.parametrize("path", _robot_files()[:3], ids=lambda p: p.name)
def test_robot_file_export_reimports_through_load_robot(path: Path, tmp_path: Path) -> None:
    """robots/*.yaml -> URDF -> app's load_robot (the .urdf branch) gives the same tool pose."""
    loader = pytest.importorskip("app.robotfile.loader")
    for k, robot in enumerate(_robots_in(path)):
        out = export_urdf(robot, tmp_path / f"r{k}.urdf")
        (tmp_path / f"r{k}.pendant.yaml").write_text("tip: tool\n")
        again = loader.load_robot(out)
        rng = np.random.default_rng(11)
        for q in _random_q(robot, rng):
            np.testing.assert_allclose(fk(again, q), fk(robot, q), atol=TOL, rtol=0)
