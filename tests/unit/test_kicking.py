"""Kicking (section 3.2.2): each of the four cases in its situation; the goalkeeper's rule."""
import math

import pytest

from roboroos_common import field, robot_hardware
from roboroos_robot import goalkeeper, kicking, navigation
from roboroos_robot.kicking import KickCase
from roboroos_robot.path_integration import Pose
from roboroos_robot.schemas import SchemaKind

CONFIG = kicking.KickConfig()
NAV = navigation.NavConfig()
TARGET = (field.FIELD_LENGTH_M / 2.0, 0.0)      # centre of their goal


def make_robot(x_m=0.0, y_m=0.0, heading_rad=0.0):
    return Pose(x_m, y_m, heading_rad)


def decide(robot, ball=(0.3, 0.0), velocity=(0.0, 0.0), running=False):
    return kicking.decide(robot, ball, velocity, TARGET, running, CONFIG, NAV)


def test_case1_behind_and_aligned_kicks_with_the_paper_numbers():
    decision = decide(make_robot(0.3 - CONFIG.kick_standoff_m, 0.01, math.radians(3)))
    assert decision.case == KickCase.KICK
    assert decision.schema.kind == SchemaKind.TRAVERSE
    assert decision.schema.length == pytest.approx(0.36)
    assert decision.schema.max_accel == robot_hardware.KICK_ACCEL_MPS2 == 3.0
    assert decision.schema.max_speed == robot_hardware.KICK_SPEED_MPS == 3.0


def test_case1_running_kick_is_left_to_finish():
    decision = decide(make_robot(0.25, 0.0, 0.0), running=True)
    assert decision.case == KickCase.KICK and decision.schema is None


def test_case2_in_zone_misaligned_aligns_by_the_error():
    decision = decide(make_robot(0.3 - CONFIG.kick_standoff_m, 0.0, math.radians(40)))
    assert decision.case == KickCase.ALIGN
    assert decision.schema.kind == SchemaKind.ALIGN
    assert decision.schema.length == pytest.approx(-math.radians(40))


def test_case3_ball_rolling_into_the_zone_waits_and_aims():
    # ball 0.5 m to the robot's right-front rolling toward the robot's kick point
    robot = make_robot(0.0, 0.0, math.radians(30))
    ball = (CONFIG.kick_standoff_m, -0.5)
    decision = decide(robot, ball=ball, velocity=(0.0, 0.8))
    assert decision.case == KickCase.WAIT
    assert decision.schema.kind == SchemaKind.ALIGN
    assert decision.schema.length == pytest.approx(-math.radians(30), abs=0.05)
    assert decision.goal_xy_m is None


def test_case3_already_aimed_waits_with_halt():
    decision = decide(make_robot(0.0, 0.0, 0.0), ball=(CONFIG.kick_standoff_m, -0.5),
                      velocity=(0.0, 0.8))
    assert decision.case == KickCase.WAIT and decision.schema.kind == SchemaKind.HALT


def test_case4_stationary_ball_navigates_to_the_kick_point():
    decision = decide(make_robot(-0.8, 0.4, 0.0), ball=(0.3, -0.2))
    assert decision.case == KickCase.NAVIGATE and decision.schema is None
    direction = kicking.kick_direction((0.3, -0.2), TARGET)
    expected = kicking.kick_point((0.3, -0.2), direction, CONFIG)
    assert decision.goal_xy_m == pytest.approx(expected)
    # the kick point is behind the ball as seen from the target
    assert decision.goal_xy_m[0] < 0.3


def test_case4_robot_in_front_of_the_ball_navigates_behind_it():
    decision = decide(make_robot(0.5, 0.0, math.pi), ball=(0.3, 0.0))
    assert decision.case == KickCase.NAVIGATE
    assert decision.goal_xy_m[0] == pytest.approx(0.3 - CONFIG.kick_standoff_m)


def test_case4_moving_ball_aims_at_the_predicted_kick_point():
    decision = decide(make_robot(-0.8, 0.0, 0.0), ball=(0.0, 0.3), velocity=(0.0, -0.4))
    assert decision.case == KickCase.NAVIGATE
    still = kicking.kick_point((0.0, 0.3), kicking.kick_direction((0.0, 0.3), TARGET), CONFIG)
    assert decision.goal_xy_m[1] < still[1] - 0.1     # ahead of the ball's current position


def test_case4_close_to_the_kick_point_approaches_directly():
    decision = decide(make_robot(0.3 - CONFIG.kick_standoff_m - 0.1, 0.0, 0.0))
    assert decision.case == KickCase.NAVIGATE
    assert decision.schema.kind == SchemaKind.TRAVERSE
    assert decision.schema.length == pytest.approx(0.1 - 0.0, abs=0.01)


