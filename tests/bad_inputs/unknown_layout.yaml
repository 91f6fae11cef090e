# expect: wbc: error: {file}:4: stance.layout: 'diagonal' is not a valid layout; allowed: side_by_side, staggered
robot: exo12
duration: 1.0
stance: {layout: diagonal}
