# expect: wbc: error: {file}:3: duration: expected a finite number, got nan
robot: exo12
duration: .nan
