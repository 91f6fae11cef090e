# expect: wbc: error: {file}:5: pushes[0].force[0]: 1000000000000.0 is out of range; numbers in a scenario are at most 1e+09 in magnitude
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, force: [1e12, 0, 0], start: 0.2, duration: 0.1}
