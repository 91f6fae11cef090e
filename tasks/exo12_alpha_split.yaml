# exo12 under the paper's balance control (Huynh, Bidard, Chevallereau) with strategy
# alpha_split: the actuator wrench W_act (eq. 15) is split between the stance legs by the
# coefficients α (eq. 16; β/γ law of §4), τ = Jᵀ (α_i W_act). The same scenario with the other
# strategies: exo12_wrench_qp.yaml, exo12_wbc_qp.yaml.
#
# Pushes: the paper's three (§5), accumulated, at the centre of the phantom.
# Axes: the paper uses x right, y forward; wbc uses x forward, y left:
#   paper [0, 100, 0] N -> world [100, 0, 0];  paper [100, 100, 0] N -> world [100, -100, 0];
#   paper [0, 350, 0] N -> world [350, 0, 0]   (durations 0.15 s, 0.15 s, 0.075 s).
# SCALED by 0.8, as in tasks/paper_scenarios.yaml (see its header for why: at 1.0 push 2 already
# leaves the support polygon on this model; 0.78-0.82 all give the paper's three outcomes: no
# correction, ICP brought back into the stability zone, a step).
name: exo12_alpha_split
robot: exo12
duration: 8.0                 # [s] after settling
control:
  period: 0.001               # 1 kHz [s]
  substeps: 1
stance:
  layout: staggered           # left sole 0.10 m ahead (paper Fig. 6)
  width: 0.22                 # between sole centres [m]
  stagger: 0.10               # [m]
  settle_time: 0.5            # [s]
controller:
  type: balance
  strategy: alpha_split
  icp:
    k_icp: 100.0              # paper [1/s]
    sz_ratio: 0.7             # paper: stability zone = 70 % of the support polygon
    t_s: 0.35                 # machine step time [s] (paper: 1 s, its operator's)
    disturbance: observed     # the COP answers a push at once (README: the disturbance observer)
    step_cop_margin: 0.02     # [m] the COP held through a step 2 cm further inside the support
                              # sole: alpha_split has no contact constraint to keep the foot from
                              # tipping (the QP presets keep 0; README, issue 13)
    swing_reach: true         # the COM is lowered for the swing leg to reach its step (README)
  stepping:
    swing_duration: 0.3       # [s]
pushes:
  - body: phantom
    force: [80.0, 0.0, 0.0]      # paper 100 N forward x 0.8 [N]
    start: 1.0
    duration: 0.15
  - body: phantom
    force: [80.0, -80.0, 0.0]    # paper 100 N right + 100 N forward x 0.8 [N]
    start: 3.0
    duration: 0.15
  - body: phantom
    force: [280.0, 0.0, 0.0]     # paper 350 N forward x 0.8 [N]
    start: 5.0
    duration: 0.075
fall:
  min_base_height: 0.5        # [m] (standing base height 0.88 m)
