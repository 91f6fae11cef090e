# expect: wbc: error: {file}:8: controller.tasks.base_orient: 'base_orient' is not a task of strategy wbc_qp; allowed tasks: com, cop, angular_momentum, base_orientation, posture, foot_contact, swing_foot, torque_regularization, wrench_regularization, acceleration_regularization
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  tasks:
    base_orient: {weight: 1.0}
