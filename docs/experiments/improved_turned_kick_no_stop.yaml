# improved_no_stop.yaml with MAPS turning blocked kicks (docs/maps_rf.md)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.0524, kick_stop_short: false}
maps: {kick_turn_max_rad: 1.5708}
