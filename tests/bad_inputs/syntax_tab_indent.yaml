# expect: wbc: error: {file}:5: YAML syntax error: found character '\t' that cannot start any token
robot: exo12
duration: 1.0
stance:
	width: 0.2
