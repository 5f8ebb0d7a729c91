"""A moving robot drawn where it will be when we would get there (prediction_arrival_speed_mps,
issue 15; off by default: its whole predicted path, as before) and the grid's reach window."""
import math

import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import occupancy_grid
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.occupancy_grid import GridConfig, Obstacle, build_obstacles
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator

ROBOT_ID = 2
ME = (-0.6, 0.0)


def _cell(x, y):
    cell = field.world_to_cell(x, y)
    return cell.row, cell.col


def _packet(other_xy, stamp_ns, frame_age_s=0.1, ball_xy=(-1.3, -0.7)):
    robots = (RobotReport(0, ROBOT_ID, *ME, 0.0, True), RobotReport(1, 1, *other_xy, 0.0, True))
    return Packet(1 + stamp_ns // 40_000_000, stamp_ns, frame_age_s, robots,
                  BallReport(*ball_xy, True),
                  (CommandReport(ROBOT_ID, CommandKind.GOTO, *reversed(_cell(0.9, 0.0))),))


def _grid(arrival_mps, first_xy, second_xy, slack_s=0.3, margin_s=0.0, ball_m=0.0,
          ball_xy=(-1.3, -0.7), hold_now=False):
    """Their robot reported at first_xy then 40 ms later at second_xy; ours at ME."""
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, obstacle_prediction_s=0.7,
                                      prediction_arrival_speed_mps=arrival_mps,
                                      prediction_arrival_slack_s=slack_s,
                                      prediction_arrival_ball_m=ball_m,
                                      prediction_arrival_hold_now=hold_now,
                                      prediction_margin_s=margin_s), PathIntegrator())
    brain.step(_packet(first_xy, 1_000_000_000, ball_xy=ball_xy), 1_000_000_000, False)
    return brain.step(_packet(second_xy, 1_040_000_000, ball_xy=ball_xy), 1_040_000_000,
                      False).obstacles


def test_a_reach_window_blocks_only_the_cells_that_far_from_the_origin():
    config = GridConfig(block_defence_area=False, block_wall_cells=False)
    full = build_obstacles([Obstacle(0.3, 0.0, 0.15)], config)
    assert np.array_equal(full, build_obstacles([Obstacle(0.3, 0.0, 0.15, 0.0, math.inf)],
                                                config, (0.0, 0.0)))
    windowed = build_obstacles([Obstacle(0.3, 0.0, 0.15, 0.3, 0.4)], config, (0.0, 0.0))
    near, mid, far = _cell(0.19, 0.0), _cell(0.35, 0.0), _cell(0.44, 0.0)
    assert full[near] and full[mid] and full[far]
    assert not windowed[near] and windowed[mid] and not windowed[far]
    # without an origin the window is not applied (every cell, as the paper's grid)
    assert np.array_equal(full, build_obstacles([Obstacle(0.3, 0.0, 0.15, 0.3, 0.4)], config))
    assert occupancy_grid.Obstacle(0.0, 0.0, 0.1).reach_to_m == math.inf


def test_a_far_mover_blocks_where_it_will_be_not_where_it_is():
    """1.1 m ahead and 0.4 m aside, crossing our line at 0.5 m/s: at 0.8 m/s we get there in
    about 1.4 s, after it has gone by; its place then blocks, its place now does not."""
    now, crossing = _cell(0.5, 0.45), _cell(0.5, -0.05)
    before = _grid(0.0, (0.5, 0.47), (0.5, 0.45))
    after = _grid(0.8, (0.5, 0.47), (0.5, 0.45))
    assert before[now] and before[crossing]                 # a wall along its whole path
    assert not after[now] and after[crossing]


def test_a_mover_at_the_ball_is_drawn_along_its_whole_path():
    """prediction_arrival_ball_m 0.3: the far mover above, with the ball 0.1 m from it, blocks
    where it is now as well as where it crosses; with the ball elsewhere it is drawn where we
    meet it, as without the option."""
    now, crossing = _cell(0.5, 0.45), _cell(0.5, -0.05)
    at_ball = _grid(0.8, (0.5, 0.47), (0.5, 0.45), ball_m=0.3, ball_xy=(0.6, 0.45))
    assert at_ball[now] and at_ball[crossing]
    assert np.array_equal(at_ball, _grid(0.0, (0.5, 0.47), (0.5, 0.45), ball_xy=(0.6, 0.45)))
    elsewhere = _grid(0.8, (0.5, 0.47), (0.5, 0.45), ball_m=0.3)
    assert np.array_equal(elsewhere, _grid(0.8, (0.5, 0.47), (0.5, 0.45)))
    assert not elsewhere[now] and elsewhere[crossing]


def test_a_mover_held_now_blocks_where_it_is_and_where_we_meet_it_not_its_whole_path():
    """prediction_arrival_hold_now: the far mover above blocks its place now (reported 0.45 m,
    0.40 m after the 0.1 s frame age at 0.5 m/s) and where it crosses our line, but not
    every cell of its path as without the arrival window."""
    now, crossing = _cell(0.5, 0.45), _cell(0.5, -0.05)
    held = _grid(0.8, (0.5, 0.47), (0.5, 0.45), hold_now=True)
    assert held[now] and held[crossing]
    windowed, whole = _grid(0.8, (0.5, 0.47), (0.5, 0.45)), _grid(0.0, (0.5, 0.47), (0.5, 0.45))
    assert np.all(held >= windowed) and np.all(whole >= held)
    assert held.sum() < whole.sum()


def test_a_near_mover_still_blocks_where_it_is():
    here = _cell(-0.35, 0.2)
    assert _grid(0.8, (-0.35, 0.22), (-0.35, 0.2))[here]


def test_a_standing_robot_is_drawn_whole():
    here, beside = _cell(0.5, 0.3), _cell(0.5, 0.2)
    grid = _grid(0.8, (0.5, 0.3), (0.5, 0.3))
    assert grid[here] and grid[beside]


def test_bad_arrival_values_are_refused_naming_the_field():
    for name in ('prediction_arrival_speed_mps', 'prediction_arrival_slack_s',
                 'prediction_arrival_ball_m', 'prediction_margin_s'):
        errors = CognitionConfig(**{name: -0.1}).validate()
        assert any(name in e for e in errors), errors


def test_a_mover_is_kept_further_off_with_a_speed_margin_a_standing_robot_not():
    """prediction_margin_s 0.2 s: at 0.5 m/s 0.1 m more clearance (0.25 m, not 0.15 m)."""
    aside = _cell(0.0, 0.2)            # 0.2 m from its path along y = 0 (it drives along +x)
    assert not _grid(0.0, (-0.02, 0.0), (0.0, 0.0))[aside]
    assert _grid(0.0, (-0.02, 0.0), (0.0, 0.0), margin_s=0.2)[aside]
    assert not _grid(0.0, (0.0, 0.0), (0.0, 0.0), margin_s=0.2)[aside]
