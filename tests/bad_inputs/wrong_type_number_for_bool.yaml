# expect: wbc: error: {file}:4: controller.gravity_compensation: expected true or false, got 1
robot: exo12
duration: 1.0
controller: {gravity_compensation: 1}
