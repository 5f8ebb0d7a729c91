# today's improved with the goalkeeper stopping short of robots in its path (keeper_stop_short); docs/results.md "The keeper that stops short"
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6, progress_time_s: 1.0, prediction_arrival_speed_mps: 0.8, prediction_arrival_hold_now: true, keeper_stop_short: true}
maps: {screen_depth_m: 0.14, screen_beside: true}
