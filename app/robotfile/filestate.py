"""A test of a file kept per file state: the server's watcher lists its folders four times a second, and the picker
asks of each file whether to list it; the answer is computed again only when the file changed."""

from __future__ import annotations

import functools
import os
from collections.abc import Callable

Test = Callable[[str | os.PathLike[str]], bool]


def kept_per_file_state(test: Callable[[str, int], bool]) -> Test:
    """test(path, size [bytes]) as a function of a path, run again only when the file's (mtime, size) changed
    (4,096 file states kept). A path that cannot be stat'ed gives True: the picker lists it, so that its error is
    shown when it is opened."""

    @functools.lru_cache(maxsize=4096)
    def at(path: str, mtime_ns: int, size: int) -> bool:
        return test(path, size)

    @functools.wraps(test)
    def kept(path: str | os.PathLike[str]) -> bool:
        try:
            st = os.stat(path)
        except OSError:
            return True
        return at(os.fspath(path), st.st_mtime_ns, st.st_size)

    return kept
