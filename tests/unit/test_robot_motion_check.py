"""The time-parametrised check of our next drive against moving robots (motion_check) and its
use by cognition (path_check_* parameters; off by default, the paper)."""
import math

import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import motion_check
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.motion_check import Motion, MovingRobot, speed_scale
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator
from roboroos_robot.schemas import SchemaKind

HORIZON_S, CLEARANCE_M, MARGIN_S = 0.6, 0.19, 0.1
ROBOT_ID = 2


def make_packet(me, others, ball, command, frame_age_s, stamp_ns):
    """A packet with us (ROBOT_ID) at me, their robots at others, a GOTO for us."""
    robots = [RobotReport(0, ROBOT_ID, *me, True)]
    robots += [RobotReport(1, index, x, y, 0.0, True) for index, (x, y) in enumerate(others)]
    return Packet(1 + stamp_ns // 40_000_000, stamp_ns, frame_age_s, tuple(robots),
                  BallReport(ball[0], ball[1], True), (command,))


def goto(col, row):
    return CommandReport(ROBOT_ID, CommandKind.GOTO, col, row)


def east(forward_mps=1.0, length_m=2.0):
    """Us at the origin driving along +x at 1 m/s (2 m/s^2, Halt 3 m/s^2)."""
    return Motion(0.0, 0.0, 0.0, length_m, forward_mps, 1.0, 2.0, 3.0)


def scale(others, motion=None):
    return speed_scale(motion or east(), others, HORIZON_S, CLEARANCE_M, MARGIN_S)


def test_nobody_moving_or_nobody_near_keeps_the_speed():
    assert scale([]) == 1.0
    assert scale([MovingRobot(0.0, 0.8, 0.5, 0.0)]) == 1.0           # parallel, 0.8 m away
    assert scale([MovingRobot(-0.5, 0.0, -0.5, 0.0)]) == 1.0         # behind us, going away


def test_a_robot_crossing_where_we_will_be_makes_us_slow_down():
    # it crosses our line at x = 0.6 m going +y at 0.5 m/s, there at 0.6 s: where we would be
    crossing = MovingRobot(0.6, -0.3, 0.0, 0.5)
    chosen = scale([crossing])
    assert 0.0 < chosen < 1.0
    # the chosen speed keeps it apart; every faster one of the ladder does not
    for faster in (s for s in motion_check.SPEED_SCALES if s > chosen):
        assert motion_check.closest_approach_m(east(), faster, [crossing], HORIZON_S,
                                               CLEARANCE_M, MARGIN_S) < 0.0
    assert motion_check.closest_approach_m(east(), chosen, [crossing], HORIZON_S,
                                           CLEARANCE_M, MARGIN_S) >= -1e-9


def test_a_crossing_that_is_over_by_the_time_we_get_there_is_no_reason_to_slow():
    gone = MovingRobot(0.4, 0.3, 0.0, 0.5)            # already past our line, leaving it
    assert scale([gone]) == 1.0


def test_the_margin_grows_with_the_other_robots_speed():
    # a robot 0.22 m beside our line at x = 0.3, barely moving, is passed (0.19 m needed); at
    # 0.5 m/s along our line it needs 0.24 m
    beside = MovingRobot(0.3, 0.22, 0.0, 1e-3)
    fast_beside = MovingRobot(0.3, 0.22, 0.5, 0.0)
    assert scale([beside]) == 1.0
    assert motion_check.closest_approach_m(east(), 1.0, [fast_beside], HORIZON_S, CLEARANCE_M,
                                           0.0) > 0.0
    assert motion_check.closest_approach_m(east(), 1.0, [fast_beside], HORIZON_S, CLEARANCE_M,
                                           MARGIN_S) < 0.0


def test_a_robot_already_close_only_keeps_us_from_getting_closer():
    near = MovingRobot(0.0, 0.15, 0.0, 0.3)            # beside us, moving away
    assert scale([near]) == 1.0


def test_when_nothing_avoids_it_we_wait_and_do_not_drive_in():
    # it drives at us head-on at 1 m/s: every speed of ours meets it
    head_on = MovingRobot(0.5, 0.0, -1.0, 0.0)
    assert all(motion_check.closest_approach_m(east(), s, [head_on], HORIZON_S, CLEARANCE_M,
                                               MARGIN_S) < 0.0
               for s in motion_check.SPEED_SCALES)
    assert scale([head_on]) == 0.0


def test_our_travel_ramps_from_the_current_speed_and_stops_at_the_schema_length():
    stopping = east(1.0)
    assert motion_check._travel_m(stopping, 0.0, 1.0) == pytest.approx(1.0 / (2 * 3.0))
    starting = east(0.0)
    assert motion_check._travel_m(starting, 1.0, 0.5) == pytest.approx(0.5 * 2.0 * 0.25)
    assert motion_check._travel_m(east(1.0, length_m=0.1), 1.0, 1.0) == pytest.approx(0.1)


def _decide(horizon_s, second_y):
    """Us at (-0.5, 0) facing +x, told to go 1 m east; another robot at (-0.1, y) moving +y
    at 0.5 m/s (two packets 40 ms apart)."""
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, path_check_horizon_s=horizon_s),
                      PathIntegrator())
    goal = field.world_to_cell(0.5, 0.0)
    command = goto(goal.col, goal.row)
    for k, y in enumerate((second_y - 0.02, second_y)):
        stamp_ns = 1_000_000_000 + 40_000_000 * k
        decision = brain.step(make_packet(me=(-0.5, 0.0, 0.0),
                                          others=[(-0.1, y)], ball=(1.2, 0.6),
                                          command=command, frame_age_s=0.05,
                                          stamp_ns=stamp_ns), stamp_ns, False)
    return decision


def test_cognition_waits_for_a_robot_about_to_cross_and_not_with_the_check_off():
    off = _decide(0.0, -0.3)
    assert off.schema.kind == SchemaKind.TRAVERSE and off.schema.tag == ''
    on = _decide(0.6, -0.3)
    assert (on.schema.kind, on.schema.tag) in ((SchemaKind.HALT, 'yield'),
                                               (SchemaKind.TRAVERSE, 'slow'))
    if on.schema.kind == SchemaKind.TRAVERSE:
        assert on.schema.max_speed < off.schema.max_speed
    # once it is past our line and leaving it, we drive on at full speed
    past = _decide(0.6, 0.35)
    assert past.schema.kind == SchemaKind.TRAVERSE
    assert past.schema.max_speed == off.schema.max_speed


def test_bad_path_check_values_are_refused_naming_the_field():
    errors = CognitionConfig(path_check_horizon_s=-1.0, path_check_clearance_m=0.0,
                             path_check_margin_s=math.nan).validate()
    for name in ('path_check_horizon_s', 'path_check_clearance_m', 'path_check_margin_s'):
        assert any(name in error for error in errors), (name, errors)
