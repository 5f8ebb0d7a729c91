# shothyst15 plus the wall push (20 deg) and the kicker kept unless another is 0.5 s faster
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
maps: {shot_hysteresis_m: 0.15, wall_push_angle_rad: 0.35, kicker_hysteresis_s: 0.5}
