# expect: wbc: error: {file}:5: pushes[0].duration: expected a number > 0, got 0
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, force: [50, 0, 0], start: 0.2, duration: 0}
