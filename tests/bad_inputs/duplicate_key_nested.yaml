# expect: wbc: error: {file}:6: stance.width: duplicate key; first defined on line 5
robot: exo12
duration: 1.0
stance:
  width: 0.2
  width: 0.3
