# expect: wbc: error: {file}:4: stance.width: exo12 cannot stand with its soles 50 m apart: the stance inverse kinematics finds no configuration
robot: exo12
duration: 1.0
stance: {width: 50.0}
