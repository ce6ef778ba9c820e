# volleyball: truth points of frame 0 of a rendered broadcast (fivepoint_sports.synth.clip.make_points_sample('volleyball', seed=3));
# camera 'main'; visible named points only, pixels rounded to 0.01.
court: volleyball
image_size: [1280, 720]
points:
  left_near_corner: [204.03, 393.47]
  left_far_corner: [401.65, 259.28]
  right_near_corner: [1272.58, 488.73]
  right_far_corner: [1136.17, 304.05]
  left_near_attack_line_end: [518.11, 421.47]
  right_near_attack_line_end: [869.56, 452.8]
  right_far_attack_line_end: [869.32, 287.78]
  near_net_top_sideline: [691.26, 298.75]
  far_net_top_sideline: [749.44, 181.87]
  near_net_bottom_sideline: [690.04, 357.25]
  far_net_bottom_sideline: [747.76, 223.2]
  near_antenna_tip: [691.97, 250.57]
  near_antenna_base: [689.76, 357.92]
  far_antenna_tip: [750.94, 147.69]
  far_antenna_base: [747.89, 222.89]
  near_net_post_top: [680.89, 312.28]
  near_net_post_foot: [678.3, 464.31]
  far_net_post_top: [753.96, 168.33]
truth: {focal_px: 1052.1358, cam_x: 2.3432, cam_y: -20.2281, cam_z: 7.7051, pan_deg: 101.38709, tilt_deg: 68.31521,
  roll_deg: 0.1066}
