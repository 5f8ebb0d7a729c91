# robot_node: one of our robots (docs/robot.md). Run one per robot in namespace /robot_<id>.
robot_node:
  ros__parameters:
    robot_id: 1                      # 0-4, 0 is the goalkeeper
    role: field                      # field | goalkeeper
    hw_backend: shm                  # shm (shared memory) | topic
    hw_run_id: ''                    # empty: ROS_DOMAIN_ID, or '0'
    path_integration: true           # false reproduces the paper's "twitching"
    history_s: 0.5                   # s of encoder motion kept for path integration
    align_threshold_rad: 0.17453292519943295   # 10 deg
    packet_timeout_s: 0.5            # s without a packet -> Halt (NO_LINK)
    schema_rate_hz: 1000.0
    status_rate_hz: 25.0
    grid_rate_hz: 5.0
    traverse_speed_mps: 1.0          # paper 4.3 playing speed
    traverse_accel_mps2: 2.0
    halt_decel_mps2: 3.0
    align_speed_radps: 8.0
    align_accel_radps2: 40.0
    robot_clearance_m: 0.15          # cell centres nearer than this to a robot are blocked
    ball_clearance_m: 0.09           # ... to the ball
    kick_standoff_m: 0.17            # kick point behind the ball
    kick_accel_mps2: 3.0             # kick Traverse acceleration (paper 3.2.2), at most 3.6
    kick_speed_mps: 3.0              # kick Traverse top speed (paper 3.2.2), at most 3.4
    kick_timeout_s: 1.5              # a kick Traverse is left running at most this long
    pose_margin_m: 0.05              # poses this far off the table are still accepted
    kp_gain: 8.0                     # wheel PI, PWM per m/s
    ki_gain: 20.0                    # wheel PI, PWM per m
    accel_ff_gain: 1.0               # 1: the datasheet's a_max per full PWM
    encoder_timeout_s: 0.1           # zero duty while the newest encoder sample is older (s)
    motion_mode: paper               # paper (Align, then Traverse) | curve (docs/robot.md)
    frame_age_mode: packet           # packet (the packet's frame_age, paper) | estimated (on board)
    look_ahead_cells: 0              # 0: steer at the next cell (paper); k: farthest clear of k
    curve_lateral_accel_mps2: 3.0    # Curve: bound on v * w
    curve_max_turn_rad: 1.7453292519943295     # 100 deg: larger turns still Align
    curve_turn_distance_m: 0.15      # Curve: the rest of a turn fits into this much travel
    obstacle_prediction_s: 0.0       # 0: the paper's grid; s: block where moving robots go
    path_check_horizon_s: 0.0        # 0: off (paper); s: check the next drive against movers
    path_check_clearance_m: 0.19     # path check: centre-to-centre separation from a mover (m)
    path_check_margin_s: 0.1         # path check: added separation per m/s of its speed
    prediction_arrival_speed_mps: 0.0  # 0: a mover's whole predicted path; m/s: where we meet it
    prediction_arrival_slack_s: 0.3  # with the above: arriving this much earlier/later blocks (s)
    prediction_arrival_ball_m: 0.0   # with the above: a mover this near the ball blocks its whole path (m; 0: none)
    prediction_arrival_hold_now: false  # with the above: a mover's place now blocks every cell too
    prediction_margin_s: 0.0         # a mover's clearance grown by this times its speed (s)
    slip_rotation_rad: 0.0           # 0: off (paper); rad: no path integration when vision and encoders disagree by this
    slip_forward_m: 0.0              # 0: off (paper); m: the same for forward motion
    slip_contact_m: 0.0              # 0: always; m: check slip only with another robot this near
    progress_time_s: 0.0             # 0: off (paper); s: back off when driving and not moving this long
    progress_radius_m: 0.02          # no-progress check: moving this far is progress (m)
    progress_turn_rad: 0.15          # no-progress check: turning this far is progress (rad)
    backup_distance_m: 0.06          # no progress: back off this far, toward the end with more room
    backup_speed_mps: 0.5            # no progress: backup Traverse top speed
    backup_accel_mps2: 2.0           # no progress: backup Traverse acceleration
    kick_aim_for_ball_motion: false  # true: aim off so a ball rolling across still hits the target
    kick_aligned_tolerance_rad: 0.13962634015954636   # 8 deg: kick when aimed within this
    kick_stop_short: false  # true: end a kick Traverse before a robot in its path
    kick_min_push_m: 0.05  # a kick stopped short still runs this far past meeting the ball (m)
    kick_stop_short_horizon_s: 0.0  # s: with kick_stop_short, robots moved on by their velocity
    kick_wall_margin_m: 0.0  # 0: off (paper); m: turn a kick line whose robot would meet a wall
    kick_ball_age_compensation: false  # true: a rolling ball moved on by the frame age for the kick
    kick_contest_distance_m: 0.0  # 0: off; m: another robot this near the ball -> the tolerance below
    kick_contest_tolerance_rad: 0.13962634015954636  # 8 deg: kick when aimed within this, contested
    kick_run_in_m: 0.0  # 0: off; m: kick from this far behind the zone when on the line and aimed
    kick_run_in_align: false  # true: with the above, Align there if not aimed, not drive on to K
    keeper_clear_depth_m: 0.0  # goalkeeper: 0 off; m: clear only a ball within this of our goal line, the clear ending there
    keeper_reverse_return: false  # goalkeeper: true backs up to a guard point behind it
    keeper_block_speed_mps: 0.0  # goalkeeper: 0 off; m/s: block, not clear, a ball coming at our goal faster than this
    keeper_return_clearance_m: 0.0  # goalkeeper: 0 off; m: pass the ball at this distance on the way back to its line
    keeper_spin_clearance_m: 0.0  # goalkeeper: 0 off; m: no turn to clear a ball nearer than this (guard instead)
    keeper_stop_short: false  # goalkeeper: true ends each Traverse before a robot in its path
