# exo12 under the paper's ICP layer with strategy wbc_qp: a task-space inverse-dynamics QP
# (joint accelerations, contact wrenches, torques) with the floating-base dynamics, the feet's
# contact wrench cones and the torque limits; the layer's desired COM acceleration (eq. 11 and
# the height PD) and desired COP are tasks. Same scenario as exo12_alpha_split.yaml.
#
# Every task and constraint is spelt out with its default value so that each knob is visible;
# omit any of them to keep its default; a weight of 0 turns a task off. priority: weighted
# solves one QP (the weights set the trade-offs, task priorities are ignored); strict solves one
# QP per priority level (0 first), each keeping the optimum of the levels above. Gains are
# acceleration gains: kp [1/s²], kd [1/s].
#
# Pushes: the paper's three (§5), accumulated, at the centre of the phantom.
# Axes: the paper uses x right, y forward; wbc uses x forward, y left:
#   paper [0, 100, 0] N -> world [100, 0, 0];  paper [100, 100, 0] N -> world [100, -100, 0];
#   paper [0, 350, 0] N -> world [350, 0, 0]   (durations 0.15 s, 0.15 s, 0.075 s).
# SCALED by 0.8, as in tasks/paper_scenarios.yaml (see its header for why: at 1.0 push 2 already
# leaves the support polygon on this model; 0.78-0.82 all give the paper's three outcomes: no
# correction, ICP brought back into the stability zone, a step). This preset, whose ICP includes
# the body's angular momentum (icp.momentum: centroidal), stands through push 3 without a step
# (README: "The ICP with the body's spin").
name: exo12_wbc_qp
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
  strategy: wbc_qp
  solver: daqp                # any installed qpsolvers name (proxsuite = proxqp)
  priority: weighted          # weighted | strict
  tasks:
    # COM acceleration from the ICP layer (no gains: the layer gives the reference). Weight
    # 1000, 10 x the default, so that it outweighs the swing foot's 100: measured on the
    # default campaign 38 -> 40 % of the LIP's region and on the sweep 37 -> 41 %, no
    # direction worse by either (README)
    com: {weight: 1000.0, priority: 0}
    # total ground COP at the layer's desired COP
    cop: {weight: 1.0, priority: 1}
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
                               # (default campaign: 27.0 -> 28.2 N s at 135°, 44.8 -> 46.4 at 180°,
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
    t_s: 0.35                 # machine step time [s] (paper: 1 s, its operator's)
    disturbance: observed     # the COP answers a push at once (README: the disturbance observer)
    momentum: centroidal      # the ICP includes the spin a push above the COM gives (README)
    step_cop: follow          # a step's COP: the support sole's point nearest the ICP now (README)
  stepping:
    swing_duration: 0.3       # [s]
    adaptation: icp           # the step follows the measured ICP during the swing (README)
    placement: capture        # a clipped step lands where it captures the ICP (README)
    shift_time: 0.06          # [s] the weight-shift ramp (default 0.12; README)
    touchdown: height         # a sole low at the swing's end has landed, loaded or not (README)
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
