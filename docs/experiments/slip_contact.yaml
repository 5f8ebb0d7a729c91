# improved, no path integration for the share of the encoders motion vision did not see the robot follow (over 0.05 rad / 0.01 m), only with another robot within 0.2 m (cognition._followed; wheels slipping against it)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6,
        progress_time_s: 1.0,
        slip_rotation_rad: 0.05, slip_forward_m: 0.01, slip_contact_m: 0.2}
maps: {screen_depth_m: 0.14, screen_beside: true}
