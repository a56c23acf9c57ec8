# 4-axis Cartesian robot from the seed tutorial (../shared/seeds/001): modified DH in millimetres.
# MATLAB: L(1) = Link('theta', pi/2, 'a', 0, 'alpha', -pi/2, 'qlim', [0 500], 'modified');   % X
#         L(2) = Link('theta', pi/2, 'a', 0, 'alpha', pi/2, 'qlim', [0 400], 'modified');    % Y
#         L(3) = Link('theta', -pi/2, 'a', 0, 'alpha', -pi/2, 'qlim', [0 300], 'modified');  % Z
#         L(4) = Link('revolute', 'a', 300, 'qlim', [-100 100]*pi/180, 'modified');          % U
# With this table X moves the tool along world +y, Y along +x, Z along z; at q = 0 the tool is at (300, 0, 0).
name: Cartesian
description: 4-axis Cartesian robot (seed tutorial), modified DH, mm. Reach x 300..700, y 0..500, z 0..300.
units: {length: mm, angle: deg}
convention: modified
joints:
  - {name: X, type: prismatic, theta: 90, a: 0, alpha: -90, qlim: [0, 500]}
  - {name: Y, type: prismatic, theta: 90, a: 0, alpha: 90, qlim: [0, 400]}
  - {name: Z, type: prismatic, theta: -90, a: 0, alpha: -90, qlim: [0, 300]}
  - {name: U, type: revolute, d: 0, a: 300, alpha: 0, qlim: [-100, 100]}
home: [0, 0, 0, 0]
poses:
  seed_goal: [300, 200, 150, 45]  # the seed's jtraj target [300, 200, 150, pi/4]
ik_mask: [1, 1, 1, 0, 0, 1]       # position and yaw only: the tool never tilts
color: "#10b981"
