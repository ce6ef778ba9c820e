# soccer: truth points of frame 0 of a rendered broadcast (fivepoint_sports.synth.clip.make_points_sample('soccer', seed=3));
# camera 'main'; visible named points only, pixels rounded to 0.01.
court: soccer
image_size: [1280, 720]
points:
  left_far_corner: [509.3, 225.3]
  centre_spot: [1250.09, 400.55]
  near_centre_circle_halfway: [1232.98, 454.92]
  far_centre_circle_halfway: [1263.55, 357.79]
  left_far_corner_arc_touchline: [520.92, 226.07]
  left_far_corner_arc_goal_line: [503.12, 226.91]
  left_near_goal_area_goal_line: [93.19, 333.31]
  left_far_goal_area_goal_line: [309.67, 277.12]
  left_near_goal_area_corner: [182.78, 342.88]
  left_far_goal_area_corner: [388.6, 283.79]
  left_far_penalty_area_goal_line: [408.37, 251.5]
  left_near_penalty_area_corner: [228.86, 420.05]
  left_far_penalty_area_corner: [641.56, 269.05]
  left_near_penalty_arc_end: [402.64, 356.46]
  left_far_penalty_arc_end: [546.77, 303.73]
  left_penalty_mark: [387.6, 319.24]
  left_near_goal_post_top: [163.9, 267.47]
  left_far_goal_post_top: [251.03, 248.26]
  left_near_goal_post_foot: [166.58, 314.26]
  left_far_goal_post_foot: [253.03, 291.82]
truth: {focal_px: 1652.7358, cam_x: 3.2693, cam_y: -70.718, cam_z: 16.1326, pan_deg: 113.45297, tilt_deg: 77.5918,
  roll_deg: 0.30676}
