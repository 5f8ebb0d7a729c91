# the improved variant as it was at 174705a (2026-12-24, eleventh session), before it drew a mover where ours would meet it (prediction_arrival_speed_mps, prediction_arrival_hold_now): the baseline of docs/results.md "A mover drawn where we meet it, and where it is"
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6, progress_time_s: 1.0}
maps: {screen_depth_m: 0.14, screen_beside: true}
