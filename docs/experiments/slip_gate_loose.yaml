# improved, no path integration for a packet whose vision motion differs from the encoders' by more than 0.1 rad / 0.02 m (cognition._slipping; wheels slipping)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6,
        progress_time_s: 1.0,
        slip_rotation_rad: 0.1, slip_forward_m: 0.02}
maps: {screen_depth_m: 0.14, screen_beside: true}
