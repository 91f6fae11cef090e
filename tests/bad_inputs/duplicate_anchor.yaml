# expect: wbc: error: {file}:5: YAML syntax error: found duplicate anchor 'x' (first defined on line 4)
robot: exo12
duration: 1.0
a: &x 1
b: &x 2
