# improved, with the keeper (not a field robot) kicking a ball within 0.08 m of our defence area
# (traced own goals against paper: a kicker ran into the keeper's clear; planner.py keeper_kick_margin_m)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true, keeper_kick_margin_m: 0.08}
