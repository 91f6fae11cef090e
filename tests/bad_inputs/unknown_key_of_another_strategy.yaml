# expect: wbc: error: {file}:7: controller.solver: not used by strategy alpha_split; used by strategy: wrench_qp, wbc_qp
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: alpha_split
  solver: daqp
