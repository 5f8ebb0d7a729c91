# issue 15, attack (helper B): the improved variant with the screen at the edge of their defence area (screen_depth_m 0.225, the area's depth): the screen if the rules of the day kept attackers out of the area (docs/results.md, issue 15, "A caveat on the rules")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.225, screen_beside: true}
