# The default comparison on the other robot: the three strategies on talos_legs (Talos's legs
# and pelvis from example-robot-data, 48.7 kg, no upper body), each from its shipped preset
# (tasks/talos_legs_<strategy>.yaml, its pushes replaced by the campaign's), pushed once at the
# pelvis (base_link origin, ~0.40 m above the COM) from 16 directions; in each direction the
# largest impulse survived, by bisection to 5 %, against the ideal LIP's limit for this robot.
name: talos_legs
robot: talos_legs
presets: ..
strategies:
  - {strategy: alpha_split}
  - {strategy: wrench_qp, solver: daqp}
  - {strategy: wbc_qp, solver: daqp}
directions: 16
push:
  body: base_link
  point: [0.0, 0.0, 0.0]      # body frame [m]
  start: 0.3                  # after settling, quiet stance [s]
  duration: 0.1               # [s]
recovery: 2.0
outcome:
  fall_tilt: 45.0
  max_iter: 1000
bisection:
  tolerance: 0.05
  upper: 0.6
  max_runs: 12
