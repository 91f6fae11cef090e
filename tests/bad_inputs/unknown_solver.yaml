# expect: wbc: error: {file}:7: controller.solver: 'cplex' is not an installed QP solver; installed solvers: {installed_solvers}, proxsuite (alias of proxqp)
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  solver: cplex
