"""Kicks taken on the move: kick_run_in_m (kicking.run_in_behind_m, ours beyond section 3.2.2)."""
import dataclasses
import math

import pytest

from roboroos_common import field
from roboroos_robot import kicking, navigation, schemas
from roboroos_robot.kicking import KickCase
from roboroos_robot.path_integration import Pose
from roboroos_robot.schemas import SchemaKind

PAPER = kicking.KickConfig()
RUN_IN = dataclasses.replace(PAPER, kick_run_in_m=0.10)
NAV = navigation.NavConfig()
BALL = (0.5, 0.0)
TARGET = (field.FIELD_LENGTH_M / 2.0, 0.0)   # the kick line runs along +x


def behind(distance_m, lateral_m=0.0, heading_rad=0.0):
    """A robot distance_m behind the ball on the kick line (lateral_m to its right)."""
    return Pose(BALL[0] - distance_m, BALL[1] - lateral_m, heading_rad)


def decide(robot, config, robots_xy=()):
    return kicking.decide(robot, BALL, (0.0, 0.0), TARGET, False, config, NAV, robots_xy)


def test_default_a_robot_behind_the_zone_drives_on_to_the_kick_point():
    decision = decide(behind(0.28), PAPER)
    assert decision.case == KickCase.NAVIGATE
    assert kicking.run_in_behind_m(behind(0.28), BALL, 0.0, (), PAPER) is None


def test_a_robot_on_the_line_and_aimed_behind_the_zone_kicks_from_there():
    decision = decide(behind(0.28), RUN_IN)
    assert decision.case == KickCase.KICK and decision.schema.kind == SchemaKind.TRAVERSE
    assert decision.schema.tag == 'kick'
    # lengthened by the run-up beyond K's: the ball is met as far from the Traverse's end
    assert decision.schema.length == pytest.approx(PAPER.kick_length_m + 0.28 - 0.17)
    assert decision.schema.max_accel == PAPER.kick_accel_mps2


def test_the_zone_itself_is_unchanged():
    decision = decide(behind(0.17), RUN_IN)
    assert decision.case == KickCase.KICK
    assert decision.schema.length == pytest.approx(PAPER.kick_length_m)


@pytest.mark.parametrize('robot', [
    behind(0.17 + 0.06 + 0.10 + 0.01),                 # farther back than the run-in
    behind(0.28, lateral_m=0.04),                      # off the line more than the zone allows
    behind(0.28, heading_rad=math.radians(10.0)),      # not aimed (8 deg tolerance)
])
def test_no_run_in_kick_off_the_line_unaimed_or_too_far(robot):
    assert decide(robot, RUN_IN).case != KickCase.KICK


def test_no_run_in_kick_with_a_robot_between_it_and_the_ball():
    between = (BALL[0] - 0.14, 0.05)
    assert decide(behind(0.32), RUN_IN, robots_xy=(between,)).case != KickCase.KICK
    beside = (BALL[0] - 0.14, 0.20)
    assert decide(behind(0.32), RUN_IN, robots_xy=(beside,)).case == KickCase.KICK


def test_a_run_in_kick_still_stops_short_of_a_robot_beyond_the_ball():
    config = dataclasses.replace(RUN_IN, kick_stop_short=True)
    robot = behind(0.28)
    free = decide(robot, config).schema.length
    blocked = decide(robot, config, robots_xy=((BALL[0] + 0.25, 0.0),)).schema.length
    assert free == pytest.approx(PAPER.kick_length_m + 0.11)
    assert blocked < free
    assert blocked >= 0.28 - PAPER.contact_m + PAPER.kick_min_push_m - 1e-9


def test_negative_run_in_is_refused_by_name():
    errors = dataclasses.replace(PAPER, kick_run_in_m=-0.1).validate()
    assert any('kick_run_in_m' in error for error in errors)


def speed_at(set_point_mps, start_m, until_m, dt_s=0.001):
    """The set-point speed (m/s) of a kick Traverse of kick_length_m + start_m - 0.17, switched
    in while driving at set_point_mps, once it has run until_m (ideal wheels)."""
    runner = schemas.SchemaRunner(schemas.RunnerLimits())
    runner.switch(schemas.traverse(1.0, 0.5, 100.0), schemas.Odometry(0.0, 0.0))
    travelled = 0.0
    while runner.set_point.forward_mps < set_point_mps:       # get up to speed first
        travelled += runner.step(dt_s, schemas.Odometry(travelled, 0.0)).forward_mps * dt_s
    start = travelled
    runner.switch(schemas.traverse(PAPER.kick_length_m + start_m - 0.17, PAPER.kick_speed_mps,
                                   PAPER.kick_accel_mps2, 'kick'),
                  schemas.Odometry(travelled, 0.0))
    assert runner.set_point.forward_mps == pytest.approx(set_point_mps)  # carried over
    while travelled - start < until_m:
        travelled += runner.step(dt_s, schemas.Odometry(travelled, 0.0)).forward_mps * dt_s
    return runner.set_point.forward_mps


def test_a_kick_switched_in_at_speed_meets_the_ball_faster():
    contact_m = PAPER.contact_m
    from_rest_at_k = speed_at(0.0, 0.17, 0.17 - contact_m)
    assert from_rest_at_k == pytest.approx(math.sqrt(2 * 3.0 * (0.17 - contact_m)), abs=0.02)
    moving = speed_at(0.5, 0.28, 0.28 - contact_m)
    assert moving == pytest.approx(math.sqrt(0.5 ** 2 + 2 * 3.0 * (0.28 - contact_m)), abs=0.02)
    assert moving > from_rest_at_k + 0.3


def test_a_robot_beside_or_beyond_the_ball_does_not_stop_a_run_in_kick():
    # an opponent on the ball's far side (a contested ball) is kick_stop_short's, not in the way
    for other in ((BALL[0] + 0.10, 0.0), (BALL[0], 0.11)):
        assert decide(behind(0.30), RUN_IN, robots_xy=(other,)).case == KickCase.KICK


def test_run_in_not_aimed_drives_on_or_with_run_in_align_aligns_there():
    robot = behind(0.28, heading_rad=math.radians(20.0))
    assert decide(robot, RUN_IN).case == KickCase.NAVIGATE
    aligning = decide(robot, dataclasses.replace(RUN_IN, kick_run_in_align=True))
    assert aligning.case == KickCase.ALIGN
    assert aligning.schema.length == pytest.approx(math.radians(-20.0))
