# vision_node defaults (roboroos_vision/vision_node.py, VisionNodeConfig). No random source.
vision_node:
  ros__parameters:
    dark_threshold: 40.0            # average RGB at nominal light: cover below, markers above
    min_neighbours: 6               # dark neighbours (of 8) a cover pixel needs
    smoothing_px: 3                 # masks also threshold the mean of this box (1: pixels only)
    min_region_area_px: 80
    max_region_area_px: 420         # one robot; up to 3x for touching robots
    min_region_width_px: 7.0
    marker_min_area_px: 6
    marker_max_area_px: 60
    team_appearance: roboroos       # our markers (appearance.APPEARANCES): roboroos | roboroos_b
    opponent_appearance: scripted   # scripted (blue, centre marker) | roboroos | roboroos_b
    separation_tolerance_px: 0.8
    subpixel: true
    adaptive_light: true
    search_radius_px: 20.0
    max_speed_mps: 2.5
    lost_after_frames: 5
    guess_lost_opponents: true
    odometry_drift_mps: 0.1         # a lost robot's dead-reckoning error grows this fast (m/s)
    ambiguity_distance_m: 0.16
    release_distance_m: 0.22
    track_opponents: true
    use_odometry: true
    odometry_timeout_s: 0.2
    use_kickoff_formation: true     # name tracks by roboroos_common.kickoff; restart at kickoffs
    camera_rate_hz: 25.0            # frame_number = camera periods counted from the capture stamps
    buffer_slots: 2
    max_future_stamp_s: 0.25        # images stamped further ahead of the wall clock are refused
    stats_period_s: 10.0
