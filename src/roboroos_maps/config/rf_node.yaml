# rf_node parameters (defaults); descriptions and units: docs/maps_rf.md
rf_node:
  ros__parameters:
    delay_mean_s: 0.08  # Mean injected link delay, command list in to packet out (s)
    delay_jitter_s: 0.01  # Standard deviation of the link delay (s)
    jitter_distribution: gamma  # Delay distribution: 'gamma' or 'normal' (truncated at 0)
    broadcast_loss_ratio: 0.0  # Probability a packet is lost for every receiver
    receiver_loss_ratio: 0.0  # Probability one receiver misses a packet, independently of the others
    in_order: true  # A packet never arrives before the previous one
    seed: 0  # Seed of the channel random generator
    frame_age_estimate_mode: measured  # 'measured': transmission - capture stamp; 'fixed': fixed_frame_age_s
    fixed_frame_age_s: 0.12  # Frame age sent in 'fixed' mode (s)
    quantize_packet: true  # Send poses and commands as the 74-byte binary encoding carries them (1 mm, 1.4 deg)
    position_tolerance_m: 0.05  # Poses this far off the table are accepted (m)
    max_future_stamp_s: 0.25  # Frames whose capture stamp is further ahead of this node's wall clock are refused (s)
    frame_buffer: 16  # Vision frames kept to match command lists by frame_number
    accuracy_report_s: 10.0  # Interval of the delivery timing report (s)
    log_throttle_s: 2.0  # Minimum interval of repeated warnings (s)
