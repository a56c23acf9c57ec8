"""Seed SCARA: standard DH with a prismatic joint, teach, a 100-step animation and an animated GIF.

The SCARA of the seed tutorial (../shared/seeds/000), ported line by line from its MATLAB script (the same robot as a
file is robots/scara.yaml). Lengths are written in mm and converted to SI (the Python API is metres and radians); the
GUI shows mm and degrees. The GIF is rendered by the connected browser; with PENDANT_HEADLESS=1 and no browser it is
skipped. The last line printed is the final pose as JSON (tests/test_examples.py checks it).
"""

from __future__ import annotations

import json
from math import pi

import numpy as np

import app
from app.kinematics import DHRow, DHTable, Units, fk, robot_from_dh
from app.kinematics.transforms import transl

mm = 1e-3  # the seed's lengths are millimetres


def main() -> dict[str, list[float]]:
    # DH parameters of each link
    d1, d2, d3 = 0, 86 * mm, -92 * mm
    theta4 = 0  # joint 4 is prismatic: d4 is the variable, theta4 a constant
    a1, a2, a3, a4 = 400 * mm, 250 * mm, 0, 0
    alpha1, alpha2, alpha3, alpha4 = 0 / 180 * pi, 0 / 180 * pi, 180 / 180 * pi, 0 / 180 * pi
    # L(i) = Link([theta d a alpha]); revolute by default; L(2).offset = pi/2; L(4).jointtype = 'P', qlim [0, 180]
    L = (
        DHRow(0, d1, a1, alpha1, qlim=(-pi, pi), name="J1"),
        DHRow(0, d2, a2, alpha2, qlim=(-pi, pi), offset=pi / 2, name="J2"),
        DHRow(0, d3, a3, alpha3, qlim=(-pi, pi), name="J3"),
        DHRow(theta4, 0, a4, alpha4, kind="prismatic", qlim=(0, 180 * mm), name="J4"),
    )
    # Scara = SerialLink(L, 'name', 'Scara'); Scara.base = transl(0, 0, 305); Scara.tool = transl(0, 0, 100);
    Scara = robot_from_dh(
        DHTable("standard", L),
        name="Scara",
        base=transl(0, 0, 305 * mm),
        tool=transl(0, 0, 100 * mm),
        units=Units(length="mm", angle="deg"),
    )
    view = app.show(Scara)  # Scara.teach(): the pendant's sliders, in mm and degrees

    # joint(:, k) = linspace(...): the animation path, 100 steps in joint space (a plain linspace, not a quintic)
    joint = np.column_stack(
        [
            np.linspace(pi / 6, pi / 2, 100),
            np.linspace(0, pi / 4, 100),
            np.linspace(pi / 3, pi / 2, 100),
            np.linspace(0, 160 * mm, 100),
        ]
    )
    view.wait_for_browser(timeout=60)  # headless: no wait
    # for i = 1:length(joint); pause(0.01); Scara.plot(joint(i,:)); ... end
    view.animate(joint, dt=0.05, trail=True)
    # getframe / imwrite(..., 'demo.gif', 'DelayTime', 0.1): one frame a row at 10 frames a second
    view.save_gif("demo.gif", joint, size=(480, 360), fps=10)

    view.serve_forever()  # keep the view up until Ctrl-C (headless: returns at once)
    q = [float(x) for x in view.q]
    tool = [float(x) for x in fk(Scara, view.q)[:3, 3]]
    view.close()
    return {"q": q, "tool_m": tool}


if __name__ == "__main__":
    print(json.dumps({"example": "11_seed_scara_gif", **main()}))
