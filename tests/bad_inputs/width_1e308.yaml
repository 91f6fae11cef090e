# expect: wbc: error: {file}:4: stance.width: 1e+308 is out of range; numbers in a scenario are at most 1e+09 in magnitude
robot: exo12
duration: 1.0
stance: {width: 1e308}
