# improved, with our field robots' GOTO cells kept 0.15 m (not 0.03) beyond our defence area:
# traced own goals against paper were shots deflected by a team-mate 0.1-0.2 m in front of it
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true, defence_margin_m: 0.15}
