# expect: wbc: error: {file}:4: controller.type: 'mpc' is not a valid type; allowed: joint_pd, balance
robot: exo12
duration: 1.0
controller: {type: mpc}
