"""The kick's wall line and its speed limits (kicking.py, ours beyond section 3.2.2)."""
import dataclasses
import math

import pytest

from roboroos_common import field
from roboroos_robot import kicking, navigation
from roboroos_robot.kicking import KickCase
from roboroos_robot.path_integration import Pose
from roboroos_robot.schemas import SchemaKind

PAPER = kicking.KickConfig()
WALL = dataclasses.replace(PAPER, kick_wall_margin_m=0.01)
NAV = navigation.NavConfig()
HALF_X, HALF_Y = field.FIELD_LENGTH_M / 2.0, field.FIELD_WIDTH_M / 2.0
TARGET = (HALF_X, 0.0)
ON_SIDE_WALL = (0.0, HALF_Y - field.BALL_RADIUS_M - 0.001)


def robot_at_kick_point(ball, config, target=TARGET):
    line = kicking.kick_line(ball, (0.0, 0.0), target, config)
    x_m, y_m = kicking.kick_point(ball, line.direction_rad, config, line.offset_m,
                                  line.standoff_m)
    return Pose(x_m, y_m, line.direction_rad)


def test_default_keeps_the_paper_line_even_for_a_wall_ball():
    direction = kicking.kick_direction(ON_SIDE_WALL, TARGET)
    assert kicking.wall_line(ON_SIDE_WALL, direction, PAPER) == (direction, 0.0, 0.17)


def test_paper_robot_at_the_clamped_kick_point_of_a_wall_ball_is_never_in_the_zone():
    # why the robot halted beside a wall ball (docs/results.md, issue 15)
    decision = kicking.decide(Pose(-0.3, 0.5, 0.0), ON_SIDE_WALL, (0.0, 0.0), TARGET, False,
                              PAPER, NAV)
    goal = decision.goal_xy_m
    robot = Pose(goal[0], goal[1], kicking.kick_direction(ON_SIDE_WALL, TARGET))
    again = kicking.decide(robot, ON_SIDE_WALL, (0.0, 0.0), TARGET, False, PAPER, NAV)
    assert again.case == KickCase.NAVIGATE


def test_wall_ball_is_kicked_along_the_wall_from_beside_the_line():
    direction, offset_m, standoff_m = kicking.kick_line(ON_SIDE_WALL, (0.0, 0.0), TARGET, WALL)
    assert direction == pytest.approx(0.0)            # along the wall toward their end
    robot = robot_at_kick_point(ON_SIDE_WALL, WALL)
    assert robot.y_m == pytest.approx(HALF_Y - field.ROBOT_WIDTH_M / 2.0 - 0.01)
    assert offset_m == pytest.approx(ON_SIDE_WALL[1] - robot.y_m)
    assert 0.0 < offset_m < field.ROBOT_WIDTH_M / 2.0  # the ball still meets the front
    decision = kicking.decide(robot, ON_SIDE_WALL, (0.0, 0.0), TARGET, False, WALL, NAV)
    assert decision.case == KickCase.KICK and decision.schema.kind == SchemaKind.TRAVERSE


def test_ball_near_a_wall_turns_the_least_that_fits():
    ball = (0.0, HALF_Y - 0.15)
    wanted = -math.pi / 2.0                            # away from the wall: K is in it
    target = (0.0, -HALF_Y)
    direction, offset_m, standoff_m = kicking.kick_line(ball, (0.0, 0.0), target, WALL)
    assert offset_m == 0.0
    turn = abs(field.wrap_angle(direction - wanted))
    assert 0.0 < turn < math.pi / 2.0
    assert kicking._line_fits(ball, direction, WALL)
    for sign in (1.0, -1.0):
        less = wanted + sign * (turn - kicking.WALL_TURN_STEP_RAD)
        assert not kicking._line_fits(ball, less, WALL)


def test_end_wall_ball_goes_along_their_end_wall_toward_the_goal():
    ball = (HALF_X - field.BALL_RADIUS_M - 0.002, 0.45)
    direction, offset_m, standoff_m = kicking.kick_line(ball, (0.0, 0.0), TARGET, WALL)
    assert direction == pytest.approx(-math.pi / 2.0)
    assert offset_m > 0.0
    robot = robot_at_kick_point(ball, WALL)
    assert robot.x_m == pytest.approx(HALF_X - field.ROBOT_WIDTH_M / 2.0 - 0.01)


def test_corner_ball_is_pushed_along_their_end_wall_from_closer():
    # at the full standoff the kick point along either wall would lie beyond the other
    ball = (HALF_X - field.BALL_RADIUS_M - 0.002, HALF_Y - 0.2)
    direction, offset_m, standoff_m = kicking.kick_line(ball, (0.0, 0.0), TARGET, WALL)
    assert direction == pytest.approx(-math.pi / 2.0) and offset_m > 0.0
    assert WALL.contact_m + kicking.WALL_MIN_RUN_UP_M <= standoff_m < WALL.kick_standoff_m
    robot = robot_at_kick_point(ball, WALL)
    assert robot.y_m + field.ROBOT_LENGTH_M / 2.0 <= HALF_Y
    decision = kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, WALL, NAV)
    assert decision.case == KickCase.KICK


def test_ball_in_the_very_corner_fits_no_line_and_keeps_the_paper_one():
    ball = (HALF_X - field.BALL_RADIUS_M - 0.002, HALF_Y - field.BALL_RADIUS_M - 0.002)
    wanted = kicking.kick_direction(ball, TARGET)
    assert kicking.kick_line(ball, (0.0, 0.0), TARGET, WALL) == (wanted, 0.0, 0.17)


def test_no_push_along_our_end_wall():
    # no line fits a ball on our end wall, and along it runs our goal mouth: the paper's line
    ball = (-HALF_X + field.BALL_RADIUS_M + 0.001, 0.5)
    wanted = kicking.kick_direction(ball, TARGET)
    assert kicking.kick_line(ball, (0.0, 0.0), TARGET, WALL) == (wanted, 0.0, 0.17)


def test_kick_schema_takes_the_configured_acceleration_and_speed():
    config = dataclasses.replace(PAPER, kick_accel_mps2=3.6, kick_speed_mps=3.4)
    ball = (0.3, 0.0)
    robot = Pose(0.3 - config.kick_standoff_m, 0.0, 0.0)
    decision = kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, config, NAV)
    assert decision.case == KickCase.KICK
    assert (decision.schema.max_accel, decision.schema.max_speed) == (3.6, 3.4)


@pytest.mark.parametrize('name, value', [('kick_accel_mps2', 3.7), ('kick_speed_mps', 3.5),
                                         ('kick_accel_mps2', 0.0), ('kick_wall_margin_m', 0.03),
                                         ('kick_wall_margin_m', -0.01)])
def test_bad_values_are_refused_by_name(name, value):
    errors = dataclasses.replace(PAPER, **{name: value}).validate()
    assert errors and all(name in e for e in errors)
