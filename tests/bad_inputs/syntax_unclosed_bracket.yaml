# expect: wbc: error: {file}:5: YAML syntax error: expected ',' or '}', but got '<stream end>'
robot: exo12
duration: 1.0
pushes: [{body: pelvis, force: [1, 0, 0]
