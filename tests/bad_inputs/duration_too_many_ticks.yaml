# expect: wbc: error: {file}:3: duration: 0.5 s of settling and 5000 s of scenario at a 0.001 s control period are 5e+06 control ticks; a run takes at most 1000000
robot: exo12
duration: 5000.0
