# The default match of `make match` / scripts/match.py. Every `match:` key can be overridden on the
# command line (scripts/match.py --help); node parameters not listed take the node's defaults.
match:
  half_length_s: 60.0          # playing time per half
  halves: 2
  seed: 1                      # given to every node that has a `seed` parameter
  opponents: chaser            # static | wander | chaser
  rf_delay_mean_s: 0.07        # RF delay; with camera, vision and planning ~120 ms capture-to-use
  rf_delay_jitter_s: 0.02
  rf_broadcast_loss_ratio: 0.02
  rf_receiver_loss_ratio: 0.02
  lighting: nominal            # camera lighting profile: nominal | low | bright | gradient | flicker
  path_integration: true
  motion_mode: paper            # robots: paper (Traverse/Align) | curve (docs/robot.md)
  look_ahead_cells: 0          # robots: 0 = the paper's next-cell steering
  frame_age_mode: packet       # robots: packet (the packet's frame_age, paper) | estimated
  startup_timeout_s: 60.0      # the graph must be up by then, or the match exits non-zero
  record_images: false         # camera images in the MCAP file (6 MB/s)
  video_rate_hz: 5.0           # camera frames kept for the GIF

nodes:
  # 50 Hz ground truth is plenty for the 25 Hz camera, the referee and the opponents, and joint
  # states at 25 Hz for vision's swap guard: both halve what their subscribers spend on them
  # (docs/results.md, CPU budget)
  sim:       {package: roboroos_sim, executable: sim_node,
              params: {scenario: kickoff, ground_truth_rate_hz: 50.0, joint_state_rate_hz: 25.0}}
  camera:    {package: roboroos_sim, executable: camera_node}
  referee:   {package: roboroos_sim, executable: referee_node}
  opponents: {package: roboroos_sim, executable: opponents_node}
  vision:    {package: roboroos_vision, executable: vision_node}
  maps:      {package: roboroos_maps, executable: maps_node}
  rf:        {package: roboroos_maps, executable: rf_node}
  robot:     {package: roboroos_robot, executable: robot_node, count: 5}
