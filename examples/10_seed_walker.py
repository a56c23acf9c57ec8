"""Seed walker: two DH legs with their own bases, a body box, z pointing down, and the gait loop.

The two-leg walking robot of the seed tutorial (../shared/seeds/000), ported line by line from its MATLAB script; the
same scene as a file is robots/walker.yaml. Run it and open the printed URL; with PENDANT_HEADLESS=1 it runs through
without a browser. The last line printed is the final pose as JSON (tests/test_examples.py checks it).
"""

from __future__ import annotations

import json
from math import pi

import numpy as np

import app
from app.kinematics import DHRow, DHTable, robot_from_dh
from app.kinematics.transforms import transl, trotx, troty, trotz


def main() -> list[list[float]]:
    # leg length
    L1, L2 = 0.15, 0.25
    # form a leg: leg = SerialLink([0, 0, 0, pi/2; 0, 0, L1, 0; 0, 0, -L2, 0], 'name', 'leg', 'base', eye(4,4), ...
    #   'tool', troty(pi/2)*trotx(-pi/2)*trotz(-pi/2), 'offset', [pi/2 0 -pi/2]);      rows are (theta, d, a, alpha)
    leg = robot_from_dh(
        DHTable(
            "standard",
            (
                DHRow(0, 0, 0, pi / 2, offset=pi / 2, name="hip_yaw"),
                DHRow(0, 0, L1, 0, offset=0, name="hip"),
                DHRow(0, 0, -L2, 0, offset=-pi / 2, name="knee"),
            ),
        ),
        name="leg",
        base=np.eye(4),
        tool=troty(pi / 2) @ trotx(-pi / 2) @ trotz(-pi / 2),
    )
    # body wide and length
    W, L = 0.2, 0.2  # noqa: F841  (L: the seed defines it too, unused there as well)
    # legs(1) = SerialLink(leg, 'name', 'leg1', 'base', transl(0, 0, -0.05)*trotz(pi/2));
    # legs(2) = SerialLink(leg, 'name', 'leg2', 'base', transl(0, -W, -0.05)*trotz(pi/2));
    legs = [
        leg.replace(name="leg1", base=transl(0, 0, -0.05) @ trotz(pi / 2)),
        leg.replace(name="leg2", base=transl(0, -W, -0.05) @ trotz(pi / 2)),
    ]
    # clf; set(gca, 'Zdir', 'reverse'): one view of both legs, z positive downward
    view = app.show(legs, up=(0, 0, -1), name="Walker")
    # legs(1).plot([0 pi/3 -pi/2.5]); legs(2).plot([0 pi/1.8 -pi/2.5]);
    view.q = [[0, pi / 3, -pi / 2.5], [0, pi / 1.8, -pi / 2.5]]
    # plotcube([0.1 0.2 -0.12], [-0.05 -0.2 0], 1, [1 1 0]);   (edges, origin, alpha, colour)
    view.add_box(edges=[0.1, 0.2, -0.12], corner=[-0.05, -0.2, 0], opacity=1, color=[1, 1, 0], name="body")

    view.wait_for_browser(timeout=60)  # give a browser a minute to open the URL (headless: no wait)
    # for i = 0.01:0.02:0.4
    for i in np.arange(0.01, 0.4, 0.02):  # 0.01, 0.03, ..., 0.39 as MATLAB's colon
        # legs(1).plot([0 pi/3+i -pi/2.5-i]); legs(2).plot([0 pi/1.8-i -pi/2.5+i]);
        view.q = [[0, pi / 3 + i, -pi / 2.5 - i], [0, pi / 1.8 - i, -pi / 2.5 + i]]
        view.pause(0.1)  # MATLAB's plot takes about this long to draw a frame
    # end

    view.serve_forever()  # keep the view up until Ctrl-C (headless: returns at once)
    q = [[float(x) for x in qi] for qi in view.q]
    view.close()
    return q


if __name__ == "__main__":
    print(json.dumps({"example": "10_seed_walker", "q": main()}))
