# expect: wbc: error: {file}:7: controller.icp.step_limits.min_width: 0.08 m lets a step put the soles over each other (exo12's soles are 0.24 m long and 0.11 m wide); allowed: > 0.11 m
robot: exo12
duration: 1.0
controller:
  type: balance
  icp:
    step_limits: {min_width: 0.08}
