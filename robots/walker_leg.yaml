# One leg of the seed's two-leg walking robot (../shared/seeds/000): standard DH in metres.
# MATLAB: leg = SerialLink([0, 0, 0, pi/2; 0, 0, L1, 0; 0, 0, -L2, 0], 'name', 'leg', ...
#           'tool', troty(pi/2)*trotx(-pi/2)*trotz(-pi/2), 'offset', [pi/2 0 -pi/2]);  with L1 = 0.15, L2 = 0.25
name: leg
description: Leg of the seed's walking robot (hip yaw, hip pitch, knee), standard DH, m.
units: {length: m, angle: deg}
convention: standard
tool: [{ry: 90}, {rx: -90}, {rz: -90}]   # troty(pi/2)*trotx(-pi/2)*trotz(-pi/2)
joints:
  - {name: hip_yaw, type: revolute, d: 0, a: 0, alpha: 90, offset: 90}
  - {name: hip, type: revolute, d: 0, a: 0.15, alpha: 0}
  - {name: knee, type: revolute, d: 0, a: -0.25, alpha: 0, offset: -90}
home: [0, 60, -72]               # the seed's pose of leg 1: [0 pi/3 -pi/2.5]
poses:
  stance_front: [0, 60, -72]
  stance_back: [0, 100, -72]     # the seed's pose of leg 2: [0 pi/1.8 -pi/2.5]
ik_mask: [1, 1, 1, 0, 0, 0]      # three joints place the foot, not its orientation
color: "#64748b"
