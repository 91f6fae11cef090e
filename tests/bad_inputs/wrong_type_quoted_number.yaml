# expect: wbc: error: {file}:4: controller.kp: expected a number >= 0, got '800'
robot: exo12
duration: 1.0
controller: {type: joint_pd, kp: "800"}
