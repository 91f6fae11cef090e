# expect: wbc: error: {file}:4: stance: expected a mapping, got 0.2
robot: exo12
duration: 1.0
stance: 0.2
