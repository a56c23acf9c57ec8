"""Before numba has compiled a kernel, the kernel runs as plain Python (its own source, _jit.py): every public path
that calls a kernel gives the same numbers both ways, to 1e-12, on every robot in robots/ (issue #19)."""

from __future__ import annotations

import subprocess
import sys
import threading
from pathlib import Path

import numpy as np
import pytest

from app import load_scene
from app.kinematics import _jit, cartesian_path, ctraj, derive_mask, fk, fk_frames, ik, jacobian
from app.kinematics.chain import Robot
from app.kinematics.jacobian import singular_values, task_measures
from app.kinematics.poses import frame_poses

ROBOTS = Path(__file__).parents[2] / "robots"
# every robot and scene file, and every URDF (a URDF's <name>.pendant.yaml is its sidecar, read with it)
FILES = sorted(p for p in ROBOTS.glob("*.yaml") if ".program." not in p.name) + sorted(ROBOTS.rglob("*.urdf"))


def _robots() -> list[tuple[str, Robot]]:
    out = []
    for path in FILES:
        for entry in load_scene(path).robots:
            out.append((f"{path.relative_to(ROBOTS)}:{entry.robot.name}", entry.robot))
    return out


ROBOT_CASES = _robots()


def _everything(robot: Robot) -> dict[str, object]:
    """Every kernel-backed result for one robot, from seeded configurations inside the limits."""
    rng = np.random.default_rng(7)
    lo = np.where(np.isfinite(robot.qlim[:, 0]), robot.qlim[:, 0], -np.pi)
    hi = np.where(np.isfinite(robot.qlim[:, 1]), robot.qlim[:, 1], np.pi)
    q = rng.uniform(lo, hi)
    q_goal = rng.uniform(lo, hi)
    T_goal = fk(robot, q_goal)
    mask = robot.task_mask
    Js = jacobian(robot, q)
    solved = ik(robot, T_goal, mask=mask)
    batch = ik(robot, np.stack([T_goal, fk(robot, q)]), mask=mask)
    path = cartesian_path(robot, ctraj(fk(robot, q), fk(robot, q + 0.05 * (hi - lo)), 3), q, mask=mask)
    return {
        "fk": fk(robot, q),
        "fk_frames": fk_frames(robot, q),
        "frame_poses": frame_poses(robot, q),
        "frame_poses relative": frame_poses(robot, q, relative=True),
        "jacobian": Js,
        "singular values": singular_values(Js),
        "task measures": np.array(task_measures(robot, q)),
        "derive_mask": derive_mask(robot),
        "ik q": solved.q,
        "ik errors": np.array([solved.position_error, solved.rotation_error, solved.iterations, solved.success]),
        "ik batch q": batch.q,
        "ik batch errors": np.stack([batch.position_error, batch.rotation_error, batch.iterations, batch.success]),
        "path q": path.q,
        "path ok": np.array([path.success]),
    }


@pytest.mark.parametrize(("name", "robot"), ROBOT_CASES, ids=[n for n, _ in ROBOT_CASES])
def test_plain_python_kernels_equal_the_compiled_ones(name: str, robot: Robot) -> None:
    # a first pass queues any signature warm.exercise did not cover (and earlier tests may have left kernels compiling
    # in the background); once the worker is done, the second pass runs compiled throughout
    _everything(robot)
    _jit.wait()
    compiled = _everything(robot)
    assert _jit.ready()
    with _jit.interpreted():
        python = _everything(robot)
    for key, value in compiled.items():
        got = np.asarray(python[key], dtype=np.float64)
        want = np.asarray(value, dtype=np.float64)
        assert got.shape == want.shape, key
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-12, err_msg=f"{name}: {key}")


def test_the_compiled_kernels_are_numbas_after_the_first_call() -> None:
    from app.kinematics import _kernels

    # a compiled (or cache-loaded) kernel has put numba's dispatcher in its place: a warm call pays nothing extra
    assert not isinstance(_kernels.fk_pose, _jit.Kernel)
    with _jit.interpreted():
        assert isinstance(_kernels.fk_pose, _jit.Kernel)
    assert not isinstance(_kernels.fk_pose, _jit.Kernel)


