# expect: wbc: error: {file}:4: stance.width: 0.05 m puts the soles over each other (exo12's soles are 0.24 m long and 0.11 m wide, 0.1 m staggered); allowed: > 0.11 m, or a stagger of at least 0.24 m
robot: exo12
duration: 1.0
stance: {layout: staggered, width: 0.05, stagger: 0.1}
