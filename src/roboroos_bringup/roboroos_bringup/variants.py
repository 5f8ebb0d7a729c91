"""The robots every study and tournament compares (no ROS): the paper's robot next to ours.

A variant is node parameters by node, under the node's own names (here only robot_node's,
docs/robot.md), as a match config's `nodes:` holds them; the evaluations' GraphOptions.params
and the tournaments' pairings (roboroos_arena/tournament.py) take it as it is.
"""
import math

VARIANTS = {
    'paper': {'robot': {'motion_mode': 'paper', 'look_ahead_cells': 0,
                        'obstacle_prediction_s': 0.0, 'kick_aim_for_ball_motion': False,
                        'kick_aligned_tolerance_rad': math.radians(8.0),
                        'kick_stop_short': False}},
    'improved': {'robot': {'motion_mode': 'curve', 'look_ahead_cells': 3,
                           'obstacle_prediction_s': 0.7, 'kick_aim_for_ball_motion': True,
                           'kick_aligned_tolerance_rad': math.radians(3.0),
                           'kick_stop_short': True}},
}
