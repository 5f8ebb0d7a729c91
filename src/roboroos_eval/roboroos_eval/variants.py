"""The robots every study compares (no ROS): the paper's robot next to ours."""
import math

# The paper's robot next to ours (robot_node parameters): every study compares the two.
VARIANTS = {
    'paper': {'motion_mode': 'paper', 'look_ahead_cells': 0, 'obstacle_prediction_s': 0.0,
              'kick_aim_for_ball_motion': False, 'kick_aligned_tolerance_rad': math.radians(8.0)},
    'improved': {'motion_mode': 'curve', 'look_ahead_cells': 3, 'obstacle_prediction_s': 0.7,
                 'kick_aim_for_ball_motion': True,
                 'kick_aligned_tolerance_rad': math.radians(3.0)},
}
