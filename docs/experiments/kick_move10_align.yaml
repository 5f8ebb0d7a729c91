# improved with kick_run_in_m 0.10 and kick_run_in_align: a robot on the kick line up to 0.10 m behind the kick zone kicks from there, at the speed it drives at if aimed, else after an Align there (helper A, issue 15; docs/robot.md "Kick speed")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6, kick_run_in_m: 0.10, kick_run_in_align: true}
maps: {screen_depth_m: 0.14, screen_beside: true}
