"""Turning slowly beside another robot (near_turn_distance_m, near_turn_rate_radps; issue 15,
moving robots; off by default, the paper's turns): a Curve's rotation cap and an Align's speed
are held to the rate while another robot's centre, moved on over the frame age, is that near."""
import dataclasses

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import schemas
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.navigation import NavConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator

ROBOT_ID = 2
ME = (-0.6, 0.0)
LEFT_GOAL = (-0.6, 0.6)       # a quarter turn to the left: a Curve
BEHIND_GOAL = (-1.0, 0.1)     # nearly a half turn: an Align
NAV = NavConfig(motion_mode='curve', look_ahead_cells=0)


def _packet(other_xy, stamp_ns, goal_xy, frame_age_s=0.1):
    goal = field.world_to_cell(*goal_xy)
    robots = (RobotReport(0, ROBOT_ID, *ME, 0.0, True), RobotReport(1, 1, *other_xy, 0.0, True))
    return Packet(1 + stamp_ns // 40_000_000, stamp_ns, frame_age_s, robots,
                  BallReport(1.0, -0.6, True),
                  (CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row),))


def _schema(goal_xy, first_xy, second_xy=None, near_m=0.25, rate_radps=2.0,
            prediction_s=0.7) -> schemas.Schema:
    """Their robot reported at first_xy, then 40 ms later at second_xy (the same place when
    None); the schema of the second packet."""
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, nav=NAV,
                                      obstacle_prediction_s=prediction_s,
                                      near_turn_distance_m=near_m,
                                      near_turn_rate_radps=rate_radps), PathIntegrator())
    brain.step(_packet(first_xy, 1_000_000_000, goal_xy), 1_000_000_000, False)
    return brain.step(_packet(second_xy or first_xy, 1_040_000_000, goal_xy), 1_040_000_000,
                      False).schema


def test_a_curve_beside_a_robot_turns_at_the_rate():
    free = _schema(LEFT_GOAL, (-0.6, -0.2), near_m=0.0)
    assert free.kind == schemas.SchemaKind.CURVE
    assert free.curve.rotation_speed_radps > 2.0
    near = _schema(LEFT_GOAL, (-0.6, -0.2))
    assert near == dataclasses.replace(free, curve=dataclasses.replace(
        free.curve, rotation_speed_radps=2.0))


def test_an_align_beside_a_robot_spins_at_the_rate():
    free = _schema(BEHIND_GOAL, (-0.6, -0.2), near_m=0.0)
    assert free.kind == schemas.SchemaKind.ALIGN
    assert free.max_speed > 2.0
    assert _schema(BEHIND_GOAL, (-0.6, -0.2)) == dataclasses.replace(free, max_speed=2.0)


def test_a_robot_farther_than_the_distance_changes_nothing():
    assert _schema(LEFT_GOAL, (-0.6, -0.3)) == _schema(LEFT_GOAL, (-0.6, -0.3), near_m=0.0)


def test_a_mover_counts_where_it_is_now_not_where_it_was_seen():
    """Reported 0.3 m away, then 0.29 m: coming at 0.25 m/s, 0.1 s old, so about 0.265 m
    now; with 0.27 m it is near, standing at 0.29 m it is not."""
    standing = _schema(LEFT_GOAL, (-0.6, -0.29), near_m=0.27)
    coming = _schema(LEFT_GOAL, (-0.6, -0.3), (-0.6, -0.29), near_m=0.27)
    assert standing.curve.rotation_speed_radps > 2.0
    assert coming.curve.rotation_speed_radps == 2.0


def test_a_rate_that_is_not_positive_is_refused_by_name():
    errors = CognitionConfig(near_turn_distance_m=0.25, near_turn_rate_radps=0.0).validate()
    assert any('near_turn_rate_radps' in e for e in errors)
    assert any('near_turn_distance_m' in e
               for e in CognitionConfig(near_turn_distance_m=-0.1).validate())
