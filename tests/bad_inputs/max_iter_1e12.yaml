# expect: wbc: error: {file}:7: controller.failure.max_iter: 1000000000000 is out of range; numbers in a scenario are at most 1e+09 in magnitude
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  failure: {max_iter: 1000000000000}
