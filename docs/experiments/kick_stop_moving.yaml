# improved, with kick_stop_short counting a moving robot at every place its velocity takes it
# within 0.6 s (a kick Traverse lasts about 0.5 s; docs/results.md, "Which hard contacts are left")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true}
