# expect: wbc: error: {file}:6: controller.icp.t_s: expected a number > 0 and <= 5, got 1000.0
robot: exo12
duration: 1.0
controller:
  type: balance
  icp: {t_s: 1000.0}        # eq. (7): e^(3.4 * 1000) overflows math.exp
