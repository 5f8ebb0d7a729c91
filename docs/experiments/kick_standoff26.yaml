# improved with kick_standoff_m 0.26 (a longer run-up) (helper A, issue 15; rejected, docs/robot.md "Kick speed")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_standoff_m: 0.26}
maps: {screen_depth_m: 0.14, screen_beside: true}
