"""The goalkeeper's options beyond today's rule (goalkeeper.py; issue 15): each off by default
and each decision it changes, plus the parameters that carry them and their bad values."""
import dataclasses
import math

import pytest

from roboroos_robot import goalkeeper, navigation
from roboroos_robot.parameters import RobotConfig, core_config
from roboroos_robot.path_integration import Pose
from roboroos_robot.schemas import SchemaKind

NAV = navigation.NavConfig()
TODAY = goalkeeper.KeeperConfig()
GUARD_X = goalkeeper.GOAL_LINE_X_M + TODAY.guard_depth_m


def keeper(**options) -> goalkeeper.KeeperConfig:
    return dataclasses.replace(TODAY, **options)


def test_every_option_is_off_by_default_and_reaches_the_core_from_its_parameter():
    assert (TODAY.keeper_clear_depth_m, TODAY.keeper_reverse_return,
            TODAY.keeper_block_speed_mps) == (0.0, False, 0.0)
    config = core_config(RobotConfig(keeper_clear_depth_m=0.3, keeper_reverse_return=True,
                                     keeper_block_speed_mps=0.2)).cognition.keeper
    assert (config.keeper_clear_depth_m, config.keeper_reverse_return,
            config.keeper_block_speed_mps) == (0.3, True, 0.2)
    # the options leave the rest of the keeper as it was
    assert dataclasses.replace(config, keeper_clear_depth_m=0.0, keeper_reverse_return=False,
                               keeper_block_speed_mps=0.0) == TODAY


def test_a_clear_stops_at_the_clear_depth():
    robot = Pose(GUARD_X, 0.0, 0.0)
    ball = (GUARD_X + 0.15, 0.0)
    today = goalkeeper.decide(robot, ball, (0.0, 0.0), TODAY, NAV)
    assert today.clearing and today.schema.length == pytest.approx(0.25)
    cut = goalkeeper.decide(robot, ball, (0.0, 0.0), keeper(keeper_clear_depth_m=0.3), NAV)
    assert cut.clearing and cut.schema.kind == SchemaKind.TRAVERSE
    assert cut.schema.length == pytest.approx(0.2)     # centre at the depth, 0.3 m out
    # at an angle the cut is along the heading
    slanted = goalkeeper.decide(Pose(GUARD_X, 0.0, math.radians(60.0)),
                                (GUARD_X + 0.1, 0.1 * math.sqrt(3.0)), (0.0, 0.0),
                                keeper(keeper_clear_depth_m=0.21), NAV)
    assert slanted.schema.length == pytest.approx(0.11 / 0.5)


def test_a_ball_beyond_the_clear_depth_is_not_chased():
    robot = Pose(GUARD_X, 0.0, 0.0)
    ball = (GUARD_X + 0.22, 0.0)                  # 0.32 m from the goal line
    assert goalkeeper.decide(robot, ball, (0.0, 0.0), TODAY, NAV).clearing
    decision = goalkeeper.decide(robot, ball, (0.0, 0.0), keeper(keeper_clear_depth_m=0.3), NAV)
    assert not decision.clearing


def test_a_ball_coming_at_the_goal_is_blocked_not_cleared():
    robot = Pose(GUARD_X, 0.0, math.pi / 2.0)
    ball = (GUARD_X + 0.15, 0.1)
    rolling_in = (-0.4, 0.0)
    assert goalkeeper.decide(robot, ball, rolling_in, TODAY, NAV).clearing   # turns to clear
    config = keeper(keeper_block_speed_mps=0.2)
    blocked = goalkeeper.decide(robot, ball, rolling_in, config, NAV)
    assert not blocked.clearing
    assert blocked.schema.kind == SchemaKind.TRAVERSE and blocked.schema.length > 0.0
    # slower than the setting, or going away: cleared as today
    assert goalkeeper.decide(robot, ball, (-0.1, 0.0), config, NAV).clearing
    assert goalkeeper.decide(robot, ball, (0.4, 0.0), config, NAV).clearing


def test_the_keeper_backs_up_to_a_guard_point_behind_it():
    robot = Pose(GUARD_X + 0.3, 0.2, 0.0)        # after a clear: out, facing up the field
    ball = (0.5, 0.0)
    today = goalkeeper.decide(robot, ball, (0.0, 0.0), TODAY, NAV)
    assert today.schema.kind == SchemaKind.ALIGN and abs(today.schema.length) > 2.5
    back = goalkeeper.decide(robot, ball, (0.0, 0.0), keeper(keeper_reverse_return=True), NAV)
    assert back.schema.kind == SchemaKind.ALIGN         # the back turned onto the guard point
    assert abs(back.schema.length) == pytest.approx(math.atan2(0.2, 0.3), abs=1e-6)
    aimed = Pose(GUARD_X + 0.3, 0.0, 0.0)
    backing = goalkeeper.decide(aimed, ball, (0.0, 0.0), keeper(keeper_reverse_return=True),
                                NAV)
    assert backing.schema.kind == SchemaKind.TRAVERSE
    assert backing.schema.length == pytest.approx(-0.3)
    assert backing.schema.max_accel == pytest.approx(TODAY.accel_mps2)
    # a guard point ahead is driven to forward, as today
    ahead = goalkeeper.decide(Pose(GUARD_X + 0.3, 0.0, math.pi), ball, (0.0, 0.0),
                              keeper(keeper_reverse_return=True), NAV)
    assert ahead.schema.kind == SchemaKind.TRAVERSE and ahead.schema.length > 0.0


@pytest.mark.parametrize('options, name', [
    ({'keeper_clear_depth_m': -0.1}, 'keeper_clear_depth_m'),
    ({'keeper_clear_depth_m': 0.05}, 'keeper_clear_depth_m'),      # inside the guard line
    ({'keeper_clear_depth_m': 1.0}, 'keeper_clear_depth_m'),
    ({'keeper_block_speed_mps': math.nan}, 'keeper_block_speed_mps'),
    ({'keeper_block_speed_mps': -1.0}, 'keeper_block_speed_mps'),
])
def test_bad_settings_are_refused_naming_the_field(options, name):
    errors = keeper(**options).validate()
    assert errors and all(error.startswith(name) for error in errors)
    assert any(error.startswith(name) for error in RobotConfig(**options).validate())
    assert TODAY.validate() == []
