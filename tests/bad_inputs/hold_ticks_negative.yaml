# expect: wbc: error: {file}:6: controller.failure.hold_ticks: expected an integer >= 0, got -1
robot: exo12
duration: 1.0
controller:
  type: balance
  failure: {hold_ticks: -1}
