"""Seed FANUC: a 6-axis arm in modified DH (Craig) and the toolbox's teach().

The FANUC of the seed tutorial (../shared/seeds/000), ported line by line from its MATLAB script (the same robot as a
file is robots/fanuc.yaml). Lengths in mm, converted to SI; the GUI shows mm and degrees. teach() blocks until
Ctrl-C; with PENDANT_HEADLESS=1 it returns at once. The last line printed is the final pose as JSON
(tests/test_examples.py checks it).
"""

from __future__ import annotations

import json
from math import pi

import app
from app.kinematics import DHRow, DHTable, Units, fk, robot_from_dh
from app.kinematics.transforms import transl

mm = 1e-3


def main() -> dict[str, list[float]]:
    # link parameters
    d1, d2, d3, d4, d5, d6 = 670 * mm, 0, 0, 1280 * mm, 0, 215 * mm
    a1, a2, a3, a4, a5, a6 = 0, 312 * mm, 1075 * mm, 225 * mm, 0, 0
    alpha1, alpha2, alpha3 = 0 / 180 * pi, -90 / 180 * pi, 0 / 180 * pi
    alpha4, alpha5, alpha6 = -90 / 180 * pi, 90 / 180 * pi, -90 / 180 * pi
    # L(i) = Link([0 d a alpha], 'modified'); L(i).qlim = [-pi, pi]; L(2).offset = -pi/2;
    L = (
        DHRow(0, d1, a1, alpha1, qlim=(-pi, pi), name="J1"),
        DHRow(0, d2, a2, alpha2, qlim=(-pi, pi), offset=-pi / 2, name="J2"),
        DHRow(0, d3, a3, alpha3, qlim=(-pi, pi), name="J3"),
        DHRow(0, d4, a4, alpha4, qlim=(-pi, pi), name="J4"),
        DHRow(0, d5, a5, alpha5, qlim=(-pi, pi), name="J5"),
        DHRow(0, d6, a6, alpha6, qlim=(-pi, pi), name="J6"),
    )
    # FANUC = SerialLink(L(1:6), 'name', 'FANUC'); FANUC.tool = transl(0, 0, 100);
    FANUC = robot_from_dh(
        DHTable("modified", L), name="FANUC", tool=transl(0, 0, 100 * mm), units=Units(length="mm", angle="deg")
    )
    # FANUC.teach();
    view = app.teach(FANUC)

    q = [float(x) for x in view.q]
    tool = [float(x) for x in fk(FANUC, view.q)[:3, 3]]
    view.close()
    return {"q": q, "tool_m": tool}


if __name__ == "__main__":
    print(json.dumps({"example": "12_seed_fanuc_teach", **main()}))
