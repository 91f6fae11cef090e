# expect: wbc: error: {file}:5: pushes[0].body: 'backpack' is not a body of exo12; allowed: pelvis, phantom, left_hip_flex_link, left_hip_abd_link, left_thigh, left_shank, left_ankle_link, left_foot, right_hip_flex_link, right_hip_abd_link, right_thigh, right_shank, right_ankle_link, right_foot
robot: exo12
duration: 1.0
pushes:
  - {body: backpack, force: [50, 0, 0], start: 0.2, duration: 0.1}
