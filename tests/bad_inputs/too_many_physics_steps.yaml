# expect: wbc: error: {file}:4: control.substeps: 100 physics steps in each of 2.005e+05 control ticks (duration and settling) are 2.005e+07 physics steps; a run takes at most 10000000
robot: exo12
duration: 200.0
control: {substeps: 100}
