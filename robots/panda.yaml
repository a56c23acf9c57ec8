# Franka Emika Panda, modified DH (Craig) in metres and radians: Franka's published table ("Robot and interface
# specifications", frankaemika.github.io/docs/control_parameters.html), with the flange at d = 0.107 m beyond joint 7
# as the tool. Joint position limits q_min/q_max and speed limits dq_max are from the same page.
name: Panda
description: Franka Emika Panda (7 joints), modified DH from Franka's documentation, m and rad.
units: {length: m, angle: rad}
convention: modified
tool: {xyz: [0, 0, 0.107]}        # the flange
joints:
  - {name: panda_joint1, type: revolute, d: 0.333, a: 0, alpha: 0, qlim: [-2.8973, 2.8973], qd_max: 2.175}
  - {name: panda_joint2, type: revolute, d: 0, a: 0, alpha: -pi/2, qlim: [-1.7628, 1.7628], qd_max: 2.175}
  - {name: panda_joint3, type: revolute, d: 0.316, a: 0, alpha: pi/2, qlim: [-2.8973, 2.8973], qd_max: 2.175}
  - {name: panda_joint4, type: revolute, d: 0, a: 0.0825, alpha: pi/2, qlim: [-3.0718, -0.0698], qd_max: 2.175}
  - {name: panda_joint5, type: revolute, d: 0.384, a: -0.0825, alpha: -pi/2, qlim: [-2.8973, 2.8973], qd_max: 2.61}
  - {name: panda_joint6, type: revolute, d: 0, a: 0, alpha: pi/2, qlim: [-0.0175, 3.7525], qd_max: 2.61}
  - {name: panda_joint7, type: revolute, d: 0, a: 0.088, alpha: pi/2, qlim: [-2.8973, 2.8973], qd_max: 2.61}
home: [0, -0.3, 0, -2.2, 0, 2.0, pi/4]   # robotics-toolbox-python's ready pose qr; q = 0 is outside joint 4's limits
color: "#e5e7eb"
