"""The one place kinematics kernels get compiled: `njit`, and what happens before a kernel is compiled.

A kernel module writes, and only writes:

    from ._jit import njit

    @njit(cache=True)                    # a kernel Python code calls
    def fk_tip(P, path, BT, q, out): ...

    @njit(cache=True, inline="always")   # a helper only other kernels call
    def _mul_full(T, M): ...

    @njit(cache=True, nogil=True)        # a kernel run from worker threads (releases the GIL)
    def solve_range(...): ...

Those three call forms are the contract; keep to them (no signatures, no other options). Kernels take and return
numpy arrays and plain scalars, allocate with numpy, and call other kernels by name (`_fk_into(...)`) or through their
module (`_kernels.fk_all(...)`); a new kernel that Python code calls also belongs in warm.exercise (the calls that
compile every kernel with the argument types the API uses).

Why not numba's njit itself (issue #19): compiling every kernel takes ~30 s of one core on a fresh install (an empty
numba cache), and a served page or a one-shot command must not wait for it. So a kernel called from Python before it
is compiled runs as plain Python: its own source (numba's `py_func`, with the kernels it calls also as plain Python),
the same operations on the same float64 numbers, ~100–1000× slower, which a first slider move or a one-shot command
does not notice (tests/kinematics/test_jit.py: both paths agree to 1e-12 on every robot in robots/). There is no
second copy of any formula. What happens on such a call:

- the kernel was compiled earlier (numba's cache on disk has it): it is loaded (tens of ms) and used from then on;
- otherwise, with background compilation on (the default; a one-shot command turns it off, see `set_background`),
  one daemon thread compiles what was asked for, and warm.exercise, once (numba saves the results to its cache, so
  this happens once per install), while the callers keep getting the plain-Python answers; a notice says so once on
  stderr. A server hands the compiling to a child process (`compile_in_background(compiler=...)`): numba holds the
  interpreter lock while it compiles, for minutes, and every tab's slider move then waited on it;
- once a kernel is compiled for every argument type seen, it puts numba's dispatcher in its place in its module, so a
  warm call costs exactly what a plain `@numba.njit` call costs.

numba's cache is keyed, besides numba's own key (the kernel's bytecode, its file's time stamp), on the source files
of every kernel it calls or inlines (`_sources_digest`): numba compiles those into the kernel, and by itself kept a
stale copy of them when only their file changed.

numba itself is imported at the first kernel call, not with the package (it costs ~0.8 s of CPU). A swapped kernel
that meets new argument types (a read-only q, another dtype) is not compiled in the caller's thread either: numba's
dispatcher hands such calls back to the Kernel (`_unmatched`), which treats them as a first call.
"""

from __future__ import annotations

import atexit
import contextlib
import functools
import hashlib
import os
import queue
import subprocess
import sys
import threading
import types
from collections.abc import Callable, Iterator, Sequence
from typing import Any

import numpy as np

NOTICE = "Pendant: compiling kinematics kernels in the background, first start only"

_lock = threading.RLock()  # guards the module state below and each Kernel's signature sets
_kernels: list[Kernel] = []
_jobs: queue.Queue[tuple[Callable[[], None], bool]] = queue.Queue()  # (job, counted in _busy)
_worker: threading.Thread | None = None
_busy = 0  # jobs queued or running on the worker
_background = True
_exercises: list[Callable[[], None]] = []  # warm.exercise (warm.py), then other floors' (app/collision)
_noticed = False
_held = False  # the worker waits for its start (compile_in_background's `after`): every kernel runs as Python
_python_modules: dict[int, dict[str, Any]] = {}  # id(a kernel module's globals) -> their plain-Python copy
_of_dispatcher: dict[int, Kernel] = {}  # id(numba's dispatcher) -> its Kernel (a swapped kernel's module holds it)
_interpreted = False  # inside interpreted(): every kernel runs as Python
_probe = threading.local()  # .active: a cache miss aborts the compile (see _load_cached)
_compiler: list[str] | None = None  # the command that fills numba's cache in a child process (compile_in_background)
_child: subprocess.Popen[bytes] | None = None  # that process while it runs


_F64 = np.dtype(np.float64)


