# the shot point kept while open unless another is 5 cm clearer
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
maps: {shot_hysteresis_m: 0.05}
