"""Closed-form IK by behaviour: the q a target came from is among its solutions, labels match q, textbook solution
counts, singular targets, "beyond reach" only when proved. Every solution is re-checked with the public fk."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pytest

from app.kinematics import Robot, configuration, fk, fk_frames, ik, ik_solutions, to_modified, to_standard
from app.kinematics.dh import dh_rows, robot_from_dh
from app.kinematics.ik_analytic import IKSolutions, Solution, SolutionRows, limit_reason
from app.kinematics.ik_geometry import detect, reach_bound
from app.kinematics.transforms import rotation_log, transl, trotx
from app.robotfile import load_robot
from app.robotfile.urdf import load_urdf
from app.robotfile.urdf_export import robot_to_urdf

ROBOTS = Path(__file__).resolve().parents[2] / "robots"
TOL = 1e-9


def robot(name: str) -> Robot:
    r: Robot = load_robot(ROBOTS / name)
    return r


def residual(r: Robot, q: np.ndarray, T: np.ndarray) -> tuple[float, float]:
    rows = np.asarray(r.task_mask) != 0
    Tq = fk(r, q)
    return (
        float(np.linalg.norm((T[:3, 3] - Tq[:3, 3])[rows[:3]])),
        float(np.linalg.norm(rotation_log(T[:3, :3] @ Tq[:3, :3].T)[rows[3:]])),
    )


def urdf_puma(tmp_path: Path) -> Robot:
    """The Puma through Pendant's URDF export: no DH table, only origins and axes."""
    path = tmp_path / "puma.urdf"
    path.write_text(robot_to_urdf(robot("puma560.yaml")))
    r: Robot = load_urdf(path)
    return r


def planar(n: int) -> Robot:
    """A planar nR arm in the world xy plane (links 0.5, 0.4, 0.3 m), standard DH."""
    return robot_from_dh(dh_rows("standard", [0.0] * n, [0.0] * n, [0.5, 0.4, 0.3][:n], [0.0] * n), name=f"{n}R")


