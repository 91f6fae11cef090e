# The default comparison (tasks/campaigns/default.yaml) with the push at the COM's height: the
# same 16 directions and bisection, the force applied 0.345 m below the phantom's centre
# (exo12's COM at the stance), so that it carries no moment about the COM. The ideal LIP of
# the reference curve is a point mass and knows no such moment; a push at the phantom's centre
# also gives the body an angular momentum J h (h = 0.345 m) that the feet must take out again,
# about h / z = 0.41 of the push's own impulse more for them to absorb (README: "How far from
# the LIP, and why"). This campaign measures the controller against the LIP on the LIP's own
# terms.
name: com_push
robot: exo12
presets: ..                   # tasks/, from this file's folder
strategies:
  - {strategy: alpha_split}
  # The QP strategies with DAQP, not their presets' ProxQP: on a robot that is falling, ProxQP
  # calls took up to 1.5 s each even with max_iter (one run of 0.5 s took 112 s); DAQP (an
  # active-set solver for small dense QPs) stays below 35 ms and is deterministic.
  - {strategy: wrench_qp, solver: daqp}
  - {strategy: wbc_qp, solver: daqp}
directions: 16                # θ_k = 2πk/16; 0 forward (+x), 90° left (+y)
push:
  body: phantom
  point: [0.0, 0.0, -0.345]   # body frame [m]: at the COM's height (exo12, stance)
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
