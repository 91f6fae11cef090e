# expect: wbc: error: {file}:5: pushes[0].forse: unknown key; allowed keys: body, point, force, start, duration
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, forse: [50, 0, 0], start: 0.2, duration: 0.1}