def kernel_array(a: Any) -> np.ndarray:
    """a as float64, C-contiguous and writable: the one array type the kernels are compiled for. numba types a
    read-only array (a frozen waypoint's q) apart, as a new signature to compile; such an a is copied. An a that is
    one already (float64, aligned, C-contiguous, writable: flags.carray) is returned as it is, at once."""
    if type(a) is np.ndarray and a.dtype is _F64 and a.flags.carray:
        return a
    out = np.ascontiguousarray(a, dtype=np.float64)
    return out if out.flags.writeable else out.copy()


class _NotCached(Exception):
    """Raised inside numba's compile on a cache miss while only a cache load was asked for."""


def njit(**options: Any) -> Callable[[Callable[..., Any]], Kernel]:
    """numba's njit with the same options, compiled on demand as the module docstring says."""

    def decorate(func: Callable[..., Any]) -> Kernel:
        k = Kernel(func, options)
        with _lock:
            _kernels.append(k)
        return k

    return decorate


class Kernel:
    """A kernel before numba's dispatcher replaces it in its module: callable from Python (compiled or plain Python)
    and from other kernels (numba sees its dispatcher: `_numba_type_`, `targetoptions` and `py_func`, which is what
    numba reads from a called dispatcher, inlining included)."""

    def __init__(self, func: Callable[..., Any], options: dict[str, Any]) -> None:
        functools.update_wrapper(self, func)
        self.py_func = func
        self.name: str = func.__name__
        self.module: str = func.__module__
        self.options = dict(options)
        self._dispatcher: Any = None
        self._python: Callable[..., Any] | None = None
        self._ready: set[tuple[Any, ...]] = set()  # argument types compiled (or loaded from the cache)
        self._waiting: set[tuple[Any, ...]] = set()  # argument types the worker has still to compile
        self._swapped = False

    # --- what numba reads --------------------------------------------------------------------------------------
    @property
    def dispatcher(self) -> Any:
        """numba's dispatcher of this kernel (created, not compiled, on first use)."""
        if self._dispatcher is None:
            with _lock:
                if self._dispatcher is None:
                    import numba

                    d = numba.njit(**self.options)(self.py_func)
                    if self.options.get("cache"):
                        d._cache = _sources_cache()(self.py_func, _sources_digest(self.py_func))
                    # numba calls this (from C) for argument types it has no overload of, and would compile them in
                    # the caller's thread: what __call__ does for a new signature happens instead (see _unmatched)
                    d._compile_for_args = self._unmatched
                    self._dispatcher = d
                    _of_dispatcher[id(d)] = self
        return self._dispatcher

    @property
    def _numba_type_(self) -> Any:
        return self.dispatcher._numba_type_

    @property
    def targetoptions(self) -> dict[str, Any]:
        return dict(self.dispatcher.targetoptions)

    # --- plain Python ------------------------------------------------------------------------------------------
    @property
    def python(self) -> Callable[..., Any]:
        """The kernel's own source as a Python function whose kernel calls are plain Python too."""
        with _lock:
            if self._python is None:
                f = self.py_func
                g = _python_globals(f.__globals__)  # may set self._python already (a module's kernels share g)
                if self._python is None:
                    self._python = types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__)
            return self._python

    def run_python(self, *args: Any) -> Any:
        # splitmix64 (_ik_kernels._rand) wraps uint64 on purpose, as compiled code does; numpy would warn
        with np.errstate(over="ignore"):
            return self.python(*args)

    # --- a call from Python ------------------------------------------------------------------------------------
    def __call__(self, *args: Any) -> Any:
        if self._swapped and not _interpreted:
            return self._dispatcher(*args)
        if _interpreted:
            return self.run_python(*args)
        return self._call_new(args)

    def _unmatched(self, *args: Any) -> Callable[..., Any]:
        """numba's hook for arguments its dispatcher has no overload for (the dispatcher sits in the module once
        swapped, so calls reach it directly): it returns the callable that numba then calls with the arguments.
        numba's own would compile right there, and a read-only q from a GUI callback would stop that tab for the
        seconds (minutes, for IK) a compile takes; here the call is handled as a first call of a new signature is
        (__call__): loaded from the cache, else run as Python while the worker compiles it. Only the worker, or a
        signature loaded already, gets numba's own."""
        from numba import typeof

        sig = tuple(typeof(a) for a in args)
        if sig in self._ready or threading.current_thread() is _worker:
            return type(self._dispatcher)._compile_for_args(self._dispatcher, *args)
        return lambda *a: self._call_new(a)

    def _call_new(self, args: tuple[Any, ...]) -> Any:
        """A call whose signature may not be compiled yet (module docstring)."""
        if _held:  # the worker has not begun (compile_in_background): no numba yet, and warm.exercise types these
            return self.run_python(*args)
        from numba import typeof

        sig = tuple(typeof(a) for a in args)
        if sig in self._ready:
            return self._dispatcher(*args)
        if threading.current_thread() is _worker:
            _load_or_compile(self, sig)  # the worker may wait: a cache load or a compile
            return self._dispatcher(*args)
        with _lock:
            known = sig in self._waiting
            may_load = not known and _busy == 0  # never wait for the compiler lock while the worker holds it
        if may_load and _maybe_cached(self.dispatcher) and _load_cached(self.dispatcher, sig):
            self._mark(sig)
            return self._dispatcher(*args)
        if not known:
            with _lock:
                self._waiting.add(sig)
            _miss(self, sig)
        return self.run_python(*args)

    def _mark(self, sig: tuple[Any, ...]) -> None:
        with _lock:
            self._ready.add(sig)
            self._waiting.discard(sig)
            if self._waiting or self._swapped:
                return
            self._swapped = True
            module = sys.modules.get(self.module)
            if module is not None and module.__dict__.get(self.name) is self:
                setattr(module, self.name, self._dispatcher)


