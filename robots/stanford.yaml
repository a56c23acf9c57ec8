# Stanford (Scheinman) arm, standard DH in metres, as in the Robotics Toolbox for MATLAB (mdl_stanford.m; kinematics
# from "Modelling, Trajectory calculation and Servoing of a computer controlled arm", Stanford AIM-177, fig. 2.3).
# Limits as in mdl_stanford.m: ±170° (joint 5 ±90°) from Dobrotin & Scheinman (IJCAI 1973); the prismatic joint 3
# strokes 12 to 50 inches ([12 12+38] * 0.0254 m, the toolbox's estimate from the 38 in rack).
name: Stanford arm
description: Stanford (Scheinman) arm with a prismatic third joint (Robotics Toolbox mdl_stanford), standard DH, m.
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: q1, type: revolute, d: 0.412, a: 0, alpha: -90, qlim: [-170, 170]}
  - {name: q2, type: revolute, d: 0.154, a: 0, alpha: 90, qlim: [-170, 170]}
  - {name: q3, type: prismatic, theta: -90, a: 0, alpha: 0, qlim: [0.3048, 1.27]}
  - {name: q4, type: revolute, d: 0, a: 0, alpha: -90, qlim: [-170, 170]}
  - {name: q5, type: revolute, d: 0, a: 0, alpha: 90, qlim: [-90, 90]}
  - {name: q6, type: revolute, d: 0.263, a: 0, alpha: 0, qlim: [-170, 170]}
home: [0, 45, 0.5, 0, 45, 0]
color: "#f97316"
