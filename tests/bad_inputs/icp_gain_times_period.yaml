# expect: wbc: error: {file}:4: control.period: 0.01 s times controller.icp.k_icp 300 1/s is 3 > 1: the sampled ICP feedback overshoots every tick; allowed: control.period <= 0.00333333 s for this gain
robot: exo12
duration: 1.0
control: {period: 0.01}
controller:
  type: balance
  icp: {k_icp: 300.0}