def _python_globals(g: dict[str, Any]) -> dict[str, Any]:
    """A copy of a kernel module's globals with every kernel (and every module holding kernels) as plain Python; one
    copy a module, made once (kernels of one module call each other through it)."""
    out = _python_modules.get(id(g))
    if out is not None:
        return out
    out = _python_modules[id(g)] = dict(g)
    for name, v in g.items():
        k = _kernel_of(v)
        if k is not None:
            out[name] = k.python
        elif isinstance(v, types.ModuleType) and any(_kernel_of(x) is not None for x in vars(v).values()):
            out[name] = _PythonModule(v)
    return out


def _kernel_of(v: Any) -> Kernel | None:
    """The Kernel v is, or whose dispatcher v is; None for anything else."""
    return v if isinstance(v, Kernel) else _of_dispatcher.get(id(v))


class _PythonModule:
    """A kernel module seen from plain-Python kernels: its kernels as plain Python, everything else as it is."""

    def __init__(self, module: types.ModuleType) -> None:
        self._module = module

    def __getattr__(self, name: str) -> Any:
        v = getattr(self._module, name)
        k = _kernel_of(v)
        return k.python if k is not None else v


@functools.cache
def _called_kernels(func: Callable[..., Any]) -> tuple[Kernel, ...]:
    """The kernels func names: by name in its module, or as an attribute of a kernel module it names."""
    names: set[str] = set()
    codes = [func.__code__]
    while codes:
        code = codes.pop()
        names.update(code.co_names)
        codes.extend(c for c in code.co_consts if isinstance(c, types.CodeType))
    found: list[Kernel] = []
    g = func.__globals__
    for name in names:
        v = g.get(name)
        if isinstance(v, types.ModuleType):
            found.extend(k for k in (_kernel_of(getattr(v, attr, None)) for attr in names) if k is not None)
        elif (k := _kernel_of(v)) is not None:
            found.append(k)
    return tuple(found)


def _sources_digest(func: Callable[..., Any]) -> str:
    """sha256 over the source files of func's module and of every kernel it calls, directly or through others: the
    code numba compiles into func (a called kernel is linked in, an inline one copied)."""
    files: set[str] = set()
    todo, seen = [func], set()
    while todo:
        f = todo.pop()
        if f not in seen:
            seen.add(f)
            files.add(f.__code__.co_filename)
            todo.extend(k.py_func for k in _called_kernels(f))
    return hashlib.sha256("".join(_file_digest(f) for f in sorted(files)).encode()).hexdigest()


@functools.cache
def _file_digest(path: str) -> str:
    with open(path, "rb") as fh:
        return hashlib.sha256(fh.read()).hexdigest()


@functools.cache
def _sources_cache() -> type:
    """numba's FunctionCache, keyed also on _sources_digest. numba keys a cached kernel on its own bytecode, and
    drops a cache file's entries when that kernel's own source file changes; a kernel that calls (or inlines) a kernel
    of another file kept the old copy of it after that file changed, e.g. after a `git pull`."""
    from numba.core.caching import FunctionCache

    class SourcesCache(FunctionCache):
        def __init__(self, py_func: Callable[..., Any], digest: str) -> None:
            super().__init__(py_func)
            self._digest = digest

        def _index_key(self, sig: Any, codegen: Any) -> tuple[Any, ...]:
            return (*super()._index_key(sig, codegen), self._digest)

    return SourcesCache


