# expect: wbc: error: {file}:4: controller.strategy: 'magic_qp' is not a valid strategy; allowed: alpha_split, wrench_qp, wbc_qp
robot: exo12
duration: 1.0
controller: {type: balance, strategy: magic_qp}
