# wall push (20 deg); shots need 30 cm of clearance, so from their half the ball nearly always goes to their end wall 45 cm beside the goal centre; no passes
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
maps: {wall_push_angle_rad: 0.35, corner_y_m: 0.45, shot_clearance_m: 0.3, pass_clearance_m: 10.0}
