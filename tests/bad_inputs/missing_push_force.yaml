# expect: wbc: error: {file}:5: pushes[0]: missing required key 'force'
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, start: 0.2, duration: 0.1}
