# sim_node defaults (roboroos_sim/sim_node.py, SimConfig). docs/simulator.md explains each.
sim_node:
  ros__parameters:
    scenario: kickoff            # shipped name, 'random' (uses seed) or a YAML path
    seed: 0
    hw_backend: shm              # 'shm' (same host) | 'topic'
    hw_run_id: ''                # '' = ROS_DOMAIN_ID or '0'
    hw_topic_rate_hz: 500.0        # encoder messages a second per robot over topics
    ground_truth_rate_hz: 100.0
    joint_state_rate_hz: 50.0
    physics_rate_hz: 1000.0
    max_substep_s: 0.001
    max_catchup_s: 0.1
    pwm_timeout_s: 0.1
    status_period_s: 5.0
