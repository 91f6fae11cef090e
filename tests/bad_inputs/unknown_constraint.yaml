# expect: wbc: error: {file}:8: controller.constraints.torque_limits: 'torque_limits' is a constraint of strategy wbc_qp, not of wrench_qp; allowed constraints: contact_wrench_cone
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wrench_qp
  constraints:
    torque_limits: {scale: 0.5}
