# improved, with the kick's ball moved on by its velocity over the frame age while it rolls
# (kicking.ball_now; docs/robot.md, "Kick options against contested balls")
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6,
        kick_ball_age_compensation: true}
maps: {screen_depth_m: 0.14, screen_beside: true}
