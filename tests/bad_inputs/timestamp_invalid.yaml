# expect: wbc: error: {file}:3: duration: cannot read '2026-13-45' as !!timestamp
robot: exo12
duration: 2026-13-45
