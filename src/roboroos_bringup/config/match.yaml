# The default match of `make match` / scripts/match.py. `match:` holds the run's own settings;
# `nodes:` each node's parameters in its own names (a parameter not listed takes the node's
# default, from its config dataclass). scripts/match.py --help lists the flags that override
# them (roboroos_bringup/match_config.py, FLAGS).
match:
  seed: 1                      # given to every node that has a `seed` parameter
  startup_timeout_s: 60.0      # the graph must be up by then, or the match exits non-zero
  record_images: false         # camera images in the MCAP file (6 MB/s)
  video_rate_hz: 25.0          # camera frames a second in camera.mp4

nodes:
  # 50 Hz ground truth is plenty for the 25 Hz camera, the referee and the opponents, and joint
  # states at 25 Hz for vision's swap guard: both halve what their subscribers spend on them
  # (docs/results.md, CPU budget)
  sim:       {package: roboroos_sim, executable: sim_node,
              params: {scenario: kickoff, ground_truth_rate_hz: 50.0, joint_state_rate_hz: 25.0}}
  camera:    {package: roboroos_sim, executable: camera_node,
              params: {lighting_profile: nominal}}
  referee:   {package: roboroos_sim, executable: referee_node,
              params: {half_length_s: 60.0, halves: 2}}
  opponents: {package: roboroos_sim, executable: opponents_node,
              params: {strategy: chaser}}
  vision:    {package: roboroos_vision, executable: vision_node}
  maps:      {package: roboroos_maps, executable: maps_node}
  # RF delay 70 ms: with camera, vision and planning ~120 ms from capture to use (paper 3.3)
  rf:        {package: roboroos_maps, executable: rf_node,
              params: {delay_mean_s: 0.07, delay_jitter_s: 0.02, broadcast_loss_ratio: 0.02,
                       receiver_loss_ratio: 0.02}}
  # robots as in the paper: Traverse/Align toward the next cell, the packet's frame age
  robot:     {package: roboroos_robot, executable: robot_node, count: 5,
              params: {path_integration: true, motion_mode: paper, look_ahead_cells: 0,
                       frame_age_mode: packet}}