def targets(r: Robot, rng: np.random.Generator, k: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """k random q inside the limits, each with its pose fk(q) (4, 4)."""
    return [(q, fk(r, q)) for q in rng.uniform(r.qlim[:, 0], r.qlim[:, 1], size=(k, r.n))]


def closed_form_robots(tmp_path: Path) -> dict[str, Robot]:
    puma = robot("puma560.yaml")
    return {
        "puma560": puma,
        "puma560 modified DH": to_modified(puma),
        "puma560 URDF": urdf_puma(tmp_path),
        "fanuc": robot("fanuc.yaml"),
        "fanuc standard DH": to_standard(robot("fanuc.yaml")),
        "scara": robot("scara.yaml"),
        "cartesian": robot("cartesian.yaml"),
        "planar 2R": planar(2),
        "planar 3R": planar(3),
    }


def test_geometry_is_read_from_the_model_not_the_name(tmp_path: Path) -> None:
    kinds = {name: (g.kind if (g := detect(r)) else None) for name, r in closed_form_robots(tmp_path).items()}
    assert kinds == {
        "puma560": "spherical wrist",
        "puma560 modified DH": "spherical wrist",
        "puma560 URDF": "spherical wrist",
        "fanuc": "spherical wrist",
        "fanuc standard DH": "spherical wrist",
        "scara": "parallel",
        "cartesian": "cartesian",
        "planar 2R": "parallel",
        "planar 3R": "parallel",
    }
    # a UR-style arm (axes 2-4 parallel, wrist axes not concurrent), the Stanford arm (a prismatic joint 3) and the
    # Panda (7 joints) keep the numerical solver; so does a Puma whose wrist axes are moved apart
    for name in ("ur5.yaml", "stanford.yaml", "panda.yaml"):
        assert detect(robot(name)) is None
    puma = robot("puma560.yaml")
    assert puma.dh is not None
    rows = list(puma.dh.rows)
    rows[4] = dataclasses.replace(rows[4], d=0.05)  # joint 5 offset 5 cm along its axis
    assert detect(robot_from_dh(dataclasses.replace(puma.dh, rows=tuple(rows)), name="not spherical")) is None


@pytest.mark.parametrize(
    "name",
    [
        "puma560",
        "puma560 modified DH",
        "puma560 URDF",
        "fanuc",
        "fanuc standard DH",
        "scara",
        "cartesian",
        "planar 2R",
        "planar 3R",
    ],
)
def test_the_q_a_target_came_from_is_among_its_solutions(name: str, tmp_path: Path) -> None:
    r = closed_form_robots(tmp_path)[name]
    for q, T in targets(r, np.random.default_rng(11), 40):
        sols = ik_solutions(r, T, q_current=np.zeros(r.n))
        assert sols.method == "closed form"
        assert min(np.max(np.abs(s.q - q)) for s in sols) <= TOL
        for s in sols:
            assert max(residual(r, s.q, T)) <= TOL
            assert r.within_limits(s.q)
            assert not np.any(np.isnan(s.q))
        # nearest the reference first
        d = [float(np.linalg.norm(s.q)) for s in sols]
        assert d == sorted(d)
        # ik answers with the solution nearest q0 (here q itself, which meets the target: it is named by its own
        # configuration, nothing solved; the label must be that of q's root among the solutions)
        res = ik(r, T, q0=q)
        assert res.success and res.method == "closed form"
        assert res.iterations == 0 and np.array_equal(res.q, q)
        assert res.config == min(sols, key=lambda s: float(np.max(np.abs(s.q - q)))).config


def test_labels_match_q_on_the_puma() -> None:
    # The definitions of ik_geometry.Config recomputed from the public fk_frames (standard DH: joint i turns about z
    # of frame i-1; the Puma's wrist centre is the origin of frames 4 and 5).
    r = robot("puma560.yaml")
    rng = np.random.default_rng(12)
    ez = np.array([0.0, 0.0, 1.0])
    for q in rng.uniform(r.qlim[:, 0], r.qlim[:, 1], size=(60, 6)):
        F = fk_frames(r, q)  # [base, frame 1 .. frame 6, tool]
        z1, z2, p1 = F[0][:3, 2], F[1][:3, 2], F[1][:3, 3]  # axes 1 and 2; axis 2 passes through frame 1's origin
        W = F[4][:3, 3]
        front = np.cross(z1, z2) / np.linalg.norm(np.cross(z1, z2))
        # front's sign: the wrist centre is on its + side at q = 0
        F0 = fk_frames(r, np.zeros(6))
        if (F0[4][:3, 3] - F0[1][:3, 3]) @ (np.cross(F0[0][:3, 2], F0[1][:3, 2])) < 0:
            front = -front
        shoulder = 1 if (W - p1) @ front >= 0 else -1
        E = F[2][:3, 3]  # axis 3 passes through frame 2's origin
        cross = np.cross(E - p1, W - E) @ z2
        sigma = np.cross(ez, front) @ z2
        elbow = (1 if cross * sigma >= 0 else -1) * shoulder
        z4, z5, z6 = F[3][:3, 2], F[4][:3, 2], F[5][:3, 2]
        bend = 1 if np.cross(z4, z6) @ z5 >= 0 else -1
        wrist = -bend  # the toolbox's rule with the Puma's α4 = +90°: no flip where the bend is negative
        c = configuration(r, q)
        assert (c.shoulder, c.elbow, c.wrist, c.bend) == (shoulder, elbow, wrist, bend)
        assert c.wrist == (1 if q[4] < 0 else -1)  # no flip <=> q5 < 0 on the Puma, as ikine_a's "n"
        sols = ik_solutions(r, fk(r, q), q_current=q)
        assert sols[0].config == c.label


# robotics-toolbox-python 1.5.0, Puma560().ikine_a(T, config) for T = fkine(radians([20, -30, 40, 25, 35, -50])),
# in degrees (printed to 6 decimals; each verified by its fkine). Its Puma has d1 = 0.672 m where ours has a base at
# the shoulder, which moves the target but not the joint values.
CORKE_IKINE_A = {
    "lun": [149.612126, 82.563923, 40.000000, 53.921675, -125.433548, -121.477634],
    "luf": [149.612126, 82.563923, 40.000000, -126.078325, 125.433548, 58.522366],
    "ldn": [149.612126, -150.000000, 145.383273, 75.366556, -42.890531, 129.628891],
    "ldf": [149.612126, -150.000000, 145.383273, -104.633444, 42.890531, -50.371109],
    "run": [20.000000, 97.436077, 145.383273, -144.392563, -155.396392, -176.025791],
    "ruf": [20.000000, 97.436077, 145.383273, 35.607437, 155.396392, 3.974209],
    "rdn": [20.000000, -30.000000, 40.000000, -155.000000, -35.000000, 130.000000],
    "rdf": [20.000000, -30.000000, 40.000000, 25.000000, 35.000000, -50.000000],
}
LETTERS = {"l": "lefty", "r": "righty", "u": "elbow up", "d": "elbow down", "n": "no flip", "f": "flip"}


@pytest.mark.parametrize("form", ["standard DH", "modified DH", "URDF"])
def test_labels_mean_what_the_toolbox_letters_mean(form: str, tmp_path: Path) -> None:
    puma = robot("puma560.yaml")
    r = {"standard DH": puma, "modified DH": to_modified(puma), "URDF": urdf_puma(tmp_path)}[form]
    T = fk(r, np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0]))
    wide = with_limits(r, [(-180, 180)] * 6)
    labels = {s.config: s.q for s in ik_solutions(wide, T)}
    for letters, q_deg in CORKE_IKINE_A.items():
        q = np.radians(q_deg)
        assert max(residual(r, q, T)) <= 1e-6  # the toolbox's answer reaches our target (6 printed decimals)
        label = ", ".join(LETTERS[c] for c in letters)
        assert configuration(r, q).label == label
        d = (labels[label] - q + np.pi) % (2 * np.pi) - np.pi  # our solution of that label is the toolbox's
        assert np.max(np.abs(d)) <= 1e-6


