"""Room to turn in place (turn_room.py) and its use by cognition (turn_clearance_m; off by
default, the paper)."""
import math

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator
from roboroos_robot.schemas import SchemaKind
from roboroos_robot.turn_room import HALF_DIAGONAL_M, step_before_turn_m

CLEARANCE_M = 0.19
ROBOT_ID = 2


def test_the_clearance_is_two_half_diagonals_of_the_footprint():
    assert math.isclose(2.0 * HALF_DIAGONAL_M, 0.192, abs_tol=1e-3)


def test_room_to_turn_needs_no_step():
    assert step_before_turn_m(0.0, 0.0, 0.0, [], CLEARANCE_M) is None
    assert step_before_turn_m(0.0, 0.0, 0.0, [(0.0, 0.2)], CLEARANCE_M) is None


def test_a_robot_beside_and_ahead_makes_us_back_off_just_far_enough():
    # heading +x, the other 0.15 m away, 0.05 m ahead and 0.141 m to the left
    other = (0.05, math.sqrt(0.15 ** 2 - 0.05 ** 2))
    step = step_before_turn_m(0.0, 0.0, 0.0, [other], CLEARANCE_M)
    assert step is not None and step < 0.0
    assert math.isclose(math.hypot(other[0] - step, other[1]), CLEARANCE_M, abs_tol=1e-9)


def test_a_robot_beside_and_behind_makes_us_drive_forward():
    step = step_before_turn_m(0.0, 0.0, math.pi / 2, [(0.14, -0.03)], CLEARANCE_M)
    assert step is not None and step > 0.0
    assert math.isclose(math.hypot(0.14, -0.03 - step), CLEARANCE_M, abs_tol=1e-9)


def test_no_step_that_runs_into_another_robot_or_a_wall():
    # backing off the one ahead would run into one standing behind us
    assert step_before_turn_m(0.0, 0.0, 0.0, [(0.05, 0.14), (-0.2, 0.0)], CLEARANCE_M) is None
    # forward (the other is behind) would put our footprint into the end wall
    x_m = field.HALF_LENGTH_M - HALF_DIAGONAL_M - 0.01
    assert step_before_turn_m(x_m, 0.0, 0.0, [(x_m - 0.05, 0.14)], CLEARANCE_M) is None


def make_packet(me, others, stamp_ns):
    """Us (ROBOT_ID) at me, their robots standing at others, a GOTO to a cell behind us."""
    robots = [RobotReport(0, ROBOT_ID, *me, True)]
    robots += [RobotReport(1, index, x, y, 0.0, True) for index, (x, y) in enumerate(others)]
    goal = field.world_to_cell(me[0] - 0.8, me[1])
    return Packet(1 + stamp_ns // 40_000_000, stamp_ns, 0.05, tuple(robots),
                  BallReport(1.2, 0.6, True),
                  (CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row),))


def decide(turn_clearance_m, others):
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, turn_clearance_m=turn_clearance_m),
                      PathIntegrator())
    return brain.step(make_packet((0.0, 0.0, 0.0), others, 1_000_000_000), 1_000_000_000, False)


def test_cognition_steps_away_before_turning_beside_a_robot_and_not_with_it_off():
    # the goal lies behind us: navigation turns in place; a robot stands beside us, ahead
    beside = [(0.05, 0.14)]
    off = decide(0.0, beside)
    assert off.schema.kind == SchemaKind.ALIGN
    on = decide(CLEARANCE_M, beside)
    assert (on.schema.kind, on.schema.tag) == (SchemaKind.TRAVERSE, 'turn-room')
    assert on.schema.length < 0.0
    # with room to turn, the Align is navigation's
    assert decide(CLEARANCE_M, [(0.0, 0.4)]).schema.kind == SchemaKind.ALIGN


def test_a_negative_turn_clearance_is_refused_naming_the_field():
    errors = CognitionConfig(turn_clearance_m=-0.1).validate()
    assert any('turn_clearance_m' in error for error in errors), errors
