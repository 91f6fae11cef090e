# Is survival monotonic in the impulse, on the other robot? tasks/campaigns/monotonic.yaml on
# talos_legs (its presets tasks/talos_legs_<strategy>.yaml, pushed at the pelvis, base_link's
# origin, ~0.40 m above the COM): in each of 16 directions impulses of 5 %, 10 %, ... of this
# robot's ideal LIP limit, until three falls in a row or the LIP limit itself. On 2026-12-15
# (commit cfde514): 574 runs, 231 s wall; no stand–fall–stand direction for any strategy.
name: talos_legs_monotonic
robot: talos_legs
presets: ..
strategies:
  - {strategy: alpha_split}
  - {strategy: wrench_qp, solver: daqp}
  - {strategy: wbc_qp, solver: daqp}
directions: 16
push: {body: base_link, point: [0.0, 0.0, 0.0], start: 0.3, duration: 0.1}
recovery: 2.0
search: sweep
sweep:
  step: 0.05     # of the LIP limit in each direction
  upper: 1.0     # up to the LIP limit ...
  falls: 3       # ... or three falls in a row