def with_limits(r: Robot, qlim_deg: Sequence[tuple[float, float]]) -> Robot:
    joints = tuple(dataclasses.replace(j, qlim=np.radians(lim)) for j, lim in zip(r.joints, qlim_deg))
    return r.replace(joints=joints)


def test_eight_solutions_for_a_puma_with_wide_limits() -> None:
    # Textbook count (Pieper; Craig, Introduction to Robotics, sec. 4.7): 4 arm solutions x 2 wrist flips.
    r = with_limits(robot("puma560.yaml"), [(-180, 180)] * 6)
    q = np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0])
    sols = ik_solutions(r, fk(r, q))
    assert len(sols) == 8 and not sols.outside_limits
    assert len({s.config for s in sols}) == 8  # every configuration once
    assert {"righty, elbow up, no flip", "lefty, elbow down, flip"} <= {s.config for s in sols}
    for s in sols:
        assert configuration(r, s.q).label == s.config
    # a ±360° q6 doubles every solution (q6 and q6 ∓ 360° are both inside the limits)
    r360 = with_limits(r, [(-180, 180)] * 5 + [(-360, 360)])
    assert len(ik_solutions(r360, fk(r360, q))) == 16


def test_limits_break_solutions_apart_with_the_joint_named() -> None:
    r = robot("puma560.yaml")
    q = np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0])
    sols = ik_solutions(r, fk(r, q))
    assert 1 <= len(sols) < 8 and sols.outside_limits
    for s in sols.outside_limits:
        assert s.limit and " at " in s.limit and ", limit " in s.limit
        assert not r.within_limits(s.q)
        assert max(residual(r, s.q, fk(r, q))) <= TOL


