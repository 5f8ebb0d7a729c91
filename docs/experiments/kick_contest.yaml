# improved, kicking at 8 deg of aim (the paper's tolerance) instead of 3 while another robot's
# centre is within 0.2 m of the ball (kicking.aligned_tolerance_rad; docs/robot.md, "Kick
# options against contested balls")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6,
        kick_contest_distance_m: 0.2, kick_contest_tolerance_rad: 0.13962634015954636}
maps: {screen_depth_m: 0.14, screen_beside: true}
