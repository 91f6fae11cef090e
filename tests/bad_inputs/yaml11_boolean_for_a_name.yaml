# expect: wbc: error: {file}:2: robot: expected a non-empty string, got false
robot: no
duration: 1.0
