"""The goalkeeper's own-goal options (goalkeeper.py; issue 15, the own goals against `chaser`):
keeper_return_clearance_m (go round a ball on the way back to the line) and
keeper_spin_clearance_m (no clear-turn with the ball beside the keeper). Each off by default;
the situations are those of the traced own goals (seeds 349614522 and 2086210206 of
out/tour_s9)."""
import dataclasses
import math

import pytest

from roboroos_common import field
from roboroos_robot import goalkeeper, navigation
from roboroos_robot.parameters import RobotConfig, core_config
from roboroos_robot.path_integration import Pose
from roboroos_robot.schemas import SchemaKind

NAV = navigation.NavConfig()
TODAY = goalkeeper.KeeperConfig()
GUARD_X = goalkeeper.GOAL_LINE_X_M + TODAY.guard_depth_m
# the footprint's half-width plus a ball radius: a ball centre nearer the path is driven into
TOUCH_M = field.ROBOT_WIDTH_M / 2.0 + field.BALL_RADIUS_M
# seed 349614522: the keeper had cleared and stood on the field side of a slow ball
OUT_KEEPER = Pose(-1.02, 0.18, math.radians(-147.0))
STILL_BALL = (-1.14, 0.05)


def keeper(**options) -> goalkeeper.KeeperConfig:
    return dataclasses.replace(TODAY, **options)


def segment_distance(start, end, point) -> float:
    sx, sy = end[0] - start[0], end[1] - start[1]
    t = max(0.0, min(1.0, ((point[0] - start[0]) * sx + (point[1] - start[1]) * sy)
                     / (sx * sx + sy * sy)))
    return math.hypot(start[0] + t * sx - point[0], start[1] + t * sy - point[1])


def test_both_options_are_off_by_default_and_reach_the_core_from_their_parameters():
    assert (TODAY.keeper_return_clearance_m, TODAY.keeper_spin_clearance_m) == (0.0, 0.0)
    config = core_config(RobotConfig(keeper_return_clearance_m=0.15,
                                     keeper_spin_clearance_m=0.13)).cognition.keeper
    assert (config.keeper_return_clearance_m, config.keeper_spin_clearance_m) == (0.15, 0.13)
    assert dataclasses.replace(config, keeper_return_clearance_m=0.0,
                               keeper_spin_clearance_m=0.0) == TODAY


def test_today_the_way_back_runs_through_a_ball_on_the_field_side_of_the_guard_point():
    guard = goalkeeper.guard_point(STILL_BALL, (0.0, 0.0), TODAY)
    assert guard == pytest.approx((GUARD_X, STILL_BALL[1]))
    assert goalkeeper.return_waypoint(OUT_KEEPER, guard, STILL_BALL, TODAY) == guard
    assert segment_distance((OUT_KEEPER.x_m, OUT_KEEPER.y_m), guard, STILL_BALL) < TOUCH_M
    decision = goalkeeper.decide(OUT_KEEPER, STILL_BALL, (0.0, 0.0), TODAY, NAV)
    assert not decision.clearing and decision.schema.kind == SchemaKind.TRAVERSE
    # the Traverse aims at the guard point, straight through the ball
    assert decision.schema.length == pytest.approx(
        math.hypot(guard[0] - OUT_KEEPER.x_m, guard[1] - OUT_KEEPER.y_m), abs=0.01)


def test_with_the_return_clearance_the_keeper_heads_beside_the_ball():
    config = keeper(keeper_return_clearance_m=0.15)
    guard = goalkeeper.guard_point(STILL_BALL, (0.0, 0.0), config)
    way = goalkeeper.return_waypoint(OUT_KEEPER, guard, STILL_BALL, config)
    assert math.hypot(way[0] - STILL_BALL[0], way[1] - STILL_BALL[1]) == pytest.approx(0.15)
    # square to the path, on the keeper's side of it (the ball lies left of the path; the
    # keeper passes right of it, toward +y here)
    path = (guard[0] - OUT_KEEPER.x_m, guard[1] - OUT_KEEPER.y_m)
    offset = (way[0] - STILL_BALL[0], way[1] - STILL_BALL[1])
    assert offset[0] * path[0] + offset[1] * path[1] == pytest.approx(0.0, abs=1e-9)
    assert way[1] > STILL_BALL[1]
    assert segment_distance((OUT_KEEPER.x_m, OUT_KEEPER.y_m), way, STILL_BALL) >= TOUCH_M
    decision = goalkeeper.decide(OUT_KEEPER, STILL_BALL, (0.0, 0.0), config, NAV)
    assert not decision.clearing and decision.guard_xy_m == pytest.approx(guard)
    heading_to_way = math.atan2(way[1] - OUT_KEEPER.y_m, way[0] - OUT_KEEPER.x_m)
    assert decision.schema.kind == SchemaKind.ALIGN
    assert decision.schema.length == pytest.approx(
        field.wrap_angle(heading_to_way - OUT_KEEPER.heading_rad))


