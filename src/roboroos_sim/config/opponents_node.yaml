# opponents_node defaults (as in roboroos_sim.opponents_node.OpponentsNodeConfig); units in names.
opponents_node:
  ros__parameters:
    strategy: 'chaser'   # Team behaviour: 'static', 'wander' or 'chaser'
    seed: 0   # Seed of every random choice (wander waypoints)
    control_rate_hz: 100.0   # Control loop rate (Hz), shared deadline pacer
    hw_backend: 'shm'   # Robot hardware backend: 'shm' (same host) or 'topic'
    hw_run_id: ''   # Run id of the hardware blocks ('' = ROS_DOMAIN_ID or '0')
    follow_referee: true   # Obey /referee/state (stop in HALT, PLACEMENT, ...)
    ground_truth_timeout_s: 0.3   # Stop the robots when ground truth is older (s)
    status_period_s: 10.0   # Control loop rate log period (s)
    static_poses: [1.15, 0.0, 1.5707963267948966,   # robot 0 (keeper)
                   0.6, 0.35, 3.141592653589793,
                   0.6, -0.35, 3.141592653589793,
                   0.2, 0.0, 3.141592653589793,
                   -0.4, 0.4, 3.141592653589793]
    # static: x (m), y (m), heading (rad) of robots 0-4, flattened
    static_speed_mps: 0.8   # static: speed driving to the poses (m/s)
    wander_speed_mps: 0.5   # wander: cruise speed (m/s)
    wall_margin_m: 0.15   # wander/chaser: keep targets this far inside the walls (m)
    waypoint_timeout_s: 8.0   # wander: draw a new waypoint after this long (s)
    approach_speed_mps: 1.0   # chaser: attacker speed getting behind the ball (m/s)
    push_speed_mps: 1.2   # chaser: attacker speed pushing the ball (m/s)
    keeper_speed_mps: 1.5   # chaser: keeper speed along its goal line (m/s)
    support_speed_mps: 0.8   # chaser: defender and supporters speed (m/s)
    position_gain: 3.0   # Controller speed per metre of distance (1/s)
    heading_gain: 6.0   # Controller turn rate per radian of error (1/s)
    accel_mps2: 3.0   # Controller wheel speed rate limit (m/s^2)
