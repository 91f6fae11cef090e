# talos_legs under the paper's ICP layer with strategy wbc_qp: a task-space inverse-dynamics QP
# (joint accelerations, contact wrenches, torques) with the floating-base dynamics, the feet's
# contact wrench cones and the torque limits; the layer's desired COM acceleration (eq. 11 and
# the height PD) and desired COP are tasks. Same scenario as talos_legs_alpha_split.yaml.
#
# Every task and constraint is spelt out with its default value so that each knob is visible;
# omit any of them to keep its default; a weight of 0 turns a task off. priority: weighted
# solves one QP (the weights set the trade-offs, task priorities are ignored); strict solves one
# QP per priority level (0 first), each keeping the optimum of the levels above. Gains are
# acceleration gains: kp [1/s²], kd [1/s].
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
name: talos_legs_wbc_qp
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
  strategy: wbc_qp
  solver: daqp                # any installed qpsolvers name (proxsuite = proxqp)
  priority: weighted          # weighted | strict
  tasks:
    # COM acceleration from the ICP layer (no gains: the layer gives the reference)
    com: {weight: 100.0, priority: 0}
    # total ground COP at the layer's desired COP. Weight 30, exo12's 1: the residual is
    # f_z (p - p_d) [N m], so the same trade-off against the COM task [m/s²] asks
    # (83 / 48.7)² = 2.9 times exo12's weight on this lighter robot, and 30 stood more than 1
    # in all 16 directions of tasks/campaigns/talos_legs.yaml (region 18 -> 24 % of the LIP's)
    cop: {weight: 30.0, priority: 1}
    # dL/dt = -kd L (centroidal angular momentum)
    angular_momentum: {weight: 1.0, priority: 1, kd: 10.0}
    # keep a body upright; frame: a frame of the robot model, null = the root body
    base_orientation: {weight: 10.0, priority: 1, kp: 100.0, kd: 20.0, frame: null}
    # joints towards the stance posture
    posture: {weight: 0.1, priority: 2, kp: 50.0, kd: 10.0}
    # stance feet do not move; hard: as an equality constraint (weight, priority unused)
    foot_contact: {weight: 1.0e4, priority: 0, kp: 0.0, kd: 20.0, hard: true}
    # swing foot follows the step planner's trajectory
    swing_foot: {weight: 100.0, priority: 0, kp: 400.0, kd: 40.0, kp_rot: 400.0, kd_rot: 40.0}
    torque_regularization: {weight: 1.0e-5, priority: 2}
    wrench_regularization: {weight: 1.0e-5, priority: 2}
    acceleration_regularization: {weight: 1.0e-5, priority: 2}
  constraints:
    contact_wrench_cone:
      mu: 0.7                 # friction coefficient [-] (> 0)
      n_facets: 4             # facets of the friction pyramid (>= 3)
      f_min: 5.0              # minimum normal force of a stance foot [N]
      yaw_moment: true        # bound the yaw moment too (full wrench cone)
      cop_margin: 0.01        # COP rows on the sole shrunk by this [m]
      min_share: 0.05         # least share of the weight per foot in double support
      shift_cap: true          # weight shift: the lifting foot capped at its α share of F_act,z
                               # (exo12, default campaign: 27.0 -> 28.2 N s at 135°, 44.8 -> 46.4 at 180°,
                               # 43.5 -> 48.5 at 202.5°, no direction worse)
    torque_limits:
      enabled: true
      scale: 1.0              # fraction of the model's torque limits, in (0, 1]
    joint_acceleration_limits:
      enabled: false
      max: 500.0              # [rad/s²]
  icp:
    k_icp: 100.0              # paper [1/s]
    sz_ratio: 0.7             # paper: stability zone = 70 % of the support polygon
    t_s: 0.301                # machine step time [s] (paper: 1 s; exo12 0.35 s, by similarity)
    step_limits: {max_forward: 0.378, max_backward: 0.21, min_width: 0.172, max_width: 0.336}  # [m]
    disturbance: observed     # the COP answers a push at once (README: the disturbance observer)
    momentum: centroidal      # the ICP includes the spin a push above the COM gives (README)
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