def _maybe_cached(dispatcher: Any) -> bool:
    """False when numba's cache has no index file for this kernel at all, found without numba's target set-up (~1 s
    of CPU, importing scipy among others) that a load attempt costs the first time."""
    try:
        return os.path.exists(dispatcher._cache._cache_file._index_path)
    except AttributeError:  # another numba's layout: try the load
        return True


def _load_cached(dispatcher: Any, sig: tuple[Any, ...]) -> bool:
    """Load an overload from numba's cache on disk, never compiling: True when it was there (or already loaded)."""
    _install_probe()
    _probe.active = True
    try:
        dispatcher.compile(sig)
        return True
    except _NotCached:
        return False
    finally:
        _probe.active = False


@functools.cache
def _install_probe() -> None:
    from numba.core import event

    class Probe(event.Listener):  # numba announces a compile (after a cache miss) with this event
        def on_start(self, ev: Any) -> None:
            if getattr(_probe, "active", False):
                raise _NotCached

        def on_end(self, ev: Any) -> None:
            pass

    event.register("numba:compile", Probe())


# --- the background worker --------------------------------------------------------------------------------------
def set_background(on: bool) -> bool:
    """on=False: kernels that are not in numba's cache run as plain Python and nothing is compiled (a one-shot command,
    which ends long before a compile would; `pendant warm-up` compiles them). on=True (the default): they are compiled
    in a background thread. Kernels already loaded stay compiled either way. Returns the previous setting."""
    global _background
    was, _background = _background, on
    if on and not was:  # what ran as Python meanwhile (marked waiting, never queued) is compiled now
        with _lock:
            missed = [(k, sig) for k in _kernels for sig in k._waiting]
        for k, sig in missed:
            _miss(k, sig)
    return was


def register_exercise(fn: Callable[[], None]) -> None:
    """fn calls kernels once with the argument types the API uses (warm.exercise first); the worker runs every
    registered fn, in the order registered, before anything else."""
    with _lock:
        if fn not in _exercises:
            _exercises.append(fn)


def compile_in_background(
    after: threading.Event | None = None, timeout: float | None = None, compiler: Sequence[str] | None = None
) -> None:
    """Start loading (or compiling) every kernel on the worker thread now, e.g. when a server starts; callers get
    plain-Python answers meanwhile, and the notice is printed once if something has to be compiled.

    after: the worker begins once this event is set, or timeout [s] has passed (a server: once its first page is
    built). Until then every kernel runs as Python and numba is not even imported: its import and set-up (~1.5 s of
    CPU) would take the interpreter lock from that first page in turns.
    compiler: a command (argv) that compiles every kernel into numba's cache in a process of its own and exits when
    this process's end of its stdin closes (a server passes app/ui/compiler.py's `command()`). It runs
    once, at the first kernel numba's cache lacks, while the worker waits; the worker then loads the kernels from
    the cache. Compiling here holds this interpreter's lock for minutes: a server's slider moves took 50-70 ms
    (p99 200-450 ms) meanwhile, measured 2026-12-17. What the child did not compile (an argument type only this
    process met), or everything when it fails, is compiled here as before."""
    global _compiler
    with _lock:
        if compiler is not None and _worker is None:  # the worker's exercise is what may hand the compile over
            _compiler = list(compiler)
    _submit(None, None if after is None else (after, timeout))


def _begin(after: threading.Event, timeout: float | None) -> None:
    global _held
    try:
        after.wait(timeout)
    finally:
        _held = False


def compile_now() -> None:
    """Load or compile every kernel in the calling thread and return when done (`pendant warm-up`, a Docker build)."""
    global _worker
    with _lock:
        started = _worker is not None
        if not started:
            _worker = threading.current_thread()
    if started:
        wait()
        return
    try:
        _run_exercise()
    finally:
        with _lock:
            _worker = None


def wait() -> None:
    """Block until the worker has nothing left to do (tests and benchmarks; the server never waits)."""
    with _lock:
        if _worker is None or _worker is threading.current_thread():
            return
        done = threading.Event()
        _jobs.put((done.set, False))
    done.wait()


def ready() -> bool:
    """True when every kernel called so far runs compiled and the worker has nothing left to do."""
    with _lock:
        return _busy == 0 and all(not k._waiting for k in _kernels)


