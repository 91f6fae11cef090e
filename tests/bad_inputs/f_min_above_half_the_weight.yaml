# expect: wbc: error: {file}:8: controller.constraints.contact_wrench_cone.f_min: 500 N on each foot of a double stance is more than exo12's weight (814.2 N) between the two; allowed: <= 407.1 N
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wrench_qp
  constraints:
    contact_wrench_cone: {f_min: 500.0}
