"""robot_to_yaml round trips every robot in robots/, writes tidy numbers, and atomic_write_text is atomic."""

from __future__ import annotations

import math
import os
import stat
from pathlib import Path

import numpy as np
import pytest

from app import fk, load_robot
from app.kinematics.chain import Robot, Units
from app.robotfile import atomic_write_text, robot_from_yaml, robot_to_yaml
from app.robotfile.writer import format_number, format_text

ROBOTS = Path(__file__).parents[2] / "robots"
ROBOT_FILES = [
    p for p in sorted(ROBOTS.glob("*.yaml")) if "robots:" not in p.read_text() and not p.name.endswith(".program.yaml")
]
DEG = math.pi / 180


def assert_same_robot(a: Robot, b: Robot, seed: int = 0) -> None:
    assert a.name == b.name and a.n == b.n
    assert a.joint_names == b.joint_names
    assert a.description == b.description
    assert a.dh is not None and b.dh is not None and a.dh.convention == b.dh.convention
    assert [r.kind for r in a.dh.rows] == [r.kind for r in b.dh.rows]
    assert [r.continuous for r in a.dh.rows] == [r.continuous for r in b.dh.rows]
    np.testing.assert_allclose(a.qlim, b.qlim, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(a.qd_max, b.qd_max, rtol=1e-12)
    np.testing.assert_allclose(a.home, b.home, rtol=1e-12, atol=1e-15)
    assert [k for k, _ in a.poses] == [k for k, _ in b.poses]
    for (_, qa), (_, qb) in zip(a.poses, b.poses, strict=True):
        np.testing.assert_allclose(qa, qb, rtol=1e-12, atol=1e-15)
    if a.ik_mask is None:
        assert b.ik_mask is None
    else:
        np.testing.assert_array_equal(a.ik_mask, b.ik_mask)
    assert a.v_max == pytest.approx(b.v_max, rel=1e-12) and a.w_max == pytest.approx(b.w_max, rel=1e-12)
    assert a.color == b.color
    lo = np.where(np.isfinite(a.qlim[:, 0]), a.qlim[:, 0], -math.pi)
    hi = np.where(np.isfinite(a.qlim[:, 1]), a.qlim[:, 1], math.pi)
    q = np.random.default_rng(seed).uniform(lo, hi, (200, a.n))
    np.testing.assert_allclose(fk(a, q), fk(b, q), rtol=0, atol=1e-12)


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.name)
def test_round_trip(path: Path) -> None:
    r = load_robot(path)
    text = robot_to_yaml(r)
    r2 = robot_from_yaml(text, file="written.yaml")
    assert_same_robot(r, r2)
    assert r2.units == r.units
    assert robot_to_yaml(r2) == text  # writing is stable


@pytest.mark.parametrize("path", ROBOT_FILES, ids=lambda p: p.name)
@pytest.mark.parametrize("units", [Units("mm", "deg"), Units("m", "rad"), Units("cm", "deg")], ids=str)
def test_round_trip_in_other_units(path: Path, units: Units) -> None:
    r = load_robot(path)
    r2 = robot_from_yaml(robot_to_yaml(r, units))
    assert r2.units == units
    assert_same_robot(r, r2)


def test_scara_text_reads_like_the_issue() -> None:
    text = robot_to_yaml(load_robot(ROBOTS / "scara.yaml"))
    assert "units: {length: mm, angle: deg}" in text
    assert "base: {xyz: [0, 0, 305]}" in text
    assert "tool: {xyz: [0, 0, 100]}" in text
    assert "  - {name: J2, type: revolute, d: 86, a: 250, alpha: 0, offset: 90, qlim: [-180, 180]}" in text
    assert "  - {name: J4, type: prismatic, theta: 0, a: 0, alpha: 0, qlim: [0, 180]}" in text
    assert "  seed_end: [90, 45, 90, 160]" in text
    assert "ik_mask: [1, 1, 1, 0, 0, 1]" in text
    assert 'color: "#3b82f6"' in text


