# expect: wbc: error: {file}:4: stance.width: expected a number > 0, got true
robot: exo12
duration: 1.0
stance: {width: yes}
