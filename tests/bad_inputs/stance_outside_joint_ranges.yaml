# expect: wbc: error: {file}:4: stance.width: talos_legs cannot stand with its soles 1 m apart: the stance puts leg_left_2_joint at 0.684 rad, outside its range [-0.524, 0.524] rad
robot: talos_legs
duration: 1.0
stance: {width: 1.0}
