# Robustness of the three strategies on exo12: the default comparison's campaign (see
# default.yaml) swept along each robustness axis, one axis at a time around the nominal
# condition; the report gives one capture-region plot per axis value. 8 directions to keep it
# to about an hour on 2 cores (14 conditions x 3 strategies x 8 directions, ~6 runs each:
# 2,164 runs in 67 min, measured).
name: robustness
robot: exo12
presets: ..
strategies:
  - {strategy: alpha_split}
  - {strategy: wrench_qp, solver: daqp}
  - {strategy: wbc_qp, solver: daqp}
directions: 8
push: {body: phantom, point: [0.0, 0.0, 0.0], start: 0.3, duration: 0.1}
timing:                # the primer push of push_timing (phantom centre, from push.start)
  direction: 0.0       # [deg] forward
  duration: 0.1        # [s]
  correction: 32.0     # [N s]: every strategy's ICP leaves the SZ, stays in the SP
  step: 40.0           # [N s]: every strategy steps (lift-off ~0.09 s after the primer's start)
  deadline: 1.0        # [s] after the primer's start: the push comes then if no trigger came
recovery: 2.0
bisection: {tolerance: 0.05, upper: 0.6, max_runs: 12}
axes:
  push_body: [pelvis, left_shank]  # phantom centre is the nominal push point
  push_start: [0.05]               # early: 0.05 s after settling (nominal 0.3 s)
  push_timing: [correction, step]  # at the start of a correction / of a step's swing, each
                                   # caused by the primer push below (nominal: quiet stance)
  operator_mass: [0.7, 1.3]        # controller's model: operator mass -30 % / +30 % (COM moves)
  friction: [0.5, 0.3]             # ground μ (the controller still assumes its cone's 0.7)
  noise_q: [0.002]                 # joint-angle noise σ [rad]
  noise_v: [0.05]                  # joint-velocity noise σ [rad/s]
  delay: [1]                       # one control tick between measurement and use
  torque_scale: [0.5]              # motor limits halved
