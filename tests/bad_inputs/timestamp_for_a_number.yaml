# expect: wbc: error: {file}:3: duration: expected a number > 0, got the date 2026-01-01
robot: exo12
duration: 2026-01-01
