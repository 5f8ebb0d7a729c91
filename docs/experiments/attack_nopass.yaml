# the improved variant, never passing (a pass needs 10 m of clearance)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
maps: {pass_clearance_m: 10.0}
