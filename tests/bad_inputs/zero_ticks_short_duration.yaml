# expect: wbc: error: {file}:3: duration: 0.0004 s is shorter than one control period (control.period: 0.001 s): no control tick would run
robot: exo12
duration: 0.0004
