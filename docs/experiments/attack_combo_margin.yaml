# attack_combo with the corner wall push's kick point 5 cm further off the side wall
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
maps: {screen_depth_m: 0.14, screen_beside: true, wall_push_angle_rad: 0.35, wall_push_corner: true, shot_hysteresis_m: 0.05, wall_push_corner_margin_m: 0.05}
