# expect: wbc: error: {file}:3: duration: 1e+308 is out of range; numbers in a scenario are at most 1e+09 in magnitude
robot: exo12
duration: 1e308
