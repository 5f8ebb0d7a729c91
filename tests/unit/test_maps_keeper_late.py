"""MAPS keeper-late shot (shot_ball_speed_mps) and rebound robot (rebound_depth_m) of issue 15
(planner.py): each off by default, each decision tested.

chaser's keeper (roboroos_sim/opponents.py) stands on its line at the ball's y and steers round
robots on its path: a shot can only beat it on a side where a robot holds it.
"""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Stage
from roboroos_maps.planner import Planner, PlannerConfig, RefereeView
from roboroos_maps.world import make_world

PLAY = RefereeView(Stage.PLAY)
HALF_L = field.FIELD_LENGTH_M / 2.0
KEEPER = (-1.3, 0.0, 0.0)
LATE = PlannerConfig(shot_ball_speed_mps=0.85)
THEIR_KEEPER = (1.254, 0.12, math.pi / 2.0)
HOLDER = (1.12, -0.02, math.pi)          # one of theirs in front of the mouth, 0.134 m off its line


def _mouth(n=21):
    ys = np.linspace(-0.21, 0.21, n)
    return np.stack([np.full_like(ys, HALF_L), ys], axis=-1)


def _world(ball, theirs):
    return make_world(ours=[KEEPER, (ball[0] - 0.15, ball[1], 0.0), None, None, None],
                      theirs=theirs, ball=ball)


def test_the_keeper_late_shot_is_off_by_default():
    config = PlannerConfig()
    assert config.shot_ball_speed_mps == 0.0
    assert Planner()._their_keeper(np.array([THEIR_KEEPER[:2]]), {}) is None


def test_the_shot_goes_to_the_side_where_a_robot_holds_their_keeper():
    ball = (0.9, 0.35)
    world = _world(ball, [THEIR_KEEPER, HOLDER])
    wide = PlannerConfig(shot_ball_speed_mps=0.85, shot_keeper_block_m=0.2)
    paper = Planner().plan(world, PLAY).kick_target_xy
    late = Planner(wide).plan(world, PLAY).kick_target_xy
    assert paper[1] > 0.0                 # the widest point: past the free keeper's near side
    assert late[0] == pytest.approx(HALF_L) and late[1] < 0.0     # beyond the holder
    # at the default 0.1 m the holder is too far off the keeper's line to hold it
    assert Planner(LATE).plan(world, PLAY).kick_target_xy == paper
    # the chosen line still clears every robot by shot_clearance_m
    planner = Planner(wide)
    opponents = np.array([THEIR_KEEPER[:2], HOLDER[:2]])
    _, clearance = planner._shot_target(ball, opponents, planner._their_keeper(opponents, {}))
    assert clearance >= LATE.shot_clearance_m


def test_a_free_keeper_reaches_every_shot_so_the_widest_point_stays():
    for ball in ((0.9, 0.35), (0.6, -0.2), (1.1, 0.0)):
        world = _world(ball, [THEIR_KEEPER])
        assert Planner(LATE).plan(world, PLAY).kick_target_xy == \
            Planner().plan(world, PLAY).kick_target_xy
    planner = Planner(LATE)
    keeper = planner._their_keeper(np.array([THEIR_KEEPER[:2]]), {})
    assert np.all(planner._keeper_lateness((0.9, 0.35), _mouth(), keeper) <= 0.0)


def test_without_anyone_in_their_defence_area_the_widest_point_stays():
    ball = (0.9, 0.35)
    theirs = [(1.0, 0.12, math.pi / 2.0), HOLDER]          # nobody in their area
    assert Planner(LATE)._their_keeper(np.array([t[:2] for t in theirs]), {}) is None
    world = _world(ball, theirs)
    assert Planner(LATE).plan(world, PLAY).kick_target_xy == \
        Planner().plan(world, PLAY).kick_target_xy


def test_lateness_is_the_keepers_move_at_its_speed_minus_the_balls_time():
    planner = Planner(LATE)
    keeper = (np.array([1.254, 0.2]), np.zeros((0, 2)))
    ball, goal = (0.854, 0.0), np.array([[HALF_L, -0.2]])
    share = (1.254 - ball[0]) / (HALF_L - ball[0])
    cross_y = share * -0.2
    reach = field.ROBOT_LENGTH_M / 2.0 + field.BALL_RADIUS_M
    expected = ((0.2 - cross_y - reach) / LATE.shot_keeper_speed_mps
                - share * math.hypot(HALF_L - ball[0], 0.2) / LATE.shot_ball_speed_mps)
    assert planner._keeper_lateness(ball, goal, keeper)[0] == pytest.approx(expected)
    # a ball at the keeper's line already: no shot beats it there
    assert planner._keeper_lateness((1.22, 0.0), goal, keeper)[0] == -math.inf


def test_only_a_robot_beside_the_way_to_the_crossing_holds_the_keeper():
    planner = Planner(LATE)
    ball, goal = (0.8, 0.2), np.array([[HALF_L, -0.21]])     # crossing well below the keeper
    start = np.array([1.254, 0.2])
    beside = (start, np.array([[1.20, 0.0]]))                  # on the way down
    behind = (start, np.array([[1.20, 0.35]]))                 # on the other side of it
    far = (start, np.array([[1.0, 0.0]]))                      # 0.254 m off its line
    assert planner._keeper_lateness(ball, goal, beside)[0] == math.inf
    for view in (behind, far):
        assert planner._keeper_lateness(ball, goal, view)[0] < 0.0


