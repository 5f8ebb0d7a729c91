# improved with MAPS turning a blocked kick by up to 45 deg (kick_turn_max_rad, docs/maps_rf.md):
# against the paper team 58 of 92 of our kicks in 7 traced matches met one of their field robots
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true, kick_turn_max_rad: 0.7853981633974483}
