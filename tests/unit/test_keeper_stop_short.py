"""keeper_stop_short (goalkeeper.py; issue 15, the contacts ours drove into): the keeper's guard
slide, its way back and its clear end before a robot in their path; a clear still pushes the
ball; off by default, and set from robot_node's parameter."""
import dataclasses
import math

import pytest

from roboroos_common import field
from roboroos_robot import goalkeeper, kicking, navigation
from roboroos_robot.parameters import RobotConfig, core_config
from roboroos_robot.path_integration import Pose
from roboroos_robot.schemas import SchemaKind

NAV = navigation.NavConfig()
TODAY = goalkeeper.KeeperConfig()
STOPS = dataclasses.replace(TODAY, keeper_stop_short=True)
GUARD_X = goalkeeper.GOAL_LINE_X_M + TODAY.guard_depth_m
# the keeper's front to another robot's centre when it stops: its half length, the other's
# half diagonal and the gap
STOP_REACH_M = field.ROBOT_LENGTH_M / 2.0 + kicking.OTHER_EXTENT_M + kicking.KICK_STOP_GAP_M


def slide(config, robots, heading_rad=math.pi / 2):
    """The keeper on its line at y 0 facing heading_rad, the ball 0.5 m out at y +0.2."""
    robot = Pose(GUARD_X, 0.0, heading_rad)
    return goalkeeper.decide(robot, (GUARD_X + 0.5, 0.2), (0.0, 0.0), config, NAV, robots)


def test_the_option_is_off_by_default_and_reaches_the_core_from_its_parameter():
    assert not TODAY.keeper_stop_short
    assert core_config(RobotConfig(keeper_stop_short=True)).cognition.keeper.keeper_stop_short


def test_a_guard_slide_stops_short_of_a_robot_on_the_line():
    other = (GUARD_X, 0.21)
    full = slide(TODAY, [other]).schema
    assert full.kind == SchemaKind.TRAVERSE and full.length == pytest.approx(0.2)
    short = slide(STOPS, [other]).schema
    assert short.kind == SchemaKind.TRAVERSE
    assert short.length == pytest.approx(0.21 - STOP_REACH_M)


def test_a_backwards_slide_stops_short_too_and_a_robot_touching_means_a_halt():
    # facing -y, the guard point +0.2 behind: the slide runs backwards
    backwards = slide(STOPS, [(GUARD_X, 0.21)], heading_rad=-math.pi / 2).schema
    assert backwards.length == pytest.approx(-(0.21 - STOP_REACH_M))
    assert slide(STOPS, [(GUARD_X, 0.12)]).schema.kind == SchemaKind.HALT


def test_robots_off_the_path_or_behind_leave_the_slide_whole():
    off = [(GUARD_X + 0.3, 0.15), (GUARD_X, -0.3)]
    assert slide(STOPS, off).schema.length == pytest.approx(0.2)


def test_a_clear_stops_short_of_the_robot_behind_the_ball_but_still_pushes_it():
    robot = Pose(GUARD_X, 0.0, 0.0)
    ball = (GUARD_X + 0.15, 0.0)
    full = goalkeeper.decide(robot, ball, (0.0, 0.0), TODAY, NAV, []).schema
    assert full.tag == 'clear'

    def clear_length(attacker_x_m):
        return goalkeeper.decide(robot, ball, (0.0, 0.0), STOPS, NAV,
                                 [(GUARD_X + attacker_x_m, 0.0)]).schema.length

    assert clear_length(0.30) == pytest.approx(0.30 - STOP_REACH_M)
    assert clear_length(0.30) < full.length
    # one right behind the ball: the clear still runs clear_min_push_m through it
    meets_m = 0.15 - field.ROBOT_LENGTH_M / 2.0 - field.BALL_RADIUS_M
    assert clear_length(0.25) == pytest.approx(meets_m + STOPS.clear_min_push_m)
