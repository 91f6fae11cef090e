# Is survival monotonic in the impulse? The default comparison (three strategies on exo12,
# 16 directions, one 0.1 s push at the phantom's centre) with a sweep instead of a bisection:
# in each direction impulses of 5 %, 10 %, ... of the ideal LIP's limit, until three falls in a
# row or the LIP limit itself. The report's "stand–fall–stand dirs" column counts the
# directions where a push stood although a smaller one fell; the plots mark such pushes with a
# cross. About 600 runs: ~12 minutes on 2 cores.
name: monotonic
robot: exo12
presets: ..
strategies:
  - {strategy: alpha_split}
  - {strategy: wrench_qp, solver: daqp}
  - {strategy: wbc_qp, solver: daqp}
directions: 16
push: {body: phantom, point: [0.0, 0.0, 0.0], start: 0.3, duration: 0.1}
recovery: 2.0
search: sweep
sweep:
  step: 0.05     # of the LIP limit in each direction
  upper: 1.0     # up to the LIP limit ...
  falls: 3       # ... or three falls in a row
