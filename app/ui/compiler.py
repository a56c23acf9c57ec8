"""A server's kernel compiler: the child process that fills numba's cache on a first start (issue #19).

numba holds the interpreter lock while it compiles, for minutes on a fresh install; in the server's own process every
tab's slider move then waited on it (50-70 ms, p99 200-450 ms, measured 2026-12-17 with benchmarks' wire client). The
server hands `command()` to the kernels' background worker (app/kinematics/_jit.py, compile_in_background), which
runs it at the first kernel the cache lacks and then loads everything from the cache; the kernels run as plain
Python meanwhile, as before.
"""

from __future__ import annotations

import os
import sys
import threading
from pathlib import Path


def command() -> list[str]:
    """The compiler's argv: this Python running `main` from the same app package as the server's."""
    root = str(Path(__file__).resolve().parents[2])
    code = f"import sys; sys.path.insert(0, {root!r}); from app.ui.compiler import main; main()"
    return [sys.executable, "-c", code]


def main() -> None:
    """Load or compile every kernel of every floor into numba's cache (what `pendant warm-up` does); exit_with_server
    first. At the lowest CPU priority: the server's tabs and the browser drawing the first page come before it."""
    exit_with_server()
    os.nice(19)
    import app.collision  # noqa: F401  (registers the collision kernels' exercise beside the kinematics')
    from app.kinematics.warm import warm_up

    warm_up()


def exit_with_server() -> None:
    """Exit this process as soon as the server's end of our stdin closes, so a server that stops (or is killed) leaves
    no compile running. The watching thread reads the raw descriptor: a daemon thread blocked in sys.stdin's
    buffered read makes the interpreter abort at its normal exit (SIGABRT, "could not acquire lock for <stdin> at
    interpreter shutdown"), which the server would take for a failed compile."""

    def watch() -> None:
        while os.read(0, 4096):  # b"" at end of file: the server is gone
            pass
        os._exit(0)

    threading.Thread(target=watch, name="pendant-server-watch", daemon=True).start()
