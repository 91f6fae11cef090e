# exo12 under the paper's ICP layer with strategy wrench_qp: a small QP distributes the
# actuator wrench W_act (eq. 15) over the stance feet under each foot's contact wrench cone (COP
# inside the sole, friction pyramid, minimum normal force); the paper's α (eq. 16) stays as a
# soft target on each foot's share of the vertical force; torques by the same Jacobian map as
# alpha_split. Same scenario as exo12_alpha_split.yaml.
#
# Pushes: the paper's three (§5), accumulated, at the centre of the phantom.
# Axes: the paper uses x right, y forward; wbc uses x forward, y left:
#   paper [0, 100, 0] N -> world [100, 0, 0];  paper [100, 100, 0] N -> world [100, -100, 0];
#   paper [0, 350, 0] N -> world [350, 0, 0]   (durations 0.15 s, 0.15 s, 0.075 s).
# SCALED by 0.8, as in tasks/paper_scenarios.yaml (see its header for why: at 1.0 push 2 already
# leaves the support polygon on this model; 0.78-0.82 all give the paper's three outcomes: no
# correction, ICP brought back into the stability zone, a step).
name: exo12_wrench_qp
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
  strategy: wrench_qp
  solver: daqp                # any installed qpsolvers name (proxsuite = proxqp)
  tasks:                      # weights of the QP's cost terms [-]
    # total foot wrench about the COM tracks W_act; the yaw row heavier than roll and pitch
    # (README: at 180°, 42 N s, the base yawed 28° in the swing as the Caron yaw rows bound)
    wrench: {weight: 1.0, moment_weight: 0.01, yaw_weight: 0.3}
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
    t_s: 0.35                 # machine step time [s] (paper: 1 s, its operator's)
    disturbance: observed     # the COP answers a push at once (README: the disturbance observer)
    step_cop: follow          # a step's COP: the support sole's point nearest the ICP now (README)
  stepping:
    swing_duration: 0.3       # [s]
    placement: capture        # the support whose step captures eq. (7)'s ICP deeper (README:
                              # at 337.5° the nearest foot is a tie that sent the ICP sideways)
    touchdown: height         # landed at the swing's end once the sole is down, loaded or not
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
