# expect: wbc: error: {file}:5: pushes[0].body: 'pelvis' is not a body of talos_legs; allowed: base_link, leg_left_1_link, leg_left_2_link, leg_left_3_link, leg_left_4_link, leg_left_5_link, leg_left_6_link, leg_right_1_link, leg_right_2_link, leg_right_3_link, leg_right_4_link, leg_right_5_link, leg_right_6_link
robot: talos_legs
duration: 1.0
pushes:
  - {body: pelvis, force: [50.0, 0.0, 0.0], start: 0.2, duration: 0.1}