def test_asking_for_a_configuration() -> None:
    r = robot("fanuc.yaml")
    q = np.radians([10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    T = fk(r, q)
    for s in ik_solutions(r, T):
        res = ik(r, T, config=s.config)
        assert res.success and res.config == s.config
        np.testing.assert_allclose(res.q, s.q, atol=1e-9)
    bad = ik(r, T, config="sideways")
    assert not bad.success and bad.reason.startswith("no solution in configuration 'sideways'")


def test_wrist_singular_target_is_a_finite_set_with_a_warning() -> None:
    r = robot("puma560.yaml")
    q = np.radians([10.0, 30.0, -60.0, 20.0, 0.0, 40.0])  # q5 = 0: axes 4 and 6 in line
    T = fk(r, q)
    sols = ik_solutions(r, T, q_current=q)
    assert 0 < len(sols) <= 16
    assert any("wrist singular" in w for w in sols.warnings)
    for s in sols:
        assert np.all(np.isfinite(s.q)) and max(residual(r, s.q, T)) <= TOL
    res = ik(r, T, q0=q)
    assert res.success
    # only the wrist is singular there: v5's double root is no elbow's (it was named one on 24 of 200 such targets)
    for q in np.random.default_rng(5).uniform(r.qlim[:, 0], r.qlim[:, 1], size=(60, 6)):
        q[4] = 0.0
        assert ik_solutions(r, fk(r, q), q_current=q).singular == ("wrist",)


def test_near_a_wrist_singularity_every_root_is_exact() -> None:
    # q5 a few µrad from the singularity: cos q5 alone holds q5 only to ~eps/|q5| (1e-10 rad off at 4e-6), and q4, q6
    # inherit that divided by |q5| again; the classic wrist's |sin q5| is the target axis' xy length, exact
    r = robot("puma560.yaml")
    rng = np.random.default_rng(8)
    for q5 in (4e-6, -3e-5, 2e-4):
        q = rng.uniform(r.qlim[:, 0], r.qlim[:, 1])
        q[4] = q5
        T = fk(r, q)
        sols = ik_solutions(r, T, q_current=q)
        assert min(np.max(np.abs(s.q - q)) for s in sols) <= TOL
        for s in (*sols, *sols.outside_limits):
            assert max(residual(r, s.q, T)) <= 1e-13


def test_shoulder_singular_target_on_an_arm_with_a_shoulder_offset() -> None:
    # The Puma's wrist centre is never on axis 1: it stays d3 = 0.15005 m to the side of it. At that distance exactly
    # (the centre straight above the shoulder, seen along the offset) q1's two roots meet: lefty = righty.
    r = robot("puma560.yaml")
    g = detect(r)
    assert g is not None and np.allclose(r.base, np.eye(4))  # axis 1 is the world z axis
    R = fk(r, np.radians([0.0, 10.0, 20.0, 30.0, 40.0, 50.0]))[:3, :3]
    w_tool = (np.linalg.inv(g.C[6]) @ np.append(g.w6, 1.0))[:3]  # the wrist centre in the tool frame
    for beta, z in ((0.5, 0.3), (2.0, -0.4), (-1.0, 0.6)):
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = np.array([0.15005 * math.cos(beta), 0.15005 * math.sin(beta), z]) - R @ w_tool
        sols = ik_solutions(r, T)
        assert sols.singular == ("shoulder",)
        assert any("lefty and righty meet" in w for w in sols.warnings)
        every = [*sols, *sols.outside_limits]
        assert 0 < len(every) <= 16
        for s in every:
            assert np.all(np.isfinite(s.q)) and max(residual(r, s.q, T)) <= TOL
        if len(sols):
            assert ik(r, T).success


def test_shoulder_singular_target_is_a_finite_set_with_a_warning() -> None:
    # The FANUC has no shoulder offset: a wrist centre on axis 1 leaves q1 free. Build such a target from its
    # geometry: the wrist centre at (0, 0, 2.2) m, any orientation.
    r = robot("fanuc.yaml")
    g = detect(r)
    assert g is not None
    R = fk(r, np.radians([0.0, 10.0, 20.0, 30.0, 40.0, 50.0]))[:3, :3]
    E_inv_w6 = np.linalg.inv(g.C[6]) @ np.append(g.w6, 1.0)  # the wrist centre in the tool frame
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.array([0.0, 0.0, 2.2]) - R @ E_inv_w6[:3]
    sols = ik_solutions(r, T, q_current=np.radians([25.0, 0, 0, 0, 0, 0]))
    assert 0 < len(sols) <= 16
    assert any("shoulder singular" in w for w in sols.warnings)
    for s in sols:
        assert np.all(np.isfinite(s.q)) and max(residual(r, s.q, T)) <= TOL
        assert s.q[0] == pytest.approx(math.radians(25.0)) or abs(s.q[0] - math.radians(25.0)) == pytest.approx(math.pi)


def test_elbow_singular_target_is_named() -> None:
    # stretched exactly: the planar 2R at q2 = 0 (links along one line), the Puma with its forearm (a3, d4) in line
    # with the upper arm, q3 = -90° + atan(a3 / d4) (hand derivation from its DH table)
    two = planar(2)
    sols = ik_solutions(two, fk(two, np.array([0.3, 0.0])))
    assert sols.singular == ("elbow",) and len(sols) == 1
    r = robot("puma560.yaml")
    q = np.array([0.4, 0.3, math.radians(-90.0) + math.atan2(0.0203, 0.4318), 0.2, 0.5, 0.1])
    T = fk(r, q)
    sols = ik_solutions(r, T, q_current=q)
    assert sols.singular == ("elbow",) and any("elbow up and elbow down meet" in w for w in sols.warnings)
    assert min(np.max(np.abs(s.q - q)) for s in sols) <= 1e-6  # a double root: q to about √eps
    for s in sols:
        assert np.all(np.isfinite(s.q)) and max(residual(r, s.q, T)) <= TOL


def test_beyond_reach_only_when_proved() -> None:
    r = robot("puma560.yaml")
    far = ik(r, transl(1.5, 0.0, 0.0))
    assert not far.success and far.reason.startswith("beyond reach")
    assert ik_solutions(r, transl(1.5, 0.0, 0.0)).beyond_reach
    # at the edge of the workspace (the arm stretched) the target is solved, not "beyond reach"
    q = np.radians([30.0, 0.0, -90.0, 0.0, 10.0, 0.0])  # forearm in line with the upper arm (q3 = -90° on the Puma)
    T = fk(r, q)
    res = ik(r, T)
    assert res.success, res.reason
    sols = ik_solutions(r, T)
    assert len(sols) > 0 and not sols.beyond_reach
    # a numerical-only arm (the Panda) says "beyond reach" only beyond its whole length
    panda = robot("panda.yaml")
    res = ik(panda, transl(3.0, 0.0, 0.5), restarts=2)
    assert res.reason.startswith("beyond reach: the target is")
    # 0.95 m straight above joint 1 (inside the bound of 0.986 m) with the hand pointing down: the wrist would have
    # to be 1.06 m up, out of the workspace; no bound proves it, so the numerical solver says what it did
    bound = reach_bound(panda)
    assert bound is not None and 0.95 < bound[1]
    res = ik(panda, transl(*(bound[0] + [0.0, 0.0, 0.95])) @ trotx(math.pi), restarts=2)
    assert not res.success and res.reason.startswith("not found after 2 restarts"), res.reason


def test_every_solution_breaks_a_limit() -> None:
    # q1 limited to ±10°: the target's two shoulder solutions have q1 near 40° and near 40° − 180° + 2·asin(d/ρ)
    r = with_limits(robot("puma560.yaml"), [(-10, 10)] + [(-180, 180)] * 5)
    T = fk(r, np.radians([40.0, 30.0, -60.0, 20.0, 40.0, 40.0]))
    res = ik(r, T)
    sols = ik_solutions(r, T)
    assert len(sols) == 0 and len(sols.outside_limits) == 8 and not sols.beyond_reach
    assert not res.success and res.reason.startswith("every solution breaks a joint limit (q1 at ")
    assert res.reason.endswith(", limit 10°)") or res.reason.endswith(", limit -10°)")


@pytest.mark.parametrize("name", ["puma560", "puma560 URDF", "fanuc", "scara", "planar 3R"])
def test_ik_answers_with_the_solution_nearest_q0_among_all(name: str, tmp_path: Path) -> None:
    # ik's closed form (one compiled call) and ik_solutions (another) agree: ik's answer is the solution nearest q0
    r = closed_form_robots(tmp_path)[name]
    rng = np.random.default_rng(5)
    for q, T in targets(r, rng, 30):
        q0 = np.clip(q + rng.normal(0.0, 0.3, r.n), r.qlim[:, 0], r.qlim[:, 1])
        res = ik(r, T, q0=q0)
        sols = ik_solutions(r, T, q_current=q0)
        assert res.success and res.method == "closed form" and max(residual(r, res.q, T)) <= TOL
        assert np.max(np.abs(res.q - sols[0].q)) <= 1e-9 and res.config == sols[0].config
        rows = sols.solutions
        assert isinstance(rows, SolutionRows) and np.array_equal(rows.q, [s.q for s in sols])  # the rows' q
        assert [s.q for s in sols.solutions[1:3]] == [s.q for s in list(sols)[1:3]]  # slices: the same objects


def test_outside_limits_rows_name_the_joint_like_limit_reason() -> None:
    r = with_limits(robot("puma560.yaml"), [(-10, 10)] + [(-180, 180)] * 5)
    sols = ik_solutions(r, fk(r, np.radians([40.0, 30.0, -60.0, 20.0, 40.0, 40.0])))
    assert len(sols.outside_limits) == 8
    for s in sols.outside_limits:
        assert s.limit == limit_reason(r, s.q) and s.limit.startswith("q1 at ")


def test_inside_and_outside_rows_read_their_own_part_of_the_output() -> None:
    # Both sequences read one kernel output in place (SolutionRows(out, lo, hi, ...)): each sees only its rows, in
    # order, from either end; with no root outside the limits, outside_limits is empty and still has its .q.
    r = robot("puma560.yaml")
    T = fk(r, np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0]))  # both inside and outside rows
    sols = ik_solutions(r, T)
    inside, outside = sols.solutions, sols.outside_limits
    assert isinstance(inside, SolutionRows) and isinstance(outside, SolutionRows)
    assert len(inside) >= 1 and len(outside) >= 1
    assert inside.q.shape == (len(inside), 6) and outside.q.shape == (len(outside), 6)
    assert all(r.within_limits(s.q) for s in inside) and not any(r.within_limits(s.q) for s in outside)
    assert all(s.limit == "" for s in inside) and all(s.limit for s in outside)
    assert inside[-1] is inside[len(inside) - 1] and outside[-1] is outside[len(outside) - 1]
    assert np.array_equal(outside.q, [s.q for s in outside])
    with pytest.raises(IndexError):
        outside[len(outside)]
    wide = with_limits(r, [(-180, 180)] * 6)
    none_out = ik_solutions(wide, fk(wide, np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0]))).outside_limits
    assert isinstance(none_out, SolutionRows) and len(none_out) == 0 and list(none_out) == []
    assert none_out.q.shape == (0, 6)