def _load_or_compile(kernel: Kernel, sig: tuple[Any, ...]) -> None:
    """On the worker: the overload from numba's cache, else compiled (and saved to the cache)."""
    if sig in kernel._ready:
        return
    if not _load_cached(kernel.dispatcher, sig):
        if _worker is not None and _worker.name == WORKER:
            _notice()
        if not (_compile_in_child() and _load_cached(kernel.dispatcher, sig)):
            kernel.dispatcher.compile(sig)
    kernel._mark(sig)


def _compile_in_child() -> bool:
    """On the worker, at the first cache miss: run the compiler command (compile_in_background) and wait for it.
    True when it ran now and succeeded (the cache holds what it compiled); False when there is none, it ran before
    or it failed (said on stderr), so the caller compiles in this process."""
    global _compiler, _child
    with _lock:
        argv, _compiler = _compiler, None  # once
    if argv is None:
        return False
    try:
        # stdin stays open: the child quits when it closes (this process ended, even by a signal). No stdout (it
        # says when it is done), stderr kept for a failure.
        child = subprocess.Popen(argv, stdin=subprocess.PIPE, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    except OSError as e:
        print(f"Pendant: the kernel compiler did not start ({e}); compiling in this process", file=sys.stderr)
        return False
    _child = child
    assert child.stderr is not None
    err = child.stderr.read().decode(errors="replace").strip()
    code = child.wait()
    _child = None
    if code != 0:
        last = err.splitlines()[-1] if err else ""
        print(f"Pendant: the kernel compiler failed (exit code {code}: {last}); compiling here", file=sys.stderr)
        return False
    return True


@atexit.register
def _stop_child() -> None:
    """A server that ends while its compiler runs takes it along (it would also see its stdin close)."""
    child = _child
    if child is not None and child.poll() is None:
        child.terminate()


def _miss(kernel: Kernel, sig: tuple[Any, ...]) -> None:
    if _background:
        _submit(lambda: _load_or_compile(kernel, sig))


WORKER = "pendant-kernels"


def _submit(job: Callable[[], None] | None, gate: tuple[threading.Event, float | None] | None = None) -> None:
    """Queue a job (None: only start) for the worker; the worker starts with the exercise, once (after the gate, when
    it is started with one: compile_in_background)."""
    global _worker, _busy, _held
    with _lock:
        if _worker is None:
            _worker = threading.Thread(target=_run_worker, name=WORKER, daemon=True)
            if gate is not None:
                _held = True
                _busy += 1
                _jobs.put((functools.partial(_begin, *gate), True))
            _busy += 1
            _jobs.put((_run_exercise_first, True))
            _worker.start()
        if job is not None:
            _busy += 1
            _jobs.put((job, True))


def _run_exercise_first() -> None:
    """The worker's first job: the exercise, whose first cache miss may hand the compiling to the compiler process
    (compile_in_background). An argument type met later, once the cache holds the exercise's, is compiled here: the
    child would find only what the cache has already."""
    global _compiler
    try:
        _run_exercise()
    finally:
        with _lock:
            _compiler = None


def _run_exercise() -> None:
    with _lock:
        todo = list(_exercises)
    for fn in todo:
        fn()


def _run_worker() -> None:
    global _busy
    while True:
        job, counted = _jobs.get()
        try:
            job()
        except Exception as e:  # a kernel that does not compile keeps running as Python; say why
            print(f"Pendant: a kinematics kernel did not compile and keeps running as Python: {e!r}", file=sys.stderr)
        finally:
            if counted:
                with _lock:
                    _busy -= 1


def _notice() -> None:
    global _noticed
    with _lock:
        if _noticed:
            return
        _noticed = True
    print(NOTICE, file=sys.stderr, flush=True)


@contextlib.contextmanager
def interpreted() -> Iterator[None]:
    """Run every kernel as plain Python inside the block (what a first start runs; for short one-shot commands,
    tests and benchmarks)."""
    global _interpreted
    with _lock:
        swapped = [k for k in _kernels if k._swapped]
        for k in swapped:
            module = sys.modules[k.module]
            if module.__dict__.get(k.name) is k._dispatcher:
                setattr(module, k.name, k)
        _interpreted = True
    try:
        yield
    finally:
        with _lock:
            _interpreted = False
            for k in swapped:
                setattr(sys.modules[k.module], k.name, k._dispatcher)
