# expect: wbc: error: {file}:2: robot: 'exo13' is not a robot; allowed: exo12, talos_legs
robot: exo13
duration: 1.0
