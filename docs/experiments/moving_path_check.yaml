# issue 15, moving robots: the improved variant plus the path check of motion_check (docs/robot.md)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982988, kick_stop_short: true, path_check_horizon_s: 0.6, path_check_clearance_m: 0.19, path_check_margin_s: 0.1}
