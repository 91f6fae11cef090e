# expect: wbc: error: {file}:4: log.every: expected an integer >= 1, got 0
robot: exo12
duration: 1.0
log: {every: 0}
