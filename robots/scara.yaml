# SCARA from the seed tutorial (../shared/seeds/000): standard DH in millimetres.
# MATLAB: L(1)=Link([0 0 400 0]); L(2)=Link([0 86 250 0]); L(2).offset=pi/2; L(3)=Link([0 -92 0 pi]);
#         L(4)=Link([0 0 0 0]); L(4).jointtype='P'; L(4).qlim=[0,180]; base transl(0,0,305), tool transl(0,0,100).
name: SCARA
description: 4-axis SCARA (seed tutorial), standard DH, mm. Stretched (singular) at J2 = ±90°.
units: {length: mm, angle: deg}
convention: standard
base: {xyz: [0, 0, 305]}
tool: {xyz: [0, 0, 100]}
joints:
  - {name: J1, type: revolute, d: 0, a: 400, alpha: 0, qlim: [-180, 180]}
  - {name: J2, type: revolute, d: 86, a: 250, alpha: 0, offset: 90, qlim: [-180, 180]}
  - {name: J3, type: revolute, d: -92, a: 0, alpha: 180, qlim: [-180, 180]}
  - {name: J4, type: prismatic, theta: 0, a: 0, alpha: 0, qlim: [0, 180]}
home: [0, 0, 0, 0]            # elbow bent 90° by J2's offset: away from the stretched singularity
poses:
  seed_start: [30, 0, 60, 0]  # the seed's GIF animation: linspace from here ...
  seed_end: [90, 45, 90, 160] # ... to here in 100 steps
ik_mask: [1, 1, 1, 0, 0, 1]   # x, y, z and yaw: a SCARA cannot tilt its tool
color: "#3b82f6"
