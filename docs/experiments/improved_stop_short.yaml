# the improved variant of 217f1ff (3 deg written 0.0524 rad): kicks stop short (docs/robot.md)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.0524, kick_stop_short: true}
