# camera_node defaults (roboroos_sim/camera_node.py, CameraConfig).
camera_node:
  ros__parameters:
    rate_hz: 25.0
    lighting_profile: nominal    # nominal | low | bright | gradient | flicker | low_noisy
    level_ratio: -1.0            # overrides; negative (gradient: < -2) keeps the profile's value
    gradient_ratio: -9.0
    flicker_ratio: -1.0
    noise_std: -1.0
    seed: 0
    max_gap_s: 0.1               # s: deadlines in a longer ground-truth gap are lost frames
    stats_period_s: 10.0         # s between capture-count log lines
