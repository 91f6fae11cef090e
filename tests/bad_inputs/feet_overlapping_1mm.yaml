# expect: wbc: error: {file}:4: stance.width: 0.001 m puts the soles over each other (exo12's soles are 0.24 m long and 0.11 m wide); allowed: > 0.11 m, or a stagger of at least 0.24 m
robot: exo12
duration: 1.0
stance: {width: 0.001}
