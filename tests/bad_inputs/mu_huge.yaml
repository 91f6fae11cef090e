# expect: wbc: error: {file}:8: controller.constraints.contact_wrench_cone.mu: expected a number > 0 and <= 2, got 1000000.0
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wrench_qp
  constraints:
    contact_wrench_cone: {mu: 1e6}