def test_a_ball_off_the_way_or_behind_the_keeper_leaves_the_way_back_as_today():
    config = keeper(keeper_return_clearance_m=0.15)
    guard = (GUARD_X, 0.0)
    robot = Pose(GUARD_X + 0.3, 0.0, math.pi)
    # 0.2 m to the side of the path
    assert goalkeeper.return_waypoint(robot, guard, (GUARD_X + 0.15, 0.2), config) == guard
    # on the path's line but behind the keeper, and beyond the guard point
    assert goalkeeper.return_waypoint(robot, guard, (GUARD_X + 0.4, 0.0), config) == guard
    assert goalkeeper.return_waypoint(robot, guard, (GUARD_X - 0.05, 0.0), config) == guard
    # the ball 0.1 m off the path, ahead: passed on the other side
    way = goalkeeper.return_waypoint(robot, guard, (GUARD_X + 0.15, -0.1), config)
    assert way == pytest.approx((GUARD_X + 0.15, 0.05))


def test_a_ball_on_the_path_is_passed_on_the_side_nearer_the_goal_centre_line():
    config = keeper(keeper_return_clearance_m=0.15)
    for y, expected in ((0.2, 0.05), (-0.2, -0.05)):
        robot = Pose(GUARD_X + 0.3, y, math.pi)
        way = goalkeeper.return_waypoint(robot, (GUARD_X, y), (GUARD_X + 0.15, y), config)
        assert way == pytest.approx((GUARD_X + 0.15, expected))


# seed 2086210206: the keeper on its line facing +y, the ball behind its right-hand side
LINE_KEEPER = Pose(-1.28, -0.17, math.radians(90.0))
BESIDE_BALL = (-1.22, -0.24)


def test_today_the_keeper_turns_to_clear_a_ball_its_corners_sweep():
    distance = math.hypot(BESIDE_BALL[0] - LINE_KEEPER.x_m, BESIDE_BALL[1] - LINE_KEEPER.y_m)
    assert distance < goalkeeper.SWEEP_RADIUS_M + field.BALL_RADIUS_M
    today = goalkeeper.decide(LINE_KEEPER, BESIDE_BALL, (-0.11, 0.15), TODAY, NAV)
    assert today.clearing and today.schema.kind == SchemaKind.ALIGN
    assert abs(today.schema.length) > math.radians(120.0)


def test_with_the_spin_clearance_the_keeper_guards_a_ball_beside_it():
    config = keeper(keeper_spin_clearance_m=0.13)
    decision = goalkeeper.decide(LINE_KEEPER, BESIDE_BALL, (-0.11, 0.15), config, NAV)
    assert not decision.clearing
    assert decision.schema.kind in (SchemaKind.HALT, SchemaKind.TRAVERSE)   # on its line
    # the same ball further off, or one in front needing no turn: cleared as today
    far = (LINE_KEEPER.x_m + 0.1, LINE_KEEPER.y_m - 0.12)
    assert goalkeeper.decide(LINE_KEEPER, far, (0.0, 0.0), config, NAV).schema.kind == \
        SchemaKind.ALIGN
    assert goalkeeper.decide(LINE_KEEPER, far, (0.0, 0.0), config, NAV).clearing
    facing = Pose(GUARD_X, 0.0, 0.0)
    ahead = goalkeeper.decide(facing, (GUARD_X + 0.1, 0.0), (0.0, 0.0), config, NAV)
    assert ahead.clearing and ahead.schema.kind == SchemaKind.TRAVERSE


@pytest.mark.parametrize('options, name', [
    ({'keeper_return_clearance_m': -0.1}, 'keeper_return_clearance_m'),
    ({'keeper_return_clearance_m': math.inf}, 'keeper_return_clearance_m'),
    ({'keeper_return_clearance_m': 0.5}, 'keeper_return_clearance_m'),
    ({'keeper_spin_clearance_m': math.nan}, 'keeper_spin_clearance_m'),
    ({'keeper_spin_clearance_m': 0.05}, 'keeper_spin_clearance_m'),   # inside the sweep
    ({'keeper_spin_clearance_m': 0.3}, 'keeper_spin_clearance_m'),    # beyond clear_distance_m
])
def test_bad_settings_are_refused_naming_the_field(options, name):
    errors = keeper(**options).validate()
    assert errors and all(error.startswith(name) for error in errors)
    assert any(error.startswith(name) for error in RobotConfig(**options).validate())
    assert keeper(keeper_return_clearance_m=0.15, keeper_spin_clearance_m=0.13).validate() == []
