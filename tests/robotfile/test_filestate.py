"""filestate.kept_per_file_state: a file test run once per file state."""

from __future__ import annotations

import os
from pathlib import Path

from app.robotfile.filestate import kept_per_file_state


def test_run_again_only_when_the_file_changed(tmp_path: Path) -> None:
    calls: list[tuple[str, int]] = []

    @kept_per_file_state
    def short(path: str, size: int) -> bool:
        calls.append((path, size))
        return size < 4

    f = tmp_path / "a.yaml"
    f.write_text("ab")
    assert short(f) and short(str(f))  # a Path and its str are one file
    assert calls == [(str(f), 2)]
    f.write_text("abcdef")
    os.utime(f, ns=(1, 1))  # a new state even where the clock would give the same mtime
    assert not short(f)
    assert calls == [(str(f), 2), (str(f), 6)]


def test_a_missing_file_is_listed(tmp_path: Path) -> None:
    @kept_per_file_state
    def never(path: str, size: int) -> bool:
        raise AssertionError("not called for a file that cannot be stat'ed")

    assert never(tmp_path / "missing.yaml")
