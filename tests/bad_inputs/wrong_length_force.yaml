# expect: wbc: error: {file}:5: pushes[0].force: expected a list of 3 numbers, got [50, 0]
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, force: [50, 0], start: 0.2, duration: 0.1}
