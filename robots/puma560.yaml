# Unimation Puma 560, standard DH in metres, as in Peter Corke's Robotics Toolbox for MATLAB (mdl_puma560.m,
# kinematics after Corke & Armstrong-Helouvry, "A search for consensus among model parameters reported for the
# PUMA 560 robot", ICRA 1994; joint limits after Wang & Chen, IEEE Trans. RA 7(4), 1991).
name: Puma 560
description: Unimation Puma 560 (Robotics Toolbox mdl_puma560), standard DH, m.
units: {length: m, angle: deg}
convention: standard
joints:
  - {name: q1, type: revolute, d: 0, a: 0, alpha: 90, qlim: [-160, 160]}
  - {name: q2, type: revolute, d: 0, a: 0.4318, alpha: 0, qlim: [-45, 225]}
  - {name: q3, type: revolute, d: 0.15005, a: 0.0203, alpha: -90, qlim: [-225, 45]}
  - {name: q4, type: revolute, d: 0.4318, a: 0, alpha: 90, qlim: [-110, 170]}
  - {name: q5, type: revolute, d: 0, a: 0, alpha: -90, qlim: [-100, 100]}
  - {name: q6, type: revolute, d: 0, a: 0, alpha: 0, qlim: [-266, 266]}
home: [0, 45, -180, 0, 45, 0]   # the toolbox's nominal pose qn
poses:
  qr: [0, 90, -90, 0, 0, 0]     # ready, arm up
  qs: [0, 0, -90, 0, 0, 0]      # stretched along x
  # The toolbox's qn is [0 pi/4 pi 0 pi/4 0]; q3 = 180° lies outside its own limit [-225°, 45°], so the same
  # configuration is written with q3 = -180°.
  qn: [0, 45, -180, 0, 45, 0]
color: "#94a3b8"
