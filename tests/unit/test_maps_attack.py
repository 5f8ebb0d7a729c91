"""MAPS attack options of issue 15 (planner.py): each off by default, each decision tested.

Wall push along their end wall, poke through their keeper, blocked shots to their end wall, a
robot screening their keeper, and the shot point's hysteresis.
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
HALF_W = field.FIELD_WIDTH_M / 2.0
KEEPER = (-1.3, 0.0, 0.0)
THEIR_KEEPER = (1.275, 0.22, math.pi / 2.0)
WALL_PUSH = PlannerConfig(wall_push_angle_rad=0.35)


def _angle(ball, target):
    return math.atan2(target[1] - ball[1], target[0] - ball[0])


def _kick_point(ball, target, config):
    angle = _angle(ball, target)
    return (ball[0] - config.kick_run_up_m * math.cos(angle),
            ball[1] - config.kick_run_up_m * math.sin(angle))


def test_every_attack_option_is_off_by_default():
    config = PlannerConfig()
    assert (config.wall_push_angle_rad, config.wall_bank_y_m, config.poke_depth_m,
            config.corner_y_m, config.screen_depth_m, config.shot_hysteresis_m) == (0.0,) * 6
    assert not config.wall_push_corner and not config.screen_beside


@pytest.mark.parametrize('ball', [(1.345, 0.45), (1.30, -0.35), (1.25, 0.5), (1.28, -0.27)])
def test_a_ball_at_their_end_wall_beside_the_goal_is_pushed_along_it_into_the_mouth(ball):
    ours = [KEEPER, (1.1, 0.2 * np.sign(ball[1]), 0.0), None, None, None]
    paper = Planner().plan(make_world(ours=ours, theirs=[THEIR_KEEPER], ball=ball), PLAY)
    plan = Planner(WALL_PUSH).plan(make_world(ours=ours, theirs=[THEIR_KEEPER], ball=ball), PLAY)
    target = plan.kick_target_xy
    assert target != paper.kick_target_xy
    assert target[0] == pytest.approx(HALF_L)
    # toward the goal centre along the wall, turned into it by at least the angle
    assert abs(target[1]) < abs(ball[1])
    into_wall = math.asin(math.cos(_angle(ball, target)))
    assert into_wall >= WALL_PUSH.wall_push_angle_rad - 1e-9
    # the robot's kick point has room: its centre wall_push_room_m off the end wall or more
    kick = _kick_point(ball, target, WALL_PUSH)
    assert kick[0] <= HALF_L - WALL_PUSH.wall_push_room_m + 1e-9
    assert abs(kick[1]) <= HALF_W - field.ROBOT_WIDTH_M / 2.0 + 1e-9


@pytest.mark.parametrize('ball', [(1.30, 0.1), (1.1, 0.45), (0.5, 0.5)])
def test_the_wall_push_leaves_balls_in_front_of_the_mouth_or_far_from_the_wall_alone(ball):
    world = make_world(ours=[KEEPER, (1.0, 0.0, 0.0), None, None, None],
                       theirs=[THEIR_KEEPER], ball=ball)
    assert Planner(WALL_PUSH).plan(world, PLAY).kick_target_xy == \
        Planner().plan(world, PLAY).kick_target_xy


def test_in_a_corner_the_wall_push_turns_steeper_only_when_asked():
    ball = (1.323, 0.621)        # the corner ball of a traced match, 10 s without a kick
    assert Planner(WALL_PUSH)._wall_push_target(ball) is None
    config = PlannerConfig(wall_push_angle_rad=0.35, wall_push_corner=True)
    target = Planner(config)._wall_push_target(ball)
    assert target[0] == pytest.approx(HALF_L) and target[1] < ball[1]
    kick = _kick_point(ball, target, config)
    assert abs(kick[1]) <= HALF_W - field.ROBOT_WIDTH_M / 2.0 + 1e-9


def test_a_bank_aims_a_ball_further_out_at_the_end_wall_outside_the_post():
    config = PlannerConfig(wall_push_angle_rad=0.35, wall_push_depth_m=0.35, wall_bank_y_m=0.05)
    target = Planner(config)._wall_push_target((1.1, 0.5))
    assert target == pytest.approx((HALF_L, field.GOAL_WIDTH_M / 2.0 + 0.05))


def test_a_ball_in_front_of_their_goal_is_poked_straight_on_through_their_keeper():
    ball = (1.15, 0.12)
    world = make_world(ours=[KEEPER, (1.0, 0.12, 0.0), None, None, None],
                       theirs=[(1.275, 0.12, math.pi / 2.0)], ball=ball)
    paper = Planner().plan(world, PLAY).kick_target_xy
    assert abs(paper[1] - ball[1]) > 0.05                  # the paper aims past the keeper
    poke = Planner(PlannerConfig(poke_depth_m=0.3)).plan(world, PLAY).kick_target_xy
    assert poke == pytest.approx((HALF_L, ball[1]))
    far = make_world(ours=[KEEPER, (0.8, 0.12, 0.0), None, None, None],
                     theirs=[(1.275, 0.12, math.pi / 2.0)], ball=(0.9, 0.12))
    assert Planner(PlannerConfig(poke_depth_m=0.3)).plan(far, PLAY).kick_target_xy == \
        Planner().plan(far, PLAY).kick_target_xy


def test_a_blocked_shot_from_their_half_goes_to_their_end_wall_beside_the_goal():
    # their goal walled off, nobody to pass to
    theirs = [(1.25, -0.15, math.pi), (1.25, 0.0, math.pi), (1.25, 0.15, math.pi)]
    for ball, side in (((0.6, 0.1), 1.0), ((0.6, -0.2), -1.0)):
        world = make_world(ours=[KEEPER, (0.45, ball[1], 0.0), None, None, None],
                           theirs=theirs, ball=ball)
        plan = Planner(PlannerConfig(corner_y_m=0.45)).plan(world, PLAY)
        assert plan.kick_target_xy == pytest.approx((HALF_L, side * 0.45))
    own_half = make_world(ours=[KEEPER, (-0.75, 0.0, 0.0), None, None, None],
                          theirs=theirs, ball=(-0.6, 0.0))
    assert Planner(PlannerConfig(corner_y_m=0.45)).plan(own_half, PLAY).kick_target_xy == \
        Planner().plan(own_half, PLAY).kick_target_xy


def _goto(plan, robot_id):
    command = plan.commands[robot_id]
    assert command.kind == CommandKind.GOTO
    return int(command.x), int(command.y)


def _screen_world(ball, their_keeper_y=0.22):
    return make_world(ours=[KEEPER, (0.55, ball[1], 0.0), (0.9, -0.1, 0.0), (-0.5, 0.3, 0.0),
                            (-0.5, -0.3, 0.0)],
                      theirs=[(1.275, their_keeper_y, math.pi / 2.0)], ball=ball)


def test_with_the_ball_in_their_half_the_nearest_free_robot_screens_their_keeper():
    config = PlannerConfig(screen_depth_m=0.14)
    plan = Planner(config).plan(_screen_world((0.7, 0.3)), PLAY)
    assert plan.kicker_id == 1
    cell = field.world_to_cell(HALF_L - 0.14, 0.0)
    assert _goto(plan, 2) == (cell.col, cell.row)
    paper = Planner().plan(_screen_world((0.7, 0.3)), PLAY)
    assert _goto(paper, 2) != _goto(plan, 2)
    own_half = Planner(config).plan(_screen_world((-0.2, 0.3)), PLAY)
    assert own_half.commands == Planner().plan(_screen_world((-0.2, 0.3)), PLAY).commands


def test_the_screen_steps_beside_their_keeper_on_the_far_side_from_the_ball():
    world = _screen_world((0.7, 0.3), their_keeper_y=0.0)   # their keeper in the screen cell
    cell = field.world_to_cell(HALF_L - 0.14, 0.0)
    plain = Planner(PlannerConfig(screen_depth_m=0.14)).plan(world, PLAY)
    assert _goto(plain, 2) != (cell.col, cell.row)
    beside = Planner(PlannerConfig(screen_depth_m=0.14, screen_beside=True)).plan(world, PLAY)
    assert _goto(beside, 2) == (cell.col, cell.row - 1)


def test_the_shot_avoids_the_screen_robot_standing_in_the_mouth():
    planner = Planner(PlannerConfig(screen_depth_m=0.14))
    ours = {1: make_world(ours=[None, (1.232, 0.0, 0.0)]).ours[1]}
    blockers = planner._shot_blockers(np.zeros((0, 2)), ours, (HALF_L - 0.14, 0.0))
    target, clearance = planner._shot_target((0.6, 0.0), blockers)
    assert abs(target[1]) > 0.1 and clearance > 0.0


def test_shot_hysteresis_keeps_an_open_shot_point_until_another_is_clearly_better():
    keeper = lambda y: np.array([(1.275, y)])              # noqa: E731
    ball = (0.8, 0.0)
    paper, sticky = Planner(), Planner(PlannerConfig(shot_hysteresis_m=0.05))
    first = paper._shot_target(ball, keeper(0.05))[0]
    assert sticky._shot_target(ball, keeper(0.05))[0] == first
    assert first[1] < 0.0
    # their keeper steps across: the paper's point jumps to the other post, ours stays
    assert paper._shot_target(ball, keeper(-0.02))[0][1] > 0.0
    assert sticky._shot_target(ball, keeper(-0.02))[0] == first
    # once the kept point is blocked, the clearest point is taken
    moved = sticky._shot_target(ball, keeper(-0.2))[0]
    assert moved[1] > 0.0


@pytest.mark.parametrize('name, value', [('wall_push_angle_rad', -0.1),
                                         ('wall_push_angle_rad', 2.0),
                                         ('wall_push_depth_m', 0.0), ('wall_push_room_m', 0.0),
                                         ('wall_bank_y_m', -0.1), ('poke_depth_m', -0.1),
                                         ('corner_y_m', 0.1), ('corner_y_m', 0.9),
                                         ('screen_depth_m', -0.1), ('screen_depth_m', 0.3),
                                         ('shot_hysteresis_m', -0.01)])
def test_attack_settings_are_checked_naming_the_field(name, value):
    errors = PlannerConfig(**{name: value}).validate()
    assert errors and all(name in error for error in errors)


def test_the_corner_margin_keeps_the_kick_point_off_the_side_wall_turning_into_the_corner():
    ball = (1.28, -0.70)         # a corner ball of a traced match, our kicker halted 10 s
    tight = PlannerConfig(wall_push_angle_rad=0.35, wall_push_corner=True)
    roomy = PlannerConfig(wall_push_angle_rad=0.35, wall_push_corner=True,
                          wall_push_corner_margin_m=0.05)
    assert Planner(tight)._wall_push_target(ball) == pytest.approx((HALF_L, ball[1]), abs=0.01)
    target = Planner(roomy)._wall_push_target(ball)
    assert target[1] < ball[1]                           # past straight on, into the corner
    assert field.in_field(*target)
    kick = _kick_point(ball, target, roomy)
    assert abs(kick[1]) <= HALF_W - field.ROBOT_WIDTH_M / 2.0 - 0.05 + 1e-9