def test_closed_form_result_is_the_frozen_public_type() -> None:
    # ik._closed_solutions fills an IKSolutions without its __init__, and ik_solutions looks the plan up by the robot
    # alone at the default settings: the same fields, frozen, and the same answer as through the general plan lookup
    r = robot("puma560.yaml")
    T = fk(r, np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0]))
    sols = ik_solutions(r, T)
    assert type(sols) is IKSolutions
    assert vars(sols).keys() == {f.name for f in dataclasses.fields(IKSolutions)}
    assert sols.method == "closed form" and sols.warnings == () and sols.singular == () and not sols.beyond_reach
    with pytest.raises(dataclasses.FrozenInstanceError):
        sols.method = "numerical"  # type: ignore[misc]
    assert dataclasses.replace(sols, beyond_reach=True).solutions is sols.solutions
    general = ik_solutions(r, T, mask=r.task_mask)  # a mask given: the six-key plan
    for a, b in ((general.solutions, sols.solutions), (general.outside_limits, sols.outside_limits)):
        assert isinstance(a, SolutionRows) and isinstance(b, SolutionRows) and len(b) > 0
        assert np.array_equal(a.q, b.q) and [s.config for s in a] == [s.config for s in b]


def test_iterating_builds_the_same_frozen_solutions_as_indexing() -> None:
    # SolutionRows.__iter__ builds every Solution in one pass without the dataclass __init__; [i] builds one: the same
    # public frozen Solution, equal fields, each object built once (iteration after [i] keeps the one [i] made)
    r = robot("puma560.yaml")
    T = fk(r, np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0]))
    first, second = ik_solutions(r, T), ik_solutions(r, T)
    one = second.solutions[3]
    listed = list(first)
    assert len(listed) == len(first) > 3 and list(second)[3] is one
    for k, a in enumerate(listed):
        b = second.solutions[k]
        assert type(a) is Solution and a is first.solutions[k]
        assert np.array_equal(a.q, b.q) and (a.config, a.position_error, a.rotation_error, a.limit) == (
            b.config,
            b.position_error,
            b.rotation_error,
            b.limit,
        )
        with pytest.raises(dataclasses.FrozenInstanceError):
            a.config = "x"  # type: ignore[misc]
    assert dataclasses.replace(listed[0], limit="J1").limit == "J1"
    narrow = tuple(dataclasses.replace(j, qlim=np.array([-0.1, 0.1])) if i == 4 else j for i, j in enumerate(r.joints))
    wide = r.replace(joints=narrow)
    out = ik_solutions(wide, T).outside_limits  # the rows that break a limit name it, both ways of reading
    assert len(out) > 0 and [s.limit for s in out] == [out[k].limit for k in range(len(out))] and "q5" in out[0].limit


