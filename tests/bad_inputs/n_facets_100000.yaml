# expect: wbc: error: {file}:8: controller.constraints.contact_wrench_cone.n_facets: expected an integer >= 3 and <= 32, got 100000
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  constraints:
    contact_wrench_cone: {n_facets: 100000}
