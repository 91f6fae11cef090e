# expect: wbc: error: {file}:6: controller.icp.g: expected a number > 0 and <= 30, got 98100.0
robot: exo12
duration: 1.0
controller:
  type: balance
  icp: {g: 98100.0}