def test_read_only_and_non_finite_inputs() -> None:
    r = robot("puma560.yaml")
    q = np.radians([20.0, -30.0, 40.0, 25.0, 35.0, -50.0])
    T = fk(r, q)
    T.flags.writeable = False
    q.flags.writeable = False
    assert ik(r, T, q0=q).success and len(ik_solutions(r, T, q_current=q)) >= 1
    bad = T.copy()
    bad[0, 3] = np.nan
    with pytest.raises(ValueError, match="T_target has non-finite entries"):
        ik_solutions(r, bad)
    with pytest.raises(ValueError, match="q_current must be 6 finite joint values"):
        ik_solutions(r, T, q_current=np.full(6, np.inf))
    with pytest.raises(ValueError, match="T_target has non-finite entries"):
        ik(r, bad, q0=q)


def test_fanuc_letters_follow_the_controller() -> None:
    # A FANUC R-2000iB/165F reaches one pose as "NUT 000" with J5 = -51.975° and as "FUT 000" with J5 = +51.975°, J4
    # and J6 turned by -180° / +180° (the controller's numbers, onerobotics.com, "The perils of six-axis robots",
    # 2013). The same joint values on the seed FANUC: one pose, the same two letter triples.
    r = robot("fanuc.yaml")
    nut = np.radians([7.962, -5.284, -36.250, 77.661, -51.975, -79.273])
    fut = np.radians([7.962, -5.284, -36.250, -102.339, 51.975, 100.727])
    assert max(residual(r, fut, fk(r, nut))) <= TOL
    assert configuration(r, nut).fanuc[0] == "N" and configuration(r, fut).fanuc[0] == "F"
    assert configuration(r, nut).fanuc[1:] == configuration(r, fut).fanuc[1:]