def test_format_number() -> None:
    assert format_number(math.pi / 2, DEG) == "90"
    assert format_number(90 * DEG, DEG) == "90"
    assert format_number(0.4, 1e-3) == "400"
    assert format_number(-0.092, 1e-3) == "-92"
    assert format_number(0.15005) == "0.15005"
    assert format_number(math.pi / 2, 1.0, pi_ok=True) == "pi/2"
    assert format_number(-math.pi, 1.0, pi_ok=True) == "-pi"
    assert format_number(3 * math.pi / 4, 1.0, pi_ok=True) == "3*pi/4"
    assert format_number(1e-9) == "0.000000001"
    assert format_number(0.0) == "0"
    assert format_number(math.pi / 2 * (1 + 2**-52), DEG) == "90"  # 1-ulp noise is dropped
    x = 1.2345678901234567  # needs 17 digits to read back exactly
    assert format_number(x) == "1.2345678901234567"
    text = format_number(2.8973, DEG)  # Panda's limit written in degrees: as many digits as reading back takes
    assert float(text) * DEG == 2.8973 and text.startswith("166.003")
    with pytest.raises(ValueError):
        format_number(math.inf)


@pytest.mark.parametrize("name", ["J1", "hip yaw", "yes", "null", "1", "a: b", "x, y", "#1", "关节1", "q'", ""])
def test_names_survive(name: str) -> None:
    import yaml

    assert yaml.safe_load(f"k: {{n: {format_text(name)}}}") == {"k": {"n": name}}


def test_special_names_and_continuous_round_trip() -> None:
    text = """
    name: "yes"
    description: 'a "quoted": description # not a comment'
    units: {length: cm, angle: rad}
    convention: modified
    base: {xyz: [1, 2, 3], rpy: [0.1, -0.2, 0.3]}
    tool: {matrix: [[0, -1, 0, 5], [1, 0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]}
    joints:
      - {name: "a: b", type: revolute, continuous: true, qd_max: 1}
      - {name: 关节2, type: prismatic, theta: pi/3, a: 1.5, alpha: -pi/7, qlim: [-3, 7], offset: 0.25}
    home: [10, 0]
    poses:
      "on": [-1, 7]
    v_max: 12
    w_max: 2
    color: [0.1, 0.2, 0.3]
    """
    r = robot_from_yaml(text)
    r2 = robot_from_yaml(robot_to_yaml(r))
    assert_same_robot(r, r2)
    assert r2.name == "yes" and r2.joint_names == ("a: b", "关节2") and r2.poses[0][0] == "on"


def test_not_dh() -> None:
    r = load_robot(ROBOTS / "scara.yaml").replace(dh=None)
    with pytest.raises(ValueError, match="no DH table"):
        robot_to_yaml(r)


def test_header() -> None:
    text = robot_to_yaml(load_robot(ROBOTS / "ur5.yaml"), header="made by the builder\nfrom ur5.yaml")
    assert text.startswith("# made by the builder\n# from ur5.yaml\nname: UR5\n")


# --- atomic_write_text ----------------------------------------------------------------------------------------------
def _leftovers(folder: Path) -> list[str]:
    return [p.name for p in folder.iterdir() if p.name.endswith(".tmp")]


def test_atomic_write_creates_and_replaces(tmp_path: Path) -> None:
    p = tmp_path / "robot.yaml"
    atomic_write_text(p, "one\n")
    assert p.read_text() == "one\n"
    os.chmod(p, 0o640)
    atomic_write_text(p, "two ✓\n")
    assert p.read_text(encoding="utf-8") == "two ✓\n"
    assert stat.S_IMODE(p.stat().st_mode) == 0o640  # a replaced file keeps its permissions
    assert _leftovers(tmp_path) == []


def test_atomic_write_no_overwrite(tmp_path: Path) -> None:
    p = tmp_path / "robot.yaml"
    atomic_write_text(p, "mine\n", overwrite=False)
    with pytest.raises(FileExistsError):
        atomic_write_text(p, "theirs\n", overwrite=False)
    assert p.read_text() == "mine\n"
    assert _leftovers(tmp_path) == []


def test_atomic_write_failure_keeps_the_old_file(tmp_path: Path) -> None:
    p = tmp_path / "robot.yaml"
    p.write_text("old\n")
    with pytest.raises(UnicodeEncodeError):
        atomic_write_text(p, "名字\n", encoding="ascii")
    assert p.read_text() == "old\n"
    assert _leftovers(tmp_path) == []


def test_atomic_write_new_file_mode_follows_umask(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        p = atomic_write_text(tmp_path / "new.yaml", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(p.stat().st_mode) == 0o644


def test_written_file_loads(tmp_path: Path) -> None:
    r = load_robot(ROBOTS / "fanuc.yaml")
    p = atomic_write_text(tmp_path / "fanuc_copy.yaml", robot_to_yaml(r))
    assert_same_robot(r, load_robot(p))
