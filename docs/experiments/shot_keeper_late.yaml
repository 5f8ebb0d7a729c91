# issue 15, attack (helper B): the improved variant with the keeper-late shot (MAPS shot_ball_speed_mps, docs/maps_rf.md "Keeper-late shot"): the shot goes where their keeper, held by a robot beside its line, arrives after a 0.85 m/s ball
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true, kick_stop_short_horizon_s: 0.6}
maps: {screen_depth_m: 0.14, screen_beside: true, shot_ball_speed_mps: 0.85}