def test_new_argument_types_are_not_compiled_in_the_callers_thread() -> None:
    """A swapped kernel (numba's dispatcher in its module) called with argument types it has no overload for — a
    read-only q, as a frozen waypoint's — hands the call back: it runs as plain Python (or is loaded from numba's cache)
    while the worker compiles it, and is compiled from then on. numba would compile it in the caller's thread (a
    GUI callback stopped for seconds; for IK, minutes)."""
    from numba.core import event

    from app.kinematics import _kernels

    robot = load_scene(ROBOTS / "scara.yaml").robots[0].robot
    q = np.radians([30.0, 10.0, 60.0, 0.0])
    want = fk(robot, q)
    assert not isinstance(_kernels.fk_pose, _jit.Kernel)  # swapped
    frozen = q.copy()
    frozen.setflags(write=False)
    threads: list[str] = []

    class Compiles(event.Listener):
        def on_start(self, ev: event.Event) -> None:
            threads.append(threading.current_thread().name)

        def on_end(self, ev: event.Event) -> None:
            pass

    listener = Compiles()
    event.register("numba:compile", listener)
    try:
        out = np.empty((4, 4))
        _kernels.fk_pose(robot.compiled.tip, frozen, out)
        assert threading.current_thread().name not in threads
        np.testing.assert_allclose(out, want, rtol=0, atol=1e-12)
        _jit.wait()
    finally:
        event.unregister("numba:compile", listener)
    assert _jit.ready()
    again = np.empty((4, 4))
    _kernels.fk_pose(robot.compiled.tip, frozen, again)  # compiled (or loaded) now
    np.testing.assert_allclose(again, want, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(fk(robot, frozen), want)  # fk hands the kernels a writable copy: no new signature


def test_a_held_worker_leaves_numba_alone_until_it_begins() -> None:
    """compile_in_background(after=event): until the event (a server's first page), every kernel runs as Python and
    numba is not imported (its set-up would compete with that page); then the worker loads or compiles as before. In
    a process of its own, as the server's start is."""
    script = """
import sys, threading
import numpy as np
from app.kinematics import fk, warm
from app.robotfile import load_robot
go = threading.Event()
warm.warm_up_in_background(after=go, timeout=600)
robot = load_robot("robots/scara.yaml")
q = np.radians([30.0, 10.0, 60.0, 0.0])
T = fk(robot, q)
assert "numba" not in sys.modules, "numba imported while held"
go.set()
warm.wait()
assert "numba" in sys.modules
np.testing.assert_allclose(fk(robot, q), T, rtol=0, atol=1e-12)
print("ok")
"""
    done = subprocess.run(
        [sys.executable, "-c", script], cwd=ROBOTS.parent, capture_output=True, text=True, timeout=1200
    )
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr[-3000:]


# A kernel module of its own for the compiler tests: one tiny kernel (compiled in a second or two), registered as the
# app's floors register theirs, so the worker's exercise and `compile_now` cover it.
TINY = """
import numpy as np
from app.kinematics import _jit

_jit._exercises.clear()  # only this module's kernel: the app's would take minutes to compile

@_jit.njit(cache=True)
def twice(x):
    out = np.empty_like(x)
    for i in range(x.shape[0]):
        out[i] = 2.0 * x[i]
    return out

_jit.register_exercise(lambda: twice(np.arange(3.0)))
"""
# The server's side (compile_in_background with a compiler command): which threads numba compiled in, and the answer.
PARENT = """
import sys, threading
import numpy as np
from numba.core import event
import tiny
from app.kinematics import _jit

compiled_in = []

class Compiles(event.Listener):
    def on_start(self, ev):
        if not getattr(_jit._probe, "active", False):  # not a cache probe (aborted at a miss) but a compile
            compiled_in.append(threading.current_thread().name)

    def on_end(self, ev):
        pass

event.register("numba:compile", Compiles())
_jit.compile_in_background(compiler=sys.argv[1:])
_jit.wait()
assert _jit.ready() and not isinstance(tiny.twice, _jit.Kernel)  # compiled (swapped into its module) ...
assert list(tiny.twice(np.arange(3.0))) == [0.0, 2.0, 4.0]
print("compiled here:", len(compiled_in))  # ... by numba in this process, or loaded from the child's cache
# a type the exercise does not use, met later: compiled here (the child would only load what the cache holds)
assert list(tiny.twice(np.arange(3, dtype=np.int64))) == [0, 2, 4]
_jit.wait()
assert _jit.ready()
print("then compiled here:", len(compiled_in))
"""
# The compiler: as app/ui/compiler.py's main (the same watch on its stdin), for the tiny module only.
CHILD = (
    "import sys; sys.path.insert(0, '.'); from app.ui.compiler import exit_with_server; exit_with_server(); "
    "open('runs.txt', 'a').write('ran\\n'); import tiny; from app.kinematics import _jit; _jit.compile_now()"
)


def _run_parent(tmp_path: Path, compiler: list[str]) -> subprocess.CompletedProcess[str]:
    (tmp_path / "tiny.py").write_text(TINY)
    (tmp_path / "cache").mkdir(exist_ok=True)
    env = {
        **__import__("os").environ,
        "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
        "PYTHONPATH": f"{tmp_path}:{ROBOTS.parent}",
    }
    return subprocess.run(
        [sys.executable, "-c", PARENT, *compiler], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
    )


def test_a_compiler_process_fills_the_cache_and_the_worker_only_loads(tmp_path: Path) -> None:
    """compile_in_background(compiler=...): on an empty cache the worker runs the compiler command (a server's child
    process, app/ui/compiler.py) and loads what it compiled; numba compiles nothing in the server's process, so its
    interpreter lock stays with the tabs. The notice is printed once all the same."""
    done = _run_parent(tmp_path, [sys.executable, "-c", CHILD])
    assert done.returncode == 0, done.stderr[-3000:]
    assert "compiled here: 0" in done.stdout, done.stdout
    assert "then compiled here: 0" not in done.stdout, done.stdout  # the int64 signature: numba compiled it here
    assert (tmp_path / "runs.txt").read_text() == "ran\n"  # the compiler ran once, for the exercise's kernels
    assert done.stderr.count(_jit.NOTICE) == 1, done.stderr


def test_a_failing_compiler_process_leaves_the_compile_to_the_worker(tmp_path: Path) -> None:
    """A compiler that fails (here: exits with code 3 at once) is said on stderr, and the worker compiles in its own
    process as it did without one: the kernel still ends up compiled, with the same answer."""
    done = _run_parent(tmp_path, [sys.executable, "-c", "raise SystemExit(3)"])
    assert done.returncode == 0, done.stderr[-3000:]
    assert "the kernel compiler failed (exit code 3" in done.stderr, done.stderr
    assert "compiled here: 0" not in done.stdout, done.stdout


# Two kernel modules: `top` calls a kernel of the other module and inlines another (issue #21's solver changes,
# 2026-12-17: numba keys a cached kernel on its own file only, and closed_form kept a stale copy of _ik_kernels'
# solver until _ik_closed_kernels.py was touched too).
TOP = """
from app.kinematics import _jit
import tiny_b

@_jit.njit(cache=True)
def top(x):
    return tiny_b.base(x) + tiny_b.lift(x)
"""
BASE = """
from app.kinematics import _jit

@_jit.njit(cache=True)
def base(x):
    return x + {called}

@_jit.njit(cache=True, inline="always")
def lift(x):
    return {inlined} * x
"""
RUN_TOP = """
import threading
from numba import float64
from numba.core import event
from app.kinematics import _jit
_jit._exercises.clear()
import tiny_a

compiles = []

class Compiles(event.Listener):
    def on_start(self, ev):
        compiles.append(1)

    def on_end(self, ev):
        pass

event.register("numba:compile", Compiles())
tiny_a.top.dispatcher.compile((float64,))
print(tiny_a.top.dispatcher(1.0), len(compiles))
"""


def test_a_kernel_is_recompiled_when_a_kernel_it_calls_changes(tmp_path: Path) -> None:
    """The cache key covers the sources of the kernels a kernel calls or inlines, from any module: a changed callee
    is compiled into the caller again, an unchanged set of files is loaded from the cache."""
    (tmp_path / "tiny_a.py").write_text(TOP)
    (tmp_path / "cache").mkdir()
    env = {
        **__import__("os").environ,
        "NUMBA_CACHE_DIR": str(tmp_path / "cache"),
        "PYTHONPATH": f"{tmp_path}:{ROBOTS.parent}",
    }

    def run(called: float, inlined: float) -> str:
        (tmp_path / "tiny_b.py").write_text(BASE.format(called=called, inlined=inlined))
        done = subprocess.run(
            [sys.executable, "-c", RUN_TOP], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600
        )
        assert done.returncode == 0, done.stderr[-3000:]
        value, compiles = done.stdout.split()
        return f"{float(value)} {'compiled' if int(compiles) else 'cached'}"

    assert run(1.0, 0.0) == "2.0 compiled"
    assert run(1.0, 0.0) == "2.0 cached"
    assert run(2.0, 0.0) == "3.0 compiled"  # the called kernel changed; tiny_a.py did not
    assert run(2.0, 1.0) == "4.0 compiled"  # the inlined one changed
    assert run(2.0, 1.0) == "4.0 cached"
