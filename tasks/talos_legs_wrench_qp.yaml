# talos_legs under the paper's ICP layer with strategy wrench_qp: a small QP distributes the
# actuator wrench W_act (eq. 15) over the stance feet under each foot's contact wrench cone (COP
# inside the sole, friction pyramid, minimum normal force); the paper's α (eq. 16) stays as a
# soft target on each foot's share of the vertical force; torques by the same Jacobian map as
# alpha_split. Same scenario as talos_legs_alpha_split.yaml.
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
# Scale: exo12's pushes (tasks/paper_scenarios.yaml, the paper's x 0.8) times the mass ratio
# 48.7 / 83 kg, for the same change of the COM's velocity: the paper's x 0.47. With the ICP
# disturbance observer (icp.disturbance) every strategy stands through them; without it every
# strategy stepped after push 2 or 3 and fell after a chain of steps.
# Stepping: exo12's step box, step time and swing carried to talos_legs's legs by dynamic
# similarity (wbc/model/leg_geometry.py: lengths x the leg length, 0.705 / 0.840 m, times x the
# square root of the standing COM height, 0.619 / 0.835 m), as printed by
#   python3 -m wbc models talos_legs --stepping-from tasks/exo12_alpha_split.yaml
name: talos_legs_wrench_qp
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
  strategy: wrench_qp
  solver: daqp                # any installed qpsolvers name (proxsuite = proxqp)
  tasks:                      # weights of the QP's cost terms [-]
    # the feet's wrench about the COM tracks W_act; its moment rows 3 x exo12's roll and pitch
    # (README: at 135°, 17.8 N s, the ICP crept out of the SP, the desired COP on its edge)
    wrench: {weight: 1.0, moment_weight: 0.03, yaw_weight: 0.03}
    alpha: {weight: 1.0e-5}                  # vertical-force share of each foot -> the paper's α
    wrench_regularization: {weight: 1.0e-6}  # wrenches near the α-split of eq. 19
  constraints:
    contact_wrench_cone:
      mu: 0.7                 # friction coefficient [-] (> 0)
      n_facets: 4             # facets of the friction pyramid (>= 3)
      f_min: 5.0              # minimum normal force of a stance foot [N]
      yaw_moment: true        # bound the yaw moment too (full wrench cone)
      cop_margin: 0.01        # COP rows on the sole shrunk by this [m]
      min_share: 0.05         # least share of the weight per foot in double support
      shift_cap: true          # weight shift: the lifting foot capped at its α share of F_act,z
                               # (its α row alone left it loaded past the time-out at 135°, 41 N s)
  icp:
    k_icp: 100.0              # paper [1/s]
    sz_ratio: 0.7             # paper: stability zone = 70 % of the support polygon
    t_s: 0.301                # machine step time [s] (paper: 1 s; exo12 0.35 s, by similarity)
    step_limits: {max_forward: 0.378, max_backward: 0.21, min_width: 0.172, max_width: 0.336}  # [m]
    disturbance: observed     # the COP answers a push at once (README: the disturbance observer)
  stepping:
    swing_duration: 0.258     # [s] (exo12: 0.3 s, by similarity)
    shift_time: 0.103         # [s] (exo12: the default 0.12 s)
    swing_height: 0.042       # [m] (exo12: the default 0.05 m)
pushes:
  - body: base_link
    force: [47.0, 0.0, 0.0]      # paper 100 N forward x 0.47 [N]
    start: 1.0
    duration: 0.15
  - body: base_link
    force: [47.0, -47.0, 0.0]    # paper 100 N right + 100 N forward x 0.47 [N]
    start: 3.0
    duration: 0.15
  - body: base_link
    force: [164.5, 0.0, 0.0]     # paper 350 N forward x 0.47 [N]
    start: 5.0
    duration: 0.075
fall:
  min_base_height: 0.6        # [m] (standing base height 1.02 m)
