# expect: wbc: error: {file}:7: controller.tasks: no active objective: every task that keeps the robot up has weight 0 (the regularisations alone let it collapse); give one of them a weight > 0; objectives: com, cop, angular_momentum, base_orientation, posture, foot_contact (hard: false)
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  tasks:
    com: {weight: 0}
    cop: {weight: 0}
    angular_momentum: {weight: 0}
    base_orientation: {weight: 0}
    posture: {weight: 0}
    swing_foot: {weight: 0}
