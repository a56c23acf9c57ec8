# The seed's SCARA animation (../shared/seeds/000) as a teach program: a plain linspace in joint space from
# [30°, 0°, 60°, 0] to [90°, 45°, 90°, 160 mm] (MATLAB: q = [linspace(...)...] over 100 steps, saved as a GIF).
# `pendant traj robots/scara.yaml robots/scara_seed.program.yaml --steps 100 --csv seed.csv` gives the same 100 rows.
program: seed move
robot: scara.yaml
units: {length: mm, angle: deg}
start: seed_start
waypoints:
  - {name: seed_start, q: [30, 0, 60, 0]}
  - {name: seed_end, q: [90, 45, 90, 160]}
moves:
  - MoveJ: {to: seed_end, profile: linear, duration: 2}
