# basketball: truth points of frame 0 of a rendered broadcast (fivepoint_sports.synth.clip.make_points_sample('basketball', seed=3));
# camera 'main'; visible named points only, pixels rounded to 0.01.
court: basketball
image_size: [1280, 720]
points:
  near_centre_line_sideline: [986.39, 699.9]
  far_centre_line_sideline: [1032.98, 227.22]
  near_centre_circle_centre_line: [1010.67, 453.54]
  far_centre_circle_centre_line: [1020.87, 350.07]
  left_near_lane_endline: [166.37, 358.57]
  left_near_lane_corner: [485.13, 402.9]
  left_far_lane_corner: [577.33, 282.24]
  left_near_free_throw_line_end: [499.35, 384.29]
  left_far_free_throw_line_end: [566.62, 296.24]
  left_near_three_point_endline: [10.25, 485.23]
  left_far_three_point_endline: [387.21, 179.4]
  left_near_three_point_arc_end: [193.69, 516.0]
  left_far_three_point_arc_end: [514.01, 192.25]
  left_near_backboard_bottom: [254.07, 174.31]
  left_far_backboard_bottom: [304.11, 140.45]
  left_near_backboard_top: [246.08, 114.08]
  left_far_backboard_top: [297.56, 83.22]
  left_rim_centre: [298.48, 150.53]
truth: {focal_px: 1441.5547, cam_x: -0.3631, cam_y: -21.2493, cam_z: 11.3565, pan_deg: 105.64509, tilt_deg: 62.40606,
  roll_deg: -0.09836}
