# expect: wbc: error: {file}:3: duration: expected a number > 0, got -1.0
robot: exo12
duration: -1.0