def test_ball_velocity_from_the_last_two_reports():
    estimator = kicking.BallVelocity()
    estimator.update(0.0, 0.0, 0)
    assert estimator.update(0.04, -0.02, 40_000_000) == pytest.approx((1.0, -0.5))
    assert estimator.update(0.04, -0.02, 2_000_000_000) == (0.0, 0.0)   # too long a gap


KEEPER = goalkeeper.KeeperConfig()


def test_keeper_slides_along_its_line_toward_the_ball_side():
    guard_x = goalkeeper.GOAL_LINE_X_M + KEEPER.guard_depth_m
    decision = goalkeeper.decide(make_robot(guard_x, 0.0, math.pi / 2), (0.0, 0.2), (0.0, 0.0),
                                 KEEPER, NAV)
    assert not decision.clearing
    assert decision.schema.kind == SchemaKind.TRAVERSE
    assert decision.schema.length == pytest.approx(0.2)
    assert decision.schema.max_accel == robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2
    # facing -y, the same move is backwards
    back = goalkeeper.decide(make_robot(guard_x, 0.0, -math.pi / 2), (0.0, 0.2), (0.0, 0.0),
                             KEEPER, NAV)
    assert back.schema.length == pytest.approx(-0.2)


def test_keeper_stays_in_the_goal_mouth_and_inside_the_defence_area():
    guard = goalkeeper.guard_point((0.0, 0.7), (0.0, 0.0), KEEPER)
    assert guard[1] <= field.GOAL_WIDTH_M / 2 + KEEPER.mouth_margin_m
    assert field.in_defence_area(*guard)


def test_keeper_intercepts_a_ball_shot_at_the_goal():
    guard = goalkeeper.guard_point((0.0, 0.0), (-2.0, -0.4), KEEPER)
    expected_y = -0.4 * ((goalkeeper.GOAL_LINE_X_M + KEEPER.guard_depth_m) / -2.0)
    assert guard[1] == pytest.approx(expected_y)


def test_keeper_clears_a_close_ball_with_its_strong_acceleration():
    guard_x = goalkeeper.GOAL_LINE_X_M + KEEPER.guard_depth_m
    robot = make_robot(guard_x, 0.0, 0.0)
    decision = goalkeeper.decide(robot, (guard_x + 0.15, 0.02), (0.0, 0.0), KEEPER, NAV)
    assert decision.clearing
    assert decision.schema.kind == SchemaKind.TRAVERSE
    assert decision.schema.max_accel == pytest.approx(8.1)
    turned = goalkeeper.decide(make_robot(guard_x, 0.0, math.pi / 2),
                               (guard_x + 0.15, 0.0), (0.0, 0.0), KEEPER, NAV)
    assert turned.clearing and turned.schema.kind == SchemaKind.ALIGN


def test_keeper_off_its_line_goes_back():
    decision = goalkeeper.decide(make_robot(-0.9, 0.3, 0.0), (0.5, 0.0), (0.0, 0.0), KEEPER, NAV)
    assert not decision.clearing
    assert decision.schema.kind == SchemaKind.ALIGN      # turn toward the guard point first


def test_aim_for_ball_motion_turns_the_kick_line_against_the_roll_across():
    """A ball rolling across the kick line keeps that motion through a head-butt: the aimed
    line is turned so that roll plus kick head for the target; straight without the option."""
    aiming = kicking.KickConfig(kick_aim_for_ball_motion=True)
    ball, across = (0.3, 0.0), (0.0, 0.45)
    straight = kicking.kick_direction(ball, TARGET)
    assert kicking.aimed_direction(ball, across, TARGET, CONFIG) == straight
    line = kicking.aimed_direction(ball, across, TARGET, aiming)
    assert line < straight - math.radians(10.0)
    ux, uy = math.cos(line), math.sin(line)
    along = across[0] * ux + across[1] * uy
    result = (aiming.kicked_ball_speed_mps * ux + across[0] - along * ux,
              aiming.kicked_ball_speed_mps * uy + across[1] - along * uy)
    assert math.atan2(result[1], result[0]) == pytest.approx(straight, abs=1e-6)
    # a ball rolling along the line, or too slowly to count as moving, is kicked straight
    assert kicking.aimed_direction(ball, (-0.45, 0.0), TARGET, aiming) == pytest.approx(straight)
    assert kicking.aimed_direction(ball, (0.0, 0.05), TARGET, aiming) == straight


