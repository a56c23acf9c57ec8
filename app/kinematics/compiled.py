"""The chain as flat arrays: what the compiled kernels (_kernels.py, _ik_kernels.py, poses.py) and the numpy batch
paths (fk.py, workspace.py) compute with. chain.compile_chain builds it from a Robot; this module imports nothing of
the model, so the kernels' side never imports chain.py.

The kernels take the chain packed into one float array `P` (nj, 28), so a call passes few arguments (numba checks
each one):
    P[i, 0:12]  pre  (3 × 4, row-major)     P[i, 12:24] post (3 × 4)
    P[i, 24]    1.0 if prismatic            P[i, 25] coordinate index src   P[i, 26] mult   P[i, 27] add
with joint value v_i = mult · q[src] + add, and `BT` (2, 4, 4) = base, tool. Frames are 3 × 4 (last row implicit).

A single fk (the call every IK step, jog step and readout pays) takes all of that as one flat float array `F`
(`CompiledChain.tip`), since numba's dispatch costs ~0.1-0.4 µs per array argument:
    F[0] = k (joints on the path to the tip), F[1] = nj, F[2 : 2 + k] the path (as floats),
    then base (3 × 4), tool (3 × 4), P (nj × 28), each row-major.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]


@dataclass(frozen=True, eq=False)
class CompiledChain:
    """The chain as flat arrays for the kernels: every joint axis rotated onto local z.

    pre (nj, 3, 4) = origin · R_axis, post (nj, 3, 4) = R_axisᵀ · post (top three rows of the 4 × 4s),
    prismatic (nj,) bool, src (nj,) int coordinate index, mult (nj,), add (nj,): v = mult · q[src] + add,
    parent (nj,), path (k,) joint indices root -> tip, base (4, 4), tool (4, 4) [m], n coordinates.
    """

    pre: Array
    post: Array
    prismatic: NDArray[np.bool_]
    src: NDArray[np.int64]
    mult: Array
    add: Array
    parent: NDArray[np.int64]
    path: NDArray[np.int64]
    base: Array
    tool: Array
    n: int

    @cached_property
    def packed(self) -> tuple[Array, NDArray[np.int64], Array]:
        """(P (nj, 28), path (k,) int64, BT (2, 4, 4)): the kernels' arguments (layout in the module docstring)."""
        nj = self.pre.shape[0]
        P = np.zeros((nj, 28))
        P[:, 0:12] = self.pre.reshape(nj, 12)
        P[:, 12:24] = self.post.reshape(nj, 12)
        P[:, 24] = self.prismatic
        P[:, 25] = self.src
        P[:, 26] = self.mult
        P[:, 27] = self.add
        return P, np.ascontiguousarray(self.path), np.stack([self.base, self.tool])

    @cached_property
    def tip(self) -> Array:
        """F (2 + k + 24 + 28 nj,): the chain to the tip in one array, fk_pose's argument (module docstring)."""
        P, path, BT = self.packed
        head = np.array([path.shape[0], P.shape[0]], dtype=np.float64)
        return np.concatenate([head, path, BT[0, :3].ravel(), BT[1, :3].ravel(), P.ravel()])

    @cached_property
    def q_shape(self) -> tuple[int]:
        """(n,): the shape of one configuration (fk's fast-path check)."""
        return (self.n,)
