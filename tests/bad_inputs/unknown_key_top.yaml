# expect: wbc: error: {file}:4: durration: unknown key; allowed keys: name, robot, duration, control, stance, controller, pushes, fall, log
robot: exo12
duration: 1.0
durration: 2.0
