# FANUC-style 6-axis arm from the seed tutorial (../shared/seeds/000): modified DH (Craig) in millimetres.
# MATLAB: Link([0 d a alpha], 'modified') with d = [670 0 0 1280 0 215], a = [0 312 1075 225 0 0],
#         alpha = [0 -90 0 -90 90 -90] deg, L(2).offset = -pi/2, all qlim [-pi, pi], tool transl(0,0,100).
name: FANUC
description: FANUC-style 6-axis arm (seed tutorial), modified DH, mm.
units: {length: mm, angle: deg}
convention: modified
tool: {xyz: [0, 0, 100]}
joints:
  - {name: J1, type: revolute, d: 670, a: 0, alpha: 0, qlim: [-180, 180]}
  - {name: J2, type: revolute, d: 0, a: 312, alpha: -90, offset: -90, qlim: [-180, 180]}
  - {name: J3, type: revolute, d: 0, a: 1075, alpha: 0, qlim: [-180, 180]}
  - {name: J4, type: revolute, d: 1280, a: 225, alpha: -90, qlim: [-180, 180]}
  - {name: J5, type: revolute, d: 0, a: 0, alpha: 90, qlim: [-180, 180]}
  - {name: J6, type: revolute, d: 215, a: 0, alpha: -90, qlim: [-180, 180]}
home: [0, 0, 0, 0, -30, 0]   # wrist bent a little: J5 = 0 is a wrist singularity
color: "#facc15"
