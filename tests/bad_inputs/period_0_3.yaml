# expect: wbc: error: {file}:4: control.period: expected a number > 0 and <= 0.01, got 0.3
robot: exo12
duration: 1.0
control: {period: 0.3, substeps: 30}