def test_aim_for_ball_motion_realigns_a_robot_aimed_straight_at_the_target():
    """At the aimed line's kick point but heading straight at the target, ours turns right onto
    the aimed line before it kicks."""
    aiming = kicking.KickConfig(kick_aim_for_ball_motion=True)
    ball, across = (0.3, 0.0), (0.0, 0.45)
    line = kicking.aimed_direction(ball, across, TARGET, aiming)
    x, y = kicking.kick_point(ball, line, aiming)
    robot = make_robot(x, y, kicking.kick_direction(ball, TARGET))
    decision = kicking.decide(robot, ball, across, TARGET, False, aiming, NAV)
    assert decision.case == KickCase.ALIGN
    assert decision.schema.length == pytest.approx(line - robot.heading_rad)   # a right turn
    assert decision.schema.length < 0.0


STOP_SHORT = kicking.KickConfig(kick_stop_short=True)


def _kick_length(others, config=STOP_SHORT, ball=(0.3, 0.0)):
    robot = make_robot(0.3 - config.kick_standoff_m, 0.0, 0.0)
    decision = kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, config, NAV, others)
    assert decision.case == KickCase.KICK
    return robot, decision.schema.length


def test_a_kick_stops_short_of_a_robot_behind_the_ball_and_still_hits_the_ball():
    # An opponent 0.25 m beyond the ball, on the kick line: the paper runs on into it.
    other = (0.55, 0.0)
    assert _kick_length([other], CONFIG)[1] == pytest.approx(0.36)
    robot, length = _kick_length([other])
    front_at_end = robot.x_m + length + field.ROBOT_LENGTH_M / 2.0
    other_near_edge = other[0] - math.hypot(field.ROBOT_LENGTH_M, field.ROBOT_WIDTH_M) / 2.0
    assert front_at_end == pytest.approx(other_near_edge - kicking.KICK_STOP_GAP_M)
    # One touching the ball: the kick still pushes kick_min_push_m through it.
    robot, length = _kick_length([(0.40, 0.0)])
    assert robot.x_m + length == pytest.approx(0.3 - STOP_SHORT.contact_m
                                               + STOP_SHORT.kick_min_push_m)


def test_robots_off_the_kick_line_or_behind_the_kicker_leave_the_full_kick():
    assert _kick_length([(0.45, 0.4), (-0.2, 0.0)])[1] == pytest.approx(0.36)


def test_a_robot_further_on_shortens_the_kick_less():
    near = _kick_length([(0.50, 0.0)])[1]
    far = _kick_length([(0.60, 0.0)])[1]
    assert near < far <= 0.36


def test_a_shot_runs_on_through_a_keeper_in_their_defence_area():
    robot = make_robot(1.0, 0.0, 0.0)
    keeper = (field.FIELD_LENGTH_M / 2.0 - 0.09, 0.0)
    decision = kicking.decide(robot, (1.0 + STOP_SHORT.kick_standoff_m, 0.0), (0.0, 0.0),
                              TARGET, False, STOP_SHORT, NAV, [keeper])
    assert decision.schema.length == pytest.approx(0.36)


def test_a_team_mate_in_their_defence_area_stops_a_shot_short_where_their_keeper_does_not():
    robot = make_robot(1.0, 0.0, 0.0)
    ball = (1.0 + STOP_SHORT.kick_standoff_m, 0.0)
    spot = (field.FIELD_LENGTH_M / 2.0 - 0.14, 0.0)          # screening beside their keeper
    assert field.in_defence_area(*spot, ours=False)

    def length(other):
        return kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, STOP_SHORT, NAV,
                              [other]).schema.length

    assert length(kicking.OtherRobot(*spot, theirs=True)) == pytest.approx(0.36)
    screen = length(kicking.OtherRobot(*spot, theirs=False))
    assert screen < 0.36
    assert robot.x_m + screen >= ball[0] - STOP_SHORT.contact_m + STOP_SHORT.kick_min_push_m


def test_a_robot_crossing_into_the_kick_stops_it_short_with_the_horizon():
    crossing = (0.6, 0.5, 0.0, -1.0)          # off the line now, on it in 0.5 s
    assert _kick_length([crossing])[1] == pytest.approx(0.36)             # where it is now
    ahead = kicking.KickConfig(kick_stop_short=True, kick_stop_short_horizon_s=0.6)
    robot, length = _kick_length([crossing], ahead)
    assert length < 0.36
    assert robot.x_m + length >= 0.3 - ahead.contact_m + ahead.kick_min_push_m   # ball still hit
    # standing, or given without a velocity, it leaves the full kick
    assert _kick_length([(0.6, 0.5, 0.0, 0.0), (0.6, 0.5)], ahead)[1] == pytest.approx(0.36)
    # moving away from the line it does not count
    assert _kick_length([(0.6, 0.5, 0.0, 1.0)], ahead)[1] == pytest.approx(0.36)
    assert kicking.KickConfig(kick_stop_short_horizon_s=-0.1).validate()
