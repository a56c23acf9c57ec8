"""`pendant workspace`: statistics as JSON in file units, the cloud written atomically as PLY or CSV."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import trimesh

from app.cli import main
from app.kinematics import workspace
from app.robotfile import load_robot

ROBOTS = Path(__file__).resolve().parents[2] / "robots"


def run_json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict[str, Any]:
    assert main(["workspace", *argv]) == 0
    return json.loads(capsys.readouterr().out)


def test_stats_in_file_units(capsys: pytest.CaptureFixture[str]) -> None:
    out = run_json(capsys, str(ROBOTS / "scara.yaml"), "--samples", "5000", "--seed", "3")
    robot = load_robot(ROBOTS / "scara.yaml")
    assert out["units"]["length"] == "mm" and out["n_points"] == 5000 and out["seed"] == 3
    cloud = workspace(robot, 5000, seed=3)
    mm = np.asarray(cloud.points, dtype=np.float64) / robot.units.length_scale
    np.testing.assert_allclose(out["bbox_min"], mm.min(axis=0), rtol=1e-6)
    np.testing.assert_allclose(out["bbox_max"], mm.max(axis=0), rtol=1e-6)
    # the volume in mm³ is the same number as in m³
    assert out["volume_mm3"] == pytest.approx(out["volume_m3"] * 1e9)
    assert out["volume_method"] == "voxel occupancy" and out["volume_error_m3"] >= 0


def test_resolution_in_file_units(capsys: pytest.CaptureFixture[str]) -> None:
    out = run_json(capsys, str(ROBOTS / "scara.yaml"), "--samples", "2000", "--resolution", "25")
    assert out["resolution"] == pytest.approx(25.0)
    assert out["volume_m3"] == pytest.approx(out["occupied_voxels"] * 0.025**3)


def test_grid_method_reports_counts(capsys: pytest.CaptureFixture[str]) -> None:
    out = run_json(capsys, str(ROBOTS / "scara.yaml"), "--samples", "1000", "--method", "grid")
    assert out["grid_counts"] is not None and int(np.prod(out["grid_counts"])) == out["n_points"] <= 1000


def test_ply_loads_back(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "cloud.ply"
    out = run_json(capsys, str(ROBOTS / "puma560.yaml"), "--samples", "3000", "--out", str(path))
    assert out["out"] == str(path)
    pc = trimesh.load(path)
    assert isinstance(pc, trimesh.PointCloud)
    robot = load_robot(ROBOTS / "puma560.yaml")
    assert isinstance(pc, trimesh.PointCloud) and pc.vertices.shape == (3000, 3)
    np.testing.assert_allclose(pc.vertices, workspace(robot, 3000).points, atol=1e-6)  # metres
    assert pc.colors.shape == (3000, 4)
    assert not list(tmp_path.glob(".*.tmp"))  # the atomic write left no temporary file


def test_csv_rows_and_header(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "cloud.csv"
    run_json(capsys, str(ROBOTS / "scara.yaml"), "--samples", "1500", "--value", "limit_distance", "--out", str(path))
    lines = path.read_text().splitlines()
    assert lines[0] == "x_m,y_m,z_m,limit_distance"
    assert len(lines) == 1501
    data = np.loadtxt(path, delimiter=",", skiprows=1)
    assert data.shape == (1500, 4)
    assert np.all((data[:, 3] >= 0) & (data[:, 3] <= 0.5))


def test_scene_needs_robot_name(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["workspace", str(ROBOTS / "walker.yaml"), "--samples", "100"]) == 1
    assert "--robot" in capsys.readouterr().err
    out = run_json(capsys, str(ROBOTS / "walker.yaml"), "--samples", "100", "--robot", "leg2")
    assert out["robot"] == "leg2"


@pytest.mark.parametrize(
    "argv",
    [
        ["--samples", "0"],
        ["--resolution", "-1"],
        ["--resolution", "nan"],
        ["--out", "cloud.txt"],
    ],
)
def test_bad_arguments(argv: list[str], capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    assert main(["workspace", str(ROBOTS / "scara.yaml"), *argv]) == 1
    assert "pendant workspace:" in capsys.readouterr().err
