# improved, the keeper blocking (not clearing) a ball coming at our goal faster than 0.2 m/s
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6,
        keeper_block_speed_mps: 0.2}
maps: {screen_depth_m: 0.14, screen_beside: true}
