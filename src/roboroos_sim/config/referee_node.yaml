# referee_node defaults (as in roboroos_sim.referee_node.RefereeNodeConfig); units in names.
referee_node:
  ros__parameters:
    half_length_s: 60.0   # Playing time of one half (s); the clock runs in PLAY only
    halves: 2   # Number of halves
    kickoff_first: 'ours'   # Side kicking off the first half: 'ours' or 'theirs'
    goal_debounce_s: 0.05   # Ball must stay fully in a goal this long to count (s)
    goal_pause_s: 1.0   # HALT after a goal before the placement (s)
    placement_s: 1.0   # PLACEMENT stage length: time for the sim to place (s)
    half_time_s: 3.0   # HALF_TIME pause (s)
    kickoff_timeout_s: 10.0   # KICKOFF turns into PLAY after this long (s)
    kickoff_move_m: 0.05   # Ball displacement that ends a kickoff (m)
    stuck_timeout_s: 10.0   # Ball below stuck_speed_mps this long: drop ball (s)
    stuck_speed_mps: 0.02   # Ball speed below which it counts as stuck (m/s)
    drop_pause_s: 0.5   # HALT before a drop ball placement, and after a simulator restart in PLAY or KICKOFF (s)
    drop_clearance_m: 0.2   # Robots are moved this far from a dropped ball (m)
    place_robots: true   # Place robots in kickoff formation (else only the ball)
    restart_backstep_frames: 10   # Ground-truth frame numbers further than this from the numbering followed start a new numbering; one below it is a simulator restart (frames)
    restart_confirm_s: 0.2   # A new frame numbering must count up this long, with no frame of the old one, to replace it (s)
    auto_start: true   # Start the match when ground truth arrives; setting it true later starts a match waiting in PRE_GAME
    publish_rate_hz: 10.0   # Periodic /referee/state rate (Hz)
    ground_truth_timeout_s: 0.5   # Ground truth older than this freezes the clock (s)
