# expect: wbc: error: {file}:4: control.substeps: expected an integer >= 1 and <= 100, got 1000000000.0
robot: exo12
duration: 1.0
control: {substeps: 1e9}
