# expect: wbc: error: {file}:4: recursive YAML alias
robot: exo12
duration: 1.0
pushes: &p
  - *p
