# expect: wbc: error: {file}:5: pushes[0].start: push window [0.95, 1.05] s ends after the scenario duration 1 s
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, force: [50, 0, 0], start: 0.95, duration: 0.1}
