# expect: wbc: error: {file}:4: duration: duplicate key; first defined on line 3
robot: exo12
duration: 1.0
duration: 2.0
