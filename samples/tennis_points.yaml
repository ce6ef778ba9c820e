# tennis: truth points of frame 0 of a rendered broadcast (fivepoint_sports.synth.clip.make_points_sample('tennis', seed=3));
# camera 'main'; visible named points only, pixels rounded to 0.01.
court: tennis
image_size: [1280, 720]
points:
  left_near_doubles_corner: [1124.26, 634.41]
  left_far_doubles_corner: [130.24, 641.6]
  right_near_doubles_corner: [858.72, 60.16]
  right_far_doubles_corner: [359.4, 60.31]
  left_near_singles_baseline: [1000.85, 635.3]
  left_far_singles_baseline: [256.25, 640.69]
  right_near_singles_baseline: [796.41, 60.18]
  right_far_singles_baseline: [422.37, 60.29]
  left_near_service_line_sideline: [924.53, 420.6]
  left_far_service_line_sideline: [318.44, 423.41]
  right_near_service_line_sideline: [823.22, 135.59]
  right_far_service_line_sideline: [400.67, 136.1]
  left_service_t: [622.59, 422.0]
  right_service_t: [612.48, 135.85]
  left_centre_mark: [630.22, 637.98]
  right_centre_mark: [609.81, 60.24]
  near_net_post_top: [1009.64, 190.88]
  near_net_post_foot: [1004.34, 252.37]
  far_net_post_top: [220.06, 192.37]
  far_net_post_foot: [225.28, 254.41]
  net_centre_top: [616.71, 200.73]
truth: {focal_px: 1986.2517, cam_x: -30.5297, cam_y: 0.4005, cam_z: 11.6479, pan_deg: -1.49393, tilt_deg: 66.04897,
  roll_deg: 0.38324}
