# expect: wbc: error: {file}:4: stance.settle_time: 2000 s of settling and 1 s of scenario at a 0.001 s control period are 2.001e+06 control ticks; a run takes at most 1000000
robot: exo12
duration: 1.0
stance: {settle_time: 2000.0}
