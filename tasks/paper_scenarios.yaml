# The paper's three pushes (Huynh, Bidard, Chevallereau, §5), applied in sequence ("perturbations
# are accumulated") to exo12 under the paper's balance control with the alpha_split strategy.
#
# Axes: the paper uses x right, y forward; wbc uses x forward, y left. Converted pushes:
#   paper [0, 100, 0] N   (forward)           -> world [100, 0, 0]
#   paper [100, 100, 0] N (right + forward)   -> world [100, -100, 0]
#   paper [0, 350, 0] N   (faster forward)    -> world [350, 0, 0]
# The paper's durations (0.15 s, 0.15 s, 0.075 s), pushes at the centre of the phantom.
#
# SCALED: all three forces are multiplied by one factor, 0.8 (issue 3 allows it when no
# plausible model gives the paper's outcomes with the exact pushes):
#   world [80, 0, 0] N, [80, -80, 0] N, [280, 0, 0] N.
# Why, measured (issue 13; icp.mode: closed_loop below, the plan and alpha law of the README): with
# the exact pushes push 2 takes the ICP out of the SP and exo12 steps (t0 = 3.145 s, right
# support); it steps again on push 3 and ends standing, each foot >= 35 % of the weight (with
# the 4 cm step COP margin; tests/control/test_touchdown_mujoco.py). An ideal LIP of
# this controller keeps push 2 inside the SP (2.3 cm out of the SZ, 1.7 cm inside the SP). The
# MuJoCo effects that take the margin away, each removed alone and then together (pushes x 1.0):
#   nothing removed                                     push 2 leaves the SP (t0 3.145 s)
#   push applied at the COM, not 0.345 m above it       leaves the SP (t0 3.223 s)
#   trunk_priority: false (trunk moment not first)      leaves the SP (t0 3.292 s)
#   cop_margin: 0 (COP allowed on the sole edges)       leaves the SP (t0 3.147 s)
#   any two of the three                                leaves the SP (t0 3.22-3.57 s)
#   all three                                           stays in the SP (3.4 cm out of the SZ),
#                                                       push 3 steps (left support), stands
# so the scale stands for the three together: the pitch the high push causes, the COP authority
# the trunk's moment takes first, and the 1 cm of each sole the COP may not use.
# With the scale: push 1 inside SZ, no correction; push 2 leaves SZ (1.5 cm), stays in SP and is
# brought back to the SZ; push 3 leaves SP, a step with the left leg as support, the robot ends
# standing (no longer a wide plateau: without the 4 cm step COP margin 0.75-0.82 all fell after
# push 3's step; the open_loop controller stood at 0.78-0.82).
# Feet: staggered, left sole 0.10 m ahead of the right (paper Fig. 6: a forward push brings the
# ICP nearer the left foot), sole centres 0.22 m apart laterally.
#
# t_s: the paper's 1 s is its operator's minimal step time. exo12 takes the step itself in
# 0.35 s (weight shift + a 0.3 s swing); with t_s = 1 s eq. (7) extrapolates the ICP ~2 m away.
# After the step the COM is lowered 6.7 cm so that the trailing leg still reaches its foot
# (icp.leg_extension, see wbc/balance/reach.py).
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
    t_s: 0.35             # machine step time (paper: 1 s, operator)
    mode: closed_loop         # step plan and alpha of issue 13 (README)
    step_cop_margin: 0.04   # support-sole COP 4 cm inside during a step [m] (README)
    disturbance: none       # the paper's eq. (10): the COP at the ICP inside the SZ (the presets: observed)
  stepping:
    swing_duration: 0.3
    liftoff_timeout: false  # lift off on the measured unloading only (issue 13)
pushes:
  - body: phantom
    force: [80.0, 0.0, 0.0]      # paper 100 N forward x 0.8
    start: 1.0
    duration: 0.15
  - body: phantom
    force: [80.0, -80.0, 0.0]    # paper 100 N right + 100 N forward x 0.8
    start: 3.0
    duration: 0.15
  - body: phantom
    force: [280.0, 0.0, 0.0]     # paper 350 N forward x 0.8
    start: 5.0
    duration: 0.075
fall:
  min_base_height: 0.5
