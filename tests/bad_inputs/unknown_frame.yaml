# expect: wbc: error: {file}:8: controller.tasks.base_orientation.frame: 'torso' is not a frame of exo12 fixed to its root body; allowed: root, pelvis, pelvis_center, phantom_fixed, phantom, phantom_center
robot: exo12
duration: 1.0
controller:
  type: balance
  strategy: wbc_qp
  tasks:
    base_orientation: {frame: torso}
