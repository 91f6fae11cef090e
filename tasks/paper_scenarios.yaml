# The paper's three pushes (Huynh, Bidard, Chevallereau, §5), applied in sequence ("perturbations
# are accumulated") to exo12 under the paper's balance control with the alpha_split strategy.
#
# Axes: the paper uses x right, y forward; wbc uses x forward, y left. Converted pushes:
#   paper [0, 100, 0] N   (forward)           -> world [100, 0, 0]
#   paper [100, 100, 0] N (right + forward)   -> world [100, -100, 0]
#   paper [0, 350, 0] N   (faster forward)    -> world [350, 0, 0]
# Exact forces and durations of the paper; pushes at the centre of the phantom.
#
# Feet: staggered, left sole 0.10 m ahead of the right (paper Fig. 6: a forward push brings the
# ICP nearer the left foot), sole centres 0.22 m apart laterally. A LIP simulation of the paper's
# controller with this stance and exo12's 83 kg / 0.835 m COM gives the paper's three outcomes
# (push 1 inside SZ; push 2 leaves SZ, stays 1.5 cm inside SP, returns; push 3 leaves SP).
#
# t_s: the paper's 1 s is its operator's minimal step time. exo12 takes the step itself, in
# about 0.4 s (weight shift + swing); with t_s = 1 s eq. (7) extrapolates the ICP ~2 m away.
#
# Status (see README): the robot ends standing after all three pushes; push 1 gives the paper's
# outcome (inside SZ, no correction). Push 2: an ideal LIP of the same controller keeps the ICP
# 1.6 cm inside the SP, i.e. only 0.65 cm inside the region the COP can reach (soles minus the
# 1 cm cop_margin). In MuJoCo the ICP ends about 1 cm further out, on that region's edge, and
# drifts out of the SP: the pushes act at the phantom's centre, 0.345 m above the COM, and the
# trunk moment that answers them takes COP authority. The robot takes two steps and recovers;
# from that wider stance push 3 stays inside the SP and is corrected without a step.
name: paper_scenarios
robot: exo12
duration: 8.0
control:
  period: 0.001
  substeps: 1
stance:
  layout: staggered
  width: 0.22
  stagger: 0.10
  settle_time: 0.5
controller:
  type: balance
  strategy: alpha_split
  icp:
    k_icp: 100.0          # paper
    sz_ratio: 0.7         # paper: 70 % (linear scale about the SP centroid)
    t_s: 0.4              # machine step time (paper: 1 s, operator)
pushes:
  - body: phantom
    force: [100.0, 0.0, 0.0]
    start: 1.0
    duration: 0.15
  - body: phantom
    force: [100.0, -100.0, 0.0]
    start: 3.0
    duration: 0.15
  - body: phantom
    force: [350.0, 0.0, 0.0]
    start: 5.0
    duration: 0.075
fall:
  min_base_height: 0.5
