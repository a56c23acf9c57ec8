"""Every compiled kernel called once, with the argument types the API uses: what loads or compiles them all.

`_jit` runs `exercise` first on its background worker (so a server's kernels are compiled before a user needs them)
and `pendant warm-up` runs it in the foreground (a Docker build, a classroom image). A kernel that Python code calls
belongs here: the call below is what tells numba its argument types.
"""

from __future__ import annotations

import contextlib
import dataclasses
import threading
from collections.abc import Callable, Sequence

import numpy as np

from . import _jit
from .dh import dh_rows, robot_from_dh
from .dynamics import accel, coriolis, fall, gravload, inertia, rne
from .fk import fk, fk_frames
from .ik import ik, ik_solutions
from .inertial import LinkDynamics
from .jacobian import jacobian, task_measures
from .poses import frame_poses
from .trajectory import cartesian_path


def exercise() -> None:
    """Call every kernel once on a tiny 2-link arm (a few ms once compiled)."""
    table = dh_rows("standard", [0, 0], [0, 0], [1.0, 1.0], [0, 0])
    robot = robot_from_dh(table, name="warm-up")
    q = np.array([0.3, 0.4])
    mask = [1, 1, 0, 0, 0, 0]
    T = fk(robot, q)
    fk_frames(robot, q)
    frame_poses(robot, q)
    frame_poses(robot, q, relative=True)
    jacobian(robot, q)
    task_measures(robot, q)
    ik(robot, T, mask=mask)  # the closed form nearest home (_ik_closed_kernels.closed_form)
    ik(robot, T, q, mask=mask)  # warm: q meets the target
    ik_solutions(robot, T, mask=mask)  # every solution (closed_form's other mode)
    ik(robot, np.stack([T] * 2), mask=mask)  # the batch kernel
    ik(robot, T, mask=mask, method="numerical")  # Levenberg–Marquardt alone, as on a robot without a closed form
    far = T.copy()
    far[:3, 3] = (3.0, 0.0, 0.0)  # beyond the 2 m arm's reach: the closed form's failure path (roots, nearest_inside)
    ik(robot, far, mask=mask)
    cartesian_path(robot, np.stack([T] * 2), q, mask=mask)  # the path kernel
    # the dynamics kernels, on the same arm with a mass per link: single and batch
    rows = tuple(dataclasses.replace(r, dyn=LinkDynamics(mass=1.0)) for r in table.rows)
    heavy = robot_from_dh(dataclasses.replace(table, rows=rows), name="warm-up")
    Q, zero = np.stack([q] * 2), np.zeros(2)
    tau = rne(heavy, q, zero, zero)
    rne(heavy, Q, zero, zero)
    gravload(heavy, q)
    gravload(heavy, Q)
    inertia(heavy, q)
    inertia(heavy, Q)
    coriolis(heavy, q, zero)
    accel(heavy, q, zero, tau)
    fall(heavy, q, duration=0.002)


def warm_up() -> None:
    """Load every kernel from numba's cache, compiling (and caching) those that are not there; returns when done."""
    _jit.compile_now()


def warm_up_in_background(
    after: threading.Event | None = None, timeout: float | None = None, compiler: Sequence[str] | None = None
) -> None:
    """Start what warm_up does on a background thread and return at once (kernels run as Python meanwhile); prints
    _jit.NOTICE once on stderr if something has to be compiled. after/timeout [s]: begin once the event is set or
    the time has passed (a server's first page); compiler: the command that compiles in a child process (see
    _jit.compile_in_background)."""
    _jit.compile_in_background(after, timeout, compiler)


def wait() -> None:
    """Return once the background thread has loaded or compiled everything asked of it (at once if never started)."""
    _jit.wait()


def register(fn: Callable[[], None]) -> None:
    """Another floor's compiled kernels (app/collision): fn calls each once, like exercise; warm_up and the background
    worker run it after exercise."""
    _jit.register_exercise(fn)


def interpreted() -> contextlib.AbstractContextManager[None]:
    """Inside the block every kernel runs as plain Python, even one numba's cache holds: for a one-shot command that
    calls the kernels a few times, where loading numba and its cache costs more than the calls (app/cli.py)."""
    return _jit.interpreted()


def compile_on_demand(on: bool) -> bool:
    """on=False for a process that ends in seconds (a one-shot command): a kernel not in numba's cache runs as plain
    Python and nothing is compiled in the background (it would not finish, and would slow the command down).
    Returns the previous setting."""
    return _jit.set_background(on)


_jit.register_exercise(exercise)
