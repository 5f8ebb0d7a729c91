# today's improved variant (roboroos_bringup/variants.py VARIANTS['improved'], 3 deg written
# exactly): the baseline the attack_*.yaml variants are paired against (issue 15)
robot: {motion_mode: curve, look_ahead_cells: 3, obstacle_prediction_s: 0.7, kick_aim_for_ball_motion: true, kick_aligned_tolerance_rad: 0.05235987755982989, kick_stop_short: true}
