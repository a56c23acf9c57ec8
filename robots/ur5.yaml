# Universal Robots UR5 (CB-series), standard DH in metres: Universal Robots' published table ("DH parameters for
# calculations of kinematics and dynamics", universal-robots.com support article), alpha = [pi/2 0 0 pi/2 -pi/2 0].
# Every joint turns ±360°.
name: UR5
description: Universal Robots UR5, standard DH from the manufacturer's table, m.
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: shoulder_pan, type: revolute, d: 0.089159, a: 0, alpha: 90, qlim: [-360, 360]}
  - {name: shoulder_lift, type: revolute, d: 0, a: -0.425, alpha: 0, qlim: [-360, 360]}
  - {name: elbow, type: revolute, d: 0, a: -0.39225, alpha: 0, qlim: [-360, 360]}
  - {name: wrist_1, type: revolute, d: 0.10915, a: 0, alpha: 90, qlim: [-360, 360]}
  - {name: wrist_2, type: revolute, d: 0.09465, a: 0, alpha: -90, qlim: [-360, 360]}
  - {name: wrist_3, type: revolute, d: 0.0823, a: 0, alpha: 0, qlim: [-360, 360]}
home: [0, -90, 90, -90, -90, 0]   # elbow up, tool pointing down; q = 0 (arm stretched out) is singular
color: "#38bdf8"
