# expect: wbc: error: {file}:6: controller.icp.k_icp: 5000 1/s times control.period 0.001 s is 5 > 1: the sampled ICP feedback overshoots every tick; allowed: k_icp <= 1000 1/s at this period
robot: exo12
duration: 1.0
controller:
  type: balance
  icp: {k_icp: 5000.0}
