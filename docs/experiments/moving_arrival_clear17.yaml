# issue 15, moving robots: moving_arrival.yaml with the grid's robot clearance 0.17 m (0.15 m: a robot clipped while ours turns beside it); tried, not kept: efficiency 0.718, contacts ours 6 (30 crossings)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982988, kick_stop_short: true, kick_stop_short_horizon_s: 0.6, prediction_arrival_speed_mps: 0.8, prediction_arrival_slack_s: 0.3, robot_clearance_m: 0.17}
maps: {screen_depth_m: 0.14, screen_beside: true}
