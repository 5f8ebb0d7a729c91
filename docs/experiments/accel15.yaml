# improved with navigation at 1 m/s and 1.5 m/s^2 (issue 15: the kick error at the hit doubled at playing speeds 1.2-1.8 m/s with 3 m/s^2; docs/results.md "Playing speed")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6, progress_time_s: 1.0, traverse_accel_mps2: 1.5}
maps: {screen_depth_m: 0.14, screen_beside: true}
