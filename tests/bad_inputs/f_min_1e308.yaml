# expect: wbc: error: {file}:8: controller.constraints.contact_wrench_cone.f_min: 1e+308 is out of range; numbers in a scenario are at most 1e+09 in magnitude
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  constraints:
    contact_wrench_cone: {f_min: 1e308}
