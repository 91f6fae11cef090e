# expect: wbc: error: {file}:4: stance.width: expected a finite number, got inf
robot: exo12
duration: 1.0
stance: {width: .inf}
