# expect: wbc: error: {file}:4: controller.ki: unknown key; allowed keys: type, kp, kd, gravity_compensation
robot: exo12
duration: 1.0
controller: {type: joint_pd, kp: 800, ki: 3}
