# expect: wbc: error: {file}:8: controller.constraints.contact_wrench_cone.cop_margin: 0.06 m leaves no sole (exo12's soles are 0.24 m long and 0.11 m wide); allowed: < 0.055 m
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  constraints:
    contact_wrench_cone: {cop_margin: 0.06}
