# issue 15, attack (helper B): the improved variant with the screen standing down while the ball is within 0.40 m of its point (MAPS screen_release_m, docs/maps_rf.md "Screen"): in 10 matches 31 of 189 shots stopped at one of ours, most at the screen, the ball still in front of their goal 11.7 s a match
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true, screen_release_m: 0.40}
