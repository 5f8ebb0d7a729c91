# the improved variant with the wall push (20 deg) from 25 cm off their end wall
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
maps: {wall_push_angle_rad: 0.35, wall_push_depth_m: 0.25}
