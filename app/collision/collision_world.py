"""A scene compiled for collision queries: contacts, clearance and whole paths.

Every query is first one compiled call (app.collision._query) doing every robot's forward kinematics, every shape's
world pose and a lower bound on each checked pair's distance (each shape in an enclosing capsule), for one
configuration or, for a path, a chunk of samples. Pairs whose bound is their exact distance (spheres and capsules,
and primitives on a floor plane) need nothing more; for the others an upper bound from inscribed capsules often
decides a contact. Only pairs neither bound decides go to the library (app.collision.backend), one call each, most
overlapping first: a robot in free space costs one call. Clearance visits pairs in the order of their bounds and stops
once the next bound exceeds the smallest distance found (branch and bound), skipping pairs whose lower bound exceeds
some pair's upper bound.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from app.kinematics.chain import Array
from app.kinematics.shapes import CollisionShape
from app.robotfile.scene import Scene

from ._bounds import EXACT, ON_PLANE, shape_row
from ._query import ALL, ANY, CONTACT, NEAREST, TOUCH, query, query_batch
from .parts import Part, checked_pairs, scene_parts

if TYPE_CHECKING:
    from . import backend

# The library (backend) is imported at the first query that needs it: it costs about a second, which `import app` and
# a server start should not pay.

ROUND = ("sphere", "capsule")  # shapes whose enclosing capsule is the shape itself: their bounds are distances
ON_FLOOR = ("sphere", "capsule", "box", "cylinder")  # shapes whose bound against a plane is their distance
CHUNK = 2048  # samples a path check bounds at once (memory: CHUNK × (pairs + 12 × shapes) floats)
LAST = 4  # status() answers kept: a refused move asks about the state before it and the one it would reach


@dataclass(frozen=True)
class Contact:
    """Two parts in contact: a, b their names (a link by its joint's name, "base", a body by its name; "robot/…" in a
    scene of several robots), depth [m] of penetration (≥ 0) and a contact point (3,) [m] in the world frame."""

    a: str
    b: str
    depth: float
    point: Array


@dataclass(frozen=True)
class Status:
    """Everything a viewer shows at one configuration: the contacts, and the clearance (distance [m], ≤ 0 in contact:
    minus the deepest penetration) with its pair's names ("" when nothing is checked); touching: (robot, frame) of
    every robot link in contact."""

    contacts: tuple[Contact, ...]
    distance: float
    a: str
    b: str
    touching: frozenset[tuple[int, int]]


@dataclass(frozen=True)
class PathCheck:
    """The first sample of a path in contact (index into the samples, None when the path is free) and its contacts."""

    index: int | None
    contacts: tuple[Contact, ...] = ()


class CollisionWorld:
    """The parts of a scene and the shape pairs to check. Queries take one q per robot (qs[i]: (n_i,) [rad | m]).

    mesh_root: the folder URDF meshes must resolve inside (default: the URDF's own package)."""

    def __init__(self, scene: Scene, mesh_root: str | None = None) -> None:
        self.scene = scene
        self.parts: list[Part] = scene_parts(scene, mesh_root)
        part_pairs = checked_pairs(scene, self.parts)
        shapes: list[CollisionShape] = []
        owner: list[int] = []
        for k, part in enumerate(self.parts):
            shapes += part.shapes
            owner += [k] * len(part.shapes)
        self.shapes = shapes
        self.owner = np.array(owner, dtype=np.int64)
        S = len(shapes)
        self.is_plane = np.array([s.kind == "plane" for s in shapes], dtype=bool)
        self.FP, frame0 = _frame_program(scene)
        world_frame = self.FP.shape[0] - 1
        self.moving = [self.parts[o].robot >= 0 for o in owner]
        frames = [
            int(frame0[p.robot]) + p.frame if p.robot >= 0 else world_frame for p in (self.parts[o] for o in owner)
        ]
        self.SF = np.array([shape_row(s, f) for s, f in zip(shapes, frames)]).reshape(S, -1)
        self.n_q = [sr.robot.n for sr in scene.robots]
        # what a single query writes (under the lock): world poses (S, 12), bounds, the pairs for the library
        self._W = np.zeros((S, 12))
        self._R = [self._W[k, :9].reshape(3, 3) for k in range(S)]  # views the library reads
        self._t = [self._W[k, 9:] for k in range(S)]

        self._queries: dict[tuple[int, int], backend.PairQuery] = {}
        self._geometry: dict[int, object] = {}
        self._poses: list[backend.Pose] = []  # one per shape, made at the first library call
        self._lock = threading.Lock()  # the buffers and the library objects are reused between calls
        self._last: dict[bytes, Status] = {}  # the last answers of status(), oldest first
        default = self._default_contacts(part_pairs)
        self._set_pairs([p for p in part_pairs if p not in default])

    def _set_pairs(self, part_pairs: list[tuple[int, int]]) -> None:
        """The shape pairs of these part pairs ((plane, shape) for a plane), with their flags (EXACT, ON_PLANE)."""
        rows: list[tuple[int, int, int]] = []
        kind = [s.kind for s in self.shapes]
        for pa, pb in part_pairs:
            for s1 in np.flatnonzero(self.owner == pa).tolist():
                for s2 in np.flatnonzero(self.owner == pb).tolist():
                    if self.is_plane[s1] and self.is_plane[s2]:
                        continue
                    if self.is_plane[s1] or self.is_plane[s2]:
                        p, o = (s1, s2) if self.is_plane[s1] else (s2, s1)
                        rows.append((p, o, ON_PLANE | (EXACT if kind[o] in ON_FLOOR else 0)))
                    else:
                        rows.append((s1, s2, EXACT if kind[s1] in ROUND and kind[s2] in ROUND else 0))
        self.PI = np.array(rows, dtype=np.int64).reshape(-1, 3)
        self.pair_a = self.PI[:, 0].copy()
        self.pair_b = self.PI[:, 1].copy()
        self._pa, self._pb = self.pair_a.tolist(), self.pair_b.tolist()
        self._lb = np.zeros(self.n_pairs)
        self._order = np.zeros(self.n_pairs, dtype=np.int64)

    def _default_contacts(self, part_pairs: list[tuple[int, int]]) -> set[tuple[int, int]]:
        """Pairs of a robot's links, neither with shapes a Pendant file listed, that already touch at the robot's home
        pose. Drawn primitives are schematic (the joint cylinders of a wrist meet at its centre, a Cartesian robot's
        rails cross), and a URDF's <collision> geometry is often conservative where a ROS package's SRDF, which URDF
        cannot hold, disables the pair (Franka's capsules of links 1 and 3, 3 and 5, 5 and 7 overlap at every pose);
        such pairs are skipped, as MoveIt Setup Assistant skips a robot's "default" collisions. A file that gives its
        links `collision:` shapes has every non-adjacent pair checked."""
        pairs = [
            (a, b)
            for a, b in part_pairs
            if not self.parts[a].listed and not self.parts[b].listed and self.parts[a].robot == self.parts[b].robot >= 0
        ]
        if not pairs:
            return set()
        self._set_pairs(pairs)
        home = [sr.robot.home for sr in self.scene.robots]
        names = {(self.parts[a].name, self.parts[b].name): (a, b) for a, b in pairs}
        return {names[(c.a, c.b)] for c in self.collisions(home)}

    @property
    def n_pairs(self) -> int:
        """Shape pairs checked (after skipping parent/child links and allowed pairs)."""
        return int(self.PI.shape[0])

    # --- the compiled query and the library ------------------------------------------------------------------------
    def _q(self, qs: Sequence[ArrayLike]) -> Array:
        """Every robot's q (n_i,) in one row (n,), checked."""
        if len(qs) != len(self.n_q):
            raise ValueError(f"expected one q per robot ({len(self.n_q)}), got {len(qs)}")
        out = [np.array(q, dtype=np.float64) for q in qs]  # a copy: the kernel's argument type is always the same
        for sr, q, n in zip(self.scene.robots, out, self.n_q):
            if q.shape != (n,):
                raise ValueError(f"{sr.name}: q must have shape ({n},), got {q.shape}")
        return out[0] if len(out) == 1 else np.concatenate(out)

    def _run(self, qs: Sequence[ArrayLike], mode: int) -> tuple[int, int]:
        """query() at qs into the world's buffers (hold the lock until they are read)."""
        return query(self._q(qs), self.FP, self.SF, self.PI, self._W, self._lb, self._order, mode)

    def _library(self) -> list[backend.Pose]:
        """Every shape's library pose (a body's set once: it never moves)."""
        if not self._poses:
            from . import backend

            poses = [backend.Pose() for _ in self.shapes]
            for k, pose in enumerate(poses):
                if not self.moving[k]:
                    pose.set(self.shapes[k].T)
            self._poses = poses
        return self._poses

    def _pair(self, p: int) -> backend.PairQuery:
        a, b = self._pa[p], self._pb[p]
        q = self._queries.get((a, b))
        if q is None:
            from . import backend

            for k in (a, b):
                if k not in self._geometry:
                    self._geometry[k] = backend.geometry(self.shapes[k])
            q = self._queries[(a, b)] = backend.PairQuery(self._geometry[a], self._geometry[b])
        return q

    def _placed(self, k: int, W: Array | None = None) -> object:
        """Shape k's library pose at the single query's poses (W None) or at W (S, 12) of one batch sample."""
        pose = self._library()[k]
        if self.moving[k]:
            if W is None:
                return pose.set_rt(self._R[k], self._t[k])
            return pose.set_rt(W[k, :9].reshape(3, 3), W[k, 9:])
        return pose.tf

    def _contacts(self, pairs: list[int], W: Array | None = None, first: bool = False) -> list[Contact]:
        """The library's contacts of these pairs (poses as _placed takes them), one per pair of parts, the deepest of
        their shapes'; first=True stops at the first."""
        best: dict[tuple[int, int], Contact] = {}
        for p in pairs:
            a, b = self._pa[p], self._pb[p]
            hit = self._pair(p).collide(self._placed(a, W), self._placed(b, W))
            if hit is None:
                continue
            key = (int(self.owner[a]), int(self.owner[b]))
            key = (min(key), max(key))
            if key not in best or hit.depth > best[key].depth:
                best[key] = Contact(self.parts[key[0]].name, self.parts[key[1]].name, hit.depth, hit.point)
            if first:
                break
        return list(best.values())

    def _touches(self, pairs: list[int], W: Array | None = None) -> bool:
        """Whether the library finds one of these pairs in contact (poses as _placed takes them)."""
        for p in pairs:
            if self._pair(p).touches(self._placed(self._pa[p], W), self._placed(self._pb[p], W)):
                return True
        return False

    # --- queries ---------------------------------------------------------------------------------------------------
    def collisions(self, qs: Sequence[ArrayLike], first: bool = False) -> list[Contact]:
        """The contacts at qs, one per pair of parts (the deepest of their shapes'); first=True stops at the first."""
        if self.n_pairs == 0:
            self._q(qs)
            return []
        with self._lock:
            m, _ = self._run(qs, ALL)
            return self._contacts(self._order[:m].tolist(), first=first)

    def in_collision(self, qs: Sequence[ArrayLike]) -> bool:
        """True when any checked pair is in contact at qs."""
        if self.n_pairs == 0:
            self._q(qs)
            return False
        with self._lock:
            m, _ = self._run(qs, ANY)
            return m < 0 or (m > 0 and self._touches(self._order[:m].tolist()))

    def clearance(self, qs: Sequence[ArrayLike]) -> tuple[float, str, str]:
        """(distance [m], a, b): the smallest signed distance between any checked pair at qs (≤ 0 in contact) and the
        pair's part names; (inf, "", "") when nothing is checked."""
        if self.n_pairs == 0:
            self._q(qs)
            return (float("inf"), "", "")
        with self._lock:
            return self._nearest(qs)

    def _nearest(self, qs: Sequence[ArrayLike]) -> tuple[float, str, str]:
        m, p = self._run(qs, NEAREST)
        lb = self._lb
        best, best_pair = (float(lb[p]), p) if p >= 0 else (float("inf"), -1)
        for p in self._order[:m].tolist():
            if lb[p] >= best:
                break
            d = self._pair(p).distance(self._placed(self._pa[p]), self._placed(self._pb[p]))
            if d < best:
                best, best_pair = d, p
        a, b = sorted((int(self.owner[self._pa[best_pair]]), int(self.owner[self._pb[best_pair]])))
        return (best, self.parts[a].name, self.parts[b].name)

    def status(self, qs: Sequence[ArrayLike]) -> Status:
        """Contacts and clearance at qs in one pass (the last few answers are kept: every tab showing the same state
        asks)."""
        key = b"".join(np.ascontiguousarray(q, dtype=np.float64).tobytes() for q in qs)
        with self._lock:
            if key in self._last:
                return self._last[key]
        if self.n_pairs == 0:
            self._q(qs)
            out = Status((), float("inf"), "", "", frozenset())
        else:
            with self._lock:
                m, _ = self._run(qs, ALL)
                contacts = tuple(self._contacts(self._order[:m].tolist()))
                if contacts:
                    deepest = max(contacts, key=lambda c: c.depth)
                    nearest = (-deepest.depth, deepest.a, deepest.b)
                else:
                    nearest = self._nearest(qs)
            by_name = {p.name: p for p in self.parts}
            touching = frozenset(
                (by_name[n].robot, by_name[n].frame) for c in contacts for n in (c.a, c.b) if by_name[n].robot >= 0
            )
            out = Status(contacts, *nearest, touching)
        with self._lock:
            self._last[key] = out
            while len(self._last) > LAST:
                del self._last[next(iter(self._last))]
        return out

    def _samples(self, Qs: Sequence[ArrayLike]) -> Array:
        """Qs (one entry per robot: (N, n_i) samples, or one q (n_i,) repeated N times) as one (N, n) array."""
        Q = [np.asarray(q, dtype=np.float64) for q in Qs]
        if len(Q) != len(self.n_q):
            raise ValueError(f"expected one (N, n) array per robot ({len(self.n_q)}), got {len(Q)}")
        for sr, q, n in zip(self.scene.robots, Q, self.n_q):
            if q.ndim not in (1, 2) or q.shape[-1] != n:
                raise ValueError(f"{sr.name}: samples must have shape (N, {n}) or ({n},), got {q.shape}")
        rows = {q.shape[0] for q in Q if q.ndim == 2}
        if len(rows) > 1:
            raise ValueError("every robot's path needs the same number of samples")
        N = rows.pop() if rows else 1
        return np.ascontiguousarray(np.concatenate([np.broadcast_to(q, (N, n)) for q, n in zip(Q, self.n_q)], axis=1))

    def _batches(self, Qs: Sequence[ArrayLike]) -> Iterator[tuple[int, Array, Array, Array, NDArray[np.int64]]]:
        """(first sample index, the chunk's samples (M, n), poses (M, S, 12), bounds (M, P), states (M,)) of each
        chunk, the last three to be filled by query_batch."""
        Q = self._samples(Qs)
        S = len(self.shapes)
        for s in range(0, Q.shape[0] if self.n_pairs else 0, CHUNK):
            M = min(CHUNK, Q.shape[0] - s)
            yield s, Q[s : s + M], np.empty((M, S, 12)), np.empty((M, self.n_pairs)), np.empty(M, dtype=np.int64)

    def _near(self, lb: Array) -> list[int]:
        """The pairs whose bound lb (P,) is below TOUCH, most overlapping first."""
        near = np.flatnonzero(lb < TOUCH)
        return near[np.argsort(lb[near])].tolist()

    def check_path(self, Qs: Sequence[ArrayLike]) -> PathCheck:
        """The first of N samples in contact: Qs[i] (N, n_i) per robot [rad | m], the same N for every robot (or one q
        (n_i,) a robot keeps throughout)."""
        for s, Q, W, lb, state in self._batches(Qs):
            row = 0
            while True:
                row = query_batch(Q, self.FP, self.SF, self.PI, W, lb, state, row, True)
                if row == Q.shape[0]:
                    break
                with self._lock:
                    contacts = self._contacts(self._near(lb[row]), W[row])
                if contacts:
                    return PathCheck(s + row, tuple(contacts))
                row += 1
        return PathCheck(None)

    def contact_mask(self, Qs: Sequence[ArrayLike]) -> NDArray[np.bool_]:
        """(N,) bool: which of N samples are in contact, Qs[i] (N, n_i) per robot [rad | m] (the same N for every
        robot, or one q (n_i,) a robot keeps for every sample). One compiled call per chunk decides a sample when no
        lower bound says it may touch, or an exact distance or an upper bound says it does; the library sees the
        rest, one pair at a time until one touches."""
        N = self._samples(Qs).shape[0] if len(Qs) else 0
        out = np.zeros(N, dtype=bool)
        for s, Q, W, lb, state in self._batches(Qs):
            query_batch(Q, self.FP, self.SF, self.PI, W, lb, state, 0, False)
            out[s : s + Q.shape[0]] = state == CONTACT
            rows = np.flatnonzero(state > CONTACT).tolist()
            with self._lock:
                for row in rows:
                    out[s + row] = self._touches(self._near(lb[row]), W[row])
        return out


def _frame_program(scene: Scene) -> tuple[Array, NDArray[np.int64]]:
    """(FP (K, 29), first row of each robot): every robot's frames as fk_frames numbers them (base, link frames,
    tool), then the world, as app.collision._query reads them."""
    rows: list[Array] = []
    first: list[int] = []
    n_q = 0

    def fixed(T: Array, parent: int) -> Array:
        row = np.zeros(29)
        row[0:12] = T[:3, :4].ravel()
        row[12:24] = np.eye(4)[:3].ravel()
        row[24] = 1.0  # a prismatic joint with mult = add = 0: it never moves
        row[28] = parent
        return row

    for sr in scene.robots:
        P, _, BT = sr.robot.compiled.packed
        parent = sr.robot.compiled.parent
        o = len(rows)
        first.append(o)
        rows.append(fixed(BT[0], -1))
        for i in range(P.shape[0]):
            row = np.zeros(29)
            row[:28] = P[i]
            row[25] += n_q
            row[28] = o + parent[i] + 1
            rows.append(row)
        rows.append(fixed(BT[1], o + sr.robot.tip + 1))
        n_q += sr.robot.n
    rows.append(fixed(np.eye(4), -1))
    return np.array(rows), np.array(first, dtype=np.int64)
