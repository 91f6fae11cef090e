# The default comparison (tasks/campaigns/default.yaml) with the ICP layer's disturbance
# observer off (`icp.disturbance: none`): the paper's eq. (10), whose COP stays at the ICP
# inside the stability zone, instead of the presets' observer (wbc/balance/disturbance.py),
# whose COP answers a push at once. Everything else is the default campaign's; the README
# compares the two.
name: no_observer
robot: exo12
presets: ..                   # tasks/, from this file's folder
strategies:
  - {strategy: alpha_split, icp: {disturbance: none}}
  # The QP strategies with DAQP, not their presets' ProxQP: on a robot that is falling, ProxQP
  # calls took up to 1.5 s each even with max_iter (one run of 0.5 s took 112 s); DAQP (an
  # active-set solver for small dense QPs) stays below 35 ms and is deterministic.
  - {strategy: wrench_qp, solver: daqp, icp: {disturbance: none}}
  - {strategy: wbc_qp, solver: daqp, icp: {disturbance: none}}
directions: 16                # θ_k = 2πk/16; 0 forward (+x), 90° left (+y)
push:
  body: phantom
  point: [0.0, 0.0, 0.0]      # body frame [m]
  start: 0.3                  # after settling, quiet stance [s]
  duration: 0.1               # [s]; the force is J / duration
recovery: 2.0                 # [s] after the push to come to rest, else the run counts as fallen
outcome:
  rest_speed: 0.1             # stood: at rest (COM < 0.1 m/s, ICP in the SP, double support) ...
  rest_hold: 0.1              # ... for 0.1 s [s]
  fall_tilt: 45.0             # fell: base tilted more than 45° (or the plant's own criteria) [deg]
  max_iter: 1000              # every QP solver call bounded (deterministic, unlike a time limit)
bisection:
  tolerance: 0.05             # final bracket hi - lo <= 5 % of hi
  upper: 0.6                  # first bracket [0, 0.6 x LIP limit] (doubled if it stands)
  max_runs: 12
