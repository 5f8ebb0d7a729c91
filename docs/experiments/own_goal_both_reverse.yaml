# improved with both own-goal keeper options (return clearance 0.15 m, spin clearance 0.13 m) and the existing keeper_reverse_return (goalkeeper.py)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6,
        keeper_return_clearance_m: 0.15, keeper_spin_clearance_m: 0.13,
        keeper_reverse_return: true}
maps: {screen_depth_m: 0.14, screen_beside: true}
