# expect: wbc: error: {file}:7: controller.tasks: no active objective: every task that keeps the robot up has weight 0 (the regularisations alone let it collapse); give one of them a weight > 0; objectives: wrench, alpha
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wrench_qp
  tasks:
    wrench: {weight: 0}
    alpha: {weight: 0.0}
