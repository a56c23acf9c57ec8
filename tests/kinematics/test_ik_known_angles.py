"""The closed form's fk checks reuse the root finders' cos and sin (issue #21, per-call cost).

roots_into writes, beside each root, the joint values whose cos and sin the finder has ((v, cos v, sin v) per
coordinate, NaN where it has none); fk_resume takes them for a link whose joint value has v's bits, and calls cos and
sin otherwise. The finders get those pairs without calling cos or sin (from the terms of each equation, _roots and
_diff_cs, and for the classic wrist's second root by a half turn of the first), so a pair is cos and sin of its v to
a few units in the last place, and an fk check that takes them differs from fk by rounding. Checked here: every
stored pair is cos and sin of its v to 2e-15 on every root; fk_resume takes a pair only when its own joint value has
the same bits (a planted wrong pair: taken at v's bits, ignored at a neighbouring float, at -0.0 for +0.0 and at
NaN); and a wrist whose axes are not the classic ones (no half-turn relation) still finds the q a target came from.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np

from app.kinematics import _ik_analytic_kernels as K
from app.kinematics import _jit, fk, ik_analytic
from app.kinematics.dh import robot_from_dh
from app.kinematics.fk import packed
from app.kinematics.transforms import rotation_log
from app.robotfile import load_robot

ROBOTS = Path(__file__).resolve().parents[2] / "robots"


def bits(x: float) -> str:
    return float(x).hex() + ("-" if math.copysign(1.0, x) < 0 else "+")


def wide_roots(name: str, seed: int) -> tuple[np.ndarray, int, np.ndarray]:
    """(rows (k, 4n + 3) of solve_all with the known angles, n, add) for one random reachable target (compiled)."""
    robot = load_robot(ROBOTS / name)
    p = ik_analytic._pack(robot)
    assert p is not None
    P, path, BT = packed(robot)
    rng = np.random.default_rng(seed)
    q = rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
    T = np.array(fk(robot, q), dtype=np.float64)
    n = robot.n
    out = np.empty((K.MAX_ROOTS, 4 * n + 3))
    w = np.ones(6)
    k, _ = K.solve_all(p.kind, p.G, p.idx, p.vec, p.add, p.rev, P, path, BT, w, T, q.copy(), True, out)
    assert k > 0
    return out[:k], n, np.asarray(p.add)


def test_each_known_angle_is_its_roots_joint_value_with_its_own_cos_and_sin() -> None:
    """On the Puma (offsets 0) and the FANUC (J2 offset -90°): every key v of a root is the value its joint variable
    had in the finder (wrapping v - add gives the root's q), and the pair beside it is (cos v, sin v) to 2e-15: v
    itself is rounded (by up to 4.4e-16 for |v| <= 2π), and the pair's few products and divisions round again (the
    largest seen over 600 targets: 7.8e-16). The spherical finder knows all six angles of every root."""
    for name in ("puma560.yaml", "fanuc.yaml"):
        for seed in range(6):
            rows, n, add = wide_roots(name, seed)
            for row in rows:
                for j in range(n):
                    v, c, s = row[n + 3 + 3 * j : n + 6 + 3 * j].tolist()
                    assert abs(v) <= 2 * math.pi
                    assert abs(c - math.cos(v)) <= 2e-15 and abs(s - math.sin(v)) <= 2e-15
                    with _jit.interpreted():
                        assert bits(K._wrap(v - add[j])) == bits(row[j])


def test_fk_resume_takes_a_known_pair_only_at_its_bits() -> None:
    """A planted wrong pair (the cos and sin of v + 0.3) at joint 3's key: fk_resume's result is fk with joint 3 at
    v + 0.3 when the key has v's bits, and the true fk when the key is the next float, -0.0 for +0.0, or NaN."""
    robot = load_robot(ROBOTS / "puma560.yaml")
    P, path, BT = packed(robot)
    q = np.array([0.3, -0.4, 0.0, 0.9, -0.6, 1.2])
    q_shift = q.copy()
    q_shift[2] += 0.3
    n = 6

    def fk_with(key: float, pair_of: float) -> np.ndarray:
        C = np.full((1, 4 * n + 3), math.nan)
        C[0, n + 3 + 6 : n + 6 + 6] = (key, math.cos(pair_of), math.sin(pair_of))
        W = np.empty((n + 1, 3, 4))
        qv = np.zeros(n + 1)
        T = np.empty((3, 4))
        K.fk_resume(P, path, BT, q.copy(), W, qv, T, C, 0, n + 3)
        return T

    def plain(qq: np.ndarray) -> np.ndarray:
        T = np.empty((3, 4))
        K.fk_resume(P, path, BT, qq.copy(), np.empty((n + 1, 3, 4)), np.zeros(n + 1), T, T, -1, 0)
        return T

    i = int(np.flatnonzero(P[:, 25] == 2)[0])
    v = P[i, 26] * q[2] + P[i, 27]  # joint 3's value, as fk_resume computes it (+0.0: the Puma's offsets are 0)
    assert bits(v) == bits(0.0)
    assert np.array_equal(fk_with(v, v + 0.3), plain(q_shift))
    assert np.allclose(plain(q_shift)[:3, 3], fk(robot, q_shift)[:3, 3], atol=1e-12)
    for key in (np.nextafter(v, 1.0), -0.0, math.nan):
        assert np.array_equal(fk_with(key, v + 0.3), plain(q))  # not taken: cos and sin of q3 itself
    # and a right pair at the right bits gives fk's own bits
    assert np.array_equal(fk_with(v, v), plain(q))


def test_a_wrist_without_the_half_turn_relation_finds_the_source_q() -> None:
    """A Puma whose axis 5 leans 60° from axis 4 (DH α4 = 60°, not ±90°: the wrist is still spherical, but its second
    wrist root is not the first turned by π). The q a target came from is among the roots (1e-9), and each root meets
    the target by the public fk (1e-9 m and rad)."""
    puma = load_robot(ROBOTS / "puma560.yaml")
    assert puma.dh is not None
    rows = list(puma.dh.rows)
    rows[3] = dataclasses.replace(rows[3], alpha=math.radians(60.0))
    robot = robot_from_dh(dataclasses.replace(puma.dh, rows=tuple(rows)), name="leaning wrist")
    p = ik_analytic._pack(robot)
    assert p is not None and p.kind == K.SPHERICAL
    rng = np.random.default_rng(3)
    for q in rng.uniform(-2.5, 2.5, size=(20, 6)):
        T = np.array(fk(robot, q), dtype=np.float64)
        roots, _ = ik_analytic.roots(robot, T, q, np.ones(6))
        assert min(np.max(np.abs(np.angle(np.exp(1j * (r[:6] - q))))) for r in roots) <= 1e-9
        for r in roots:
            F = fk(robot, r[:6])
            assert np.linalg.norm(F[:3, 3] - T[:3, 3]) <= 1e-9
            assert np.linalg.norm(rotation_log(T[:3, :3] @ F[:3, :3].T)) <= 1e-9
