# expect: wbc: error: {file}:4: control.period: 0.008 s is longer than the scenario's duration 0.005 s: no control tick would run
robot: exo12
duration: 0.005
control: {period: 0.008}
