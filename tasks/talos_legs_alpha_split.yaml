# talos_legs under the paper's balance control (Huynh, Bidard, Chevallereau) with strategy
# alpha_split: the actuator wrench W_act (eq. 15) is split between the stance legs by the
# coefficients α (eq. 16; β/γ law of §4), τ = Jᵀ (α_i W_act). The same scenario with the other
# strategies: talos_legs_wrench_qp.yaml, talos_legs_wbc_qp.yaml.
#
# Robot: talos_legs (Talos's legs and pelvis, 48.7 kg, from example-robot-data) instead of exo12
# (83 kg). Stance: soles 0.20 m apart, left sole 0.08 m ahead. A fall: the base (1.02 m high
# standing) below 0.6 m (~60 %).
#
# Pushes: the paper's three (§5), accumulated, at the pelvis (base_link origin, ~0.40 m above
# the COM).
# Axes: the paper uses x right, y forward; wbc uses x forward, y left:
#   paper [0, 100, 0] N -> world [100, 0, 0];  paper [100, 100, 0] N -> world [100, -100, 0];
#   paper [0, 350, 0] N -> world [350, 0, 0]   (durations 0.15 s, 0.15 s, 0.075 s).
# SCALED by 0.20. The mass-equivalent of exo12's 0.8 (tasks/paper_scenarios.yaml) is 0.47
# (x 48.7 / 83, the same COM velocity change). Without the ICP disturbance observer
# (icp.disturbance), push 2 or 3 at 0.47 made every strategy step, and the robot fell after a
# chain of steps. With it, as set here, all three strategies stand at 0.47 (alpha_split and
# wrench_qp with no step, wbc_qp with one after push 3). But wbc_qp's trailing foot, left with
# 23 of 476 N after that step, slides: the friction ratio is within μ on 97.3 % of the
# double-support ticks, against the 99.9 % tests/control/test_strategies_mujoco.py asks. So
# these presets stay at 0.20, where all three strategies correct push 3 inside the support
# polygon. Stepping still uses exo12's step box and timing.
name: talos_legs_alpha_split
robot: talos_legs
duration: 8.0                 # [s] after settling
control:
  period: 0.001               # 1 kHz [s]
  substeps: 1
stance:
  layout: staggered           # left sole 0.08 m ahead
  width: 0.2                  # between sole centres [m]
  stagger: 0.08               # [m]
  settle_time: 0.5            # [s]
controller:
  type: balance
  strategy: alpha_split
  icp:
    k_icp: 100.0              # paper [1/s]
    sz_ratio: 0.7             # paper: stability zone = 70 % of the support polygon
    t_s: 0.35                 # machine step time [s] (paper: 1 s, its operator's)
    disturbance: observed     # the COP answers a push at once (README: the disturbance observer)
  stepping:
    swing_duration: 0.3       # [s]
pushes:
  - body: base_link
    force: [20.0, 0.0, 0.0]      # paper 100 N forward x 0.20 [N]
    start: 1.0
    duration: 0.15
  - body: base_link
    force: [20.0, -20.0, 0.0]    # paper 100 N right + 100 N forward x 0.20 [N]
    start: 3.0
    duration: 0.15
  - body: base_link
    force: [70.0, 0.0, 0.0]      # paper 350 N forward x 0.20 [N]
    start: 5.0
    duration: 0.075
fall:
  min_base_height: 0.6        # [m] (standing base height 1.02 m)
