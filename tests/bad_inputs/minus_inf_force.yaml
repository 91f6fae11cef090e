# expect: wbc: error: {file}:5: pushes[0].force[0]: expected a finite number, got -inf
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, force: [-.inf, 0, 0], start: 0.2, duration: 0.1}
