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
# Why: with exo12 (83 kg, COM 0.835 m, soles 0.24 x 0.11 m) and this stance, an ideal LIP of the
# paper's controller keeps push 2's ICP only 0.65 cm inside the region the COP can reach (soles
# minus the 1 cm cop_margin); a LIP scan over 70-90 kg, the stance, sole half-length 0.12-0.13 m
# never gave more than ~1.7 cm. In MuJoCo the pushes act 0.345 m above the COM, and answering
# the pitch they cause takes COP authority: at scale 1.0 the ICP leaves the SP on push 2.
# Scales 0.78, 0.80 and 0.82 all give the paper's three outcomes (0.8 = the exact pushes on a
# 104 kg machine): push 1 inside SZ, no correction; push 2 leaves SZ, stays in SP and is brought
# back to the SZ; push 3 leaves SP, a step with the left leg as support, the robot ends standing.
#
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
  stepping:
    swing_duration: 0.3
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
