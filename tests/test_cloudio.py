"""PLY and CSV bytes read back (trimesh, numpy), and atomic_write_bytes."""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest
import trimesh

from app.cloudio import csv_bytes, ply_bytes
from app.robotfile.writer import atomic_write_bytes


def test_ply_round_trip() -> None:
    rng = np.random.default_rng(0)
    p = rng.random((100, 3)).astype(np.float32)
    c = rng.integers(0, 256, (100, 3), dtype=np.uint8)
    pc = trimesh.load(io.BytesIO(ply_bytes(p, c)), file_type="ply")
    assert isinstance(pc, trimesh.PointCloud)
    np.testing.assert_allclose(np.asarray(pc.vertices), p.astype(np.float64), atol=1e-7)
    np.testing.assert_array_equal(pc.colors[:, :3], c)


def test_csv_round_trip() -> None:
    p = np.array([[0.1, -0.2, 0.3], [1.0, 2.0, 3.0]])
    data = csv_bytes(p, np.array([0.5, 1e-8]), "manipulability")
    text = data.decode()
    assert text.splitlines()[0] == "x_m,y_m,z_m,manipulability"
    back = np.loadtxt(io.StringIO(text), delimiter=",", skiprows=1)
    np.testing.assert_allclose(back[:, :3], p, atol=1e-6)
    np.testing.assert_allclose(back[:, 3], [0.5, 1e-8], rtol=1e-5)
    assert csv_bytes(p).decode().splitlines()[0] == "x_m,y_m,z_m"
    with pytest.raises(ValueError):
        csv_bytes(p, np.zeros(3))


def test_atomic_write_bytes(tmp_path: Path) -> None:
    path = tmp_path / "a.bin"
    atomic_write_bytes(path, b"\x00\x01\r\n")
    assert path.read_bytes() == b"\x00\x01\r\n"
    atomic_write_bytes(path, b"new")
    assert path.read_bytes() == b"new"
    with pytest.raises(FileExistsError):
        atomic_write_bytes(path, b"x", overwrite=False)
    assert path.read_bytes() == b"new" and sorted(p.name for p in tmp_path.iterdir()) == ["a.bin"]
