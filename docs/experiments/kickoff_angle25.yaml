# improved, our kick-off played 25 deg to the left (kickoff_angle_rad 0.44): the straight one meets
# their robot 1, which the kick-off line-up puts 0.325 m in front of the ball (roboroos_common/kickoff.py);
# 25 deg passes between it and their robot 2 at (0.45, 0.40)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7,
        kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989,
        kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true, kickoff_angle_rad: 0.44}
