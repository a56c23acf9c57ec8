"""The served robot files: one picker key per file, even when two served folders hold files of the same name (the
Docker image serves its baked-in robots/ and the /data volume side by side)."""

from __future__ import annotations

import shutil
from pathlib import Path

from app.ui.library import Library
from app.ui.scene import PALETTE

from .conftest import ROBOTS


def test_same_name_in_two_roots_gets_two_keys(tmp_path: Path) -> None:
    baked, data = tmp_path / "robots", tmp_path / "data"
    baked.mkdir()
    data.mkdir()
    shutil.copy(ROBOTS / "scara.yaml", baked / "scara.yaml")
    shutil.copy(ROBOTS / "fanuc.yaml", data / "scara.yaml")  # the user's own file, under a baked-in name
    lib = Library.from_paths([baked, data])
    assert lib.keys() == ["data/scara.yaml", "scara.yaml"]
    mine, baked_entry = lib.get("data/scara.yaml"), lib.get("scara.yaml")
    assert mine is not None and baked_entry is not None
    assert mine.path == data / "scara.yaml" and baked_entry.path == baked / "scara.yaml"
    assert mine.scene is not None and mine.scene.robots[0].robot.n == 6  # the FANUC copy
    assert baked_entry.scene is not None and baked_entry.scene.robots[0].robot.n == 4
    # neither hides the other nor takes turns with it: a scan with nothing edited changes nothing
    assert lib.scan() == [] and lib.scan() == []
    assert lib.entry_at(data / "scara.yaml") is mine and lib.entry_at(baked / "scara.yaml") is baked_entry


def test_a_key_that_moves_to_another_file_is_reloaded(tmp_path: Path) -> None:
    baked, data = tmp_path / "robots", tmp_path / "data"
    baked.mkdir()
    data.mkdir()
    shutil.copy(ROBOTS / "scara.yaml", baked / "scara.yaml")
    shutil.copy(ROBOTS / "fanuc.yaml", data / "scara.yaml")
    lib = Library.from_paths([baked, data])
    (baked / "scara.yaml").unlink()  # the plain key now belongs to the user's file
    changed = lib.scan()
    entry = lib.get("scara.yaml")
    assert entry is not None and entry.path == data / "scara.yaml" and entry in changed
    assert entry.scene is not None and entry.scene.robots[0].robot.n == 6
    assert lib.keys() == ["scara.yaml"]


def test_urdf_meshes_are_read_in_the_background_once_released() -> None:
    """Loading a URDF does not read its meshes (trimesh, seconds for a big robot, issue #19): the reader thread waits
    for release() (a server's first page) or `hold` seconds, then lists the missing meshes and tells the listeners."""
    lib = Library.from_paths([ROBOTS / "desk_arm"], hold=600.0)
    heard: list[str] = []
    lib.on_change(lambda e: heard.append(e.key))
    key = "urdf/desk_arm.urdf"
    entry = lib.get(key)
    assert entry is not None and entry.scene is not None and entry.error is None
    assert lib.meshes.nbytes == 0 and heard == []  # held: nothing read yet
    assert lib.wait_meshes(60)  # releases the reader, then waits for it
    assert lib.meshes.nbytes > 0 and heard == [key] and entry.warnings == ()
    before = lib.meshes.nbytes
    assert lib.meshes.robot(str(entry.path), entry.scene.robots[0].robot.color or PALETTE[0]).meshes
    assert lib.meshes.nbytes == before  # what a tab draws was encoded by the reader already


def test_a_ros_package_folder_lists_its_robots_not_its_other_yaml(tmp_path: Path) -> None:
    # franka_ros's franka_description holds robots/panda/joint_limits.yaml (a mapping of joint names),
    # robots/common/inertial.yaml and rosdoc.yaml (a list); a cloned repository has .github/workflows/*.yml, whose
    # `name` is one of a robot file's keys
    pkg = tmp_path / "franka_description"
    files = {
        "robots/panda/joint_limits.yaml": "joint1:\n  limit: {lower: -2.9, upper: 2.9}\n",
        "robots/common/inertial.yaml": "link0:\n  mass: 2.9\n",
        "rosdoc.yaml": "- builder: doxygen\n  output_dir: c++\n",
        ".github/workflows/ci.yml": "name: CI\non: [push]\njobs: {}\n",
        "robots/arm.yaml": (ROBOTS / "scara.yaml").read_text(),
        "robots/cell.yaml": "robots:\n  - {file: arm.yaml}\n",
        "robots/draft.yaml": "name: my arm\nunits: {length: mm, angle: deg}\n",  # joints still to be written
        "robots/typo.yaml": "name: [unclosed\n",  # listed, so that its error is shown
        "robots/empty.yaml": "",
    }
    for rel, text in files.items():
        (pkg / rel).parent.mkdir(parents=True, exist_ok=True)
        (pkg / rel).write_text(text)
    lib = Library.from_paths([pkg])
    assert lib.keys() == ["robots/arm.yaml", "robots/cell.yaml", "robots/draft.yaml", "robots/empty.yaml",
                          "robots/typo.yaml"]  # fmt: skip
    arm, typo = lib.get("robots/arm.yaml"), lib.get("robots/typo.yaml")
    assert arm is not None and arm.scene is not None and typo is not None and typo.scene is None
    # a file that becomes a robot file is listed at the next scan (the test is kept per file state)
    (pkg / "robots/common/inertial.yaml").write_text((ROBOTS / "fanuc.yaml").read_text())
    lib.scan()
    assert "robots/common/inertial.yaml" in lib.keys()