@pytest.mark.parametrize('name, value', [('shot_ball_speed_mps', -0.1),
                                         ('shot_keeper_speed_mps', 0.0),
                                         ('shot_keeper_block_m', -0.01)])
def test_keeper_late_settings_are_checked_naming_the_field(name, value):
    errors = PlannerConfig(**{name: value}).validate()
    assert errors and all(name in error for error in errors)


# --- the rebound robot (rebound_depth_m) -------------------------------------------------------

REBOUND = PlannerConfig(screen_depth_m=0.14, rebound_depth_m=0.35)


def _goto(plan, robot_id):
    command = plan.commands[robot_id]
    assert command.kind == CommandKind.GOTO
    return int(command.x), int(command.y)


def _team(ball):
    # kicker 1 at the ball, 2 nearest the screen point, 3 nearer the far side than 4
    return make_world(ours=[KEEPER, (ball[0] - 0.15, ball[1], 0.0), (0.9, 0.0, 0.0),
                            (0.3, -0.1 * math.copysign(1.0, ball[1]), 0.0), (-0.6, 0.4, 0.0)],
                      theirs=[THEIR_KEEPER], ball=ball)


def test_the_rebound_robot_is_off_by_default():
    assert PlannerConfig().rebound_depth_m == 0.0
    world = _team((0.7, 0.3))
    screen_only = PlannerConfig(screen_depth_m=0.14)
    assert Planner(screen_only).plan(world, PLAY).commands == \
        Planner(PlannerConfig(screen_depth_m=0.14, rebound_y_m=0.3)).plan(world, PLAY).commands


@pytest.mark.parametrize('ball_y', [0.3, -0.25])
def test_the_nearest_free_robot_waits_for_the_rebound_on_the_far_side_from_the_ball(ball_y):
    plan = Planner(REBOUND).plan(_team((0.7, ball_y)), PLAY)
    assert plan.kicker_id == 1
    screen = field.world_to_cell(HALF_L - 0.14, 0.0)
    assert _goto(plan, 2) == (screen.col, screen.row)
    far = field.world_to_cell(HALF_L - 0.35, -math.copysign(REBOUND.rebound_y_m, ball_y))
    assert _goto(plan, 3) == (far.col, far.row)
    assert field.cell_centre(far)[1] * ball_y < 0.0
    assert not field.in_defence_area(*field.cell_centre(far), ours=False)


def test_the_rebound_robot_stays_in_the_field_with_the_ball_in_our_half_or_its_cell_taken():
    taken = make_world(ours=[KEEPER, (0.55, 0.3, 0.0), (0.9, 0.0, 0.0), (0.3, -0.1, 0.0),
                             (-0.6, 0.4, 0.0)],
                       theirs=[THEIR_KEEPER, (HALF_L - 0.35, -0.2, math.pi)], ball=(0.7, 0.3))
    for world in (_team((-0.2, 0.3)), taken):
        screen_only = Planner(PlannerConfig(screen_depth_m=0.14)).plan(world, PLAY)
        assert Planner(REBOUND).plan(world, PLAY).commands == screen_only.commands


@pytest.mark.parametrize('name, value', [('rebound_depth_m', -0.1), ('rebound_depth_m', 1.5),
                                         ('rebound_y_m', -0.1), ('rebound_y_m', 0.7)])
def test_rebound_settings_are_checked_naming_the_field(name, value):
    errors = PlannerConfig(**{name: value}).validate()
    assert errors and all(name in error for error in errors)


# --- the screen stands down near the ball (screen_release_m) -----------------------------------

def test_the_screen_stands_down_while_the_ball_is_near_it_and_only_then():
    config = PlannerConfig(screen_depth_m=0.14, screen_release_m=0.3)
    assert PlannerConfig().screen_release_m == 0.0
    screen = field.world_to_cell(HALF_L - 0.14, 0.0)
    near, far = (1.05, 0.1), (0.8, 0.1)              # 0.21 m and 0.44 m from the screen point
    for ball, screened in ((near, False), (far, True)):
        world = make_world(ours=[KEEPER, (ball[0] - 0.15, ball[1], 0.0), (0.9, -0.2, 0.0),
                                 (-0.5, 0.3, 0.0), (-0.5, -0.3, 0.0)],
                           theirs=[THEIR_KEEPER], ball=ball)
        stay = Planner(PlannerConfig(screen_depth_m=0.14)).plan(world, PLAY)
        plan = Planner(config).plan(world, PLAY)
        assert _goto(stay, 2) == (screen.col, screen.row)
        assert (_goto(plan, 2) == (screen.col, screen.row)) == screened


def test_screen_release_is_checked_naming_the_field():
    errors = PlannerConfig(screen_release_m=-0.1).validate()
    assert errors and all('screen_release_m' in error for error in errors)
