# exo12's wbc_qp preset as it is, stepping with the ICP adaptation and the capture placement
# (tasks/exo12_wbc_qp.yaml), against the same preset with the paper's open-loop step
# (`stepping: {adaptation: none, placement: clip}`: a campaign entry's `stepping:` replaces only
# the keys it spells out). Everything else is the default campaign's (tasks/campaigns/
# default.yaml); the README ("wbc_qp steps with the ICP") compares the two.
name: stepping
robot: exo12
presets: ..                   # tasks/, from this file's folder
strategies:
  - {strategy: wbc_qp, solver: daqp}
  - {strategy: wbc_qp, solver: daqp, stepping: {adaptation: none, placement: clip}}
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
