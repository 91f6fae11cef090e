# expect: wbc: error: {file}:4: YAML syntax error: found undefined alias 'nowhere'
robot: exo12
duration: 1.0
stance: *nowhere
