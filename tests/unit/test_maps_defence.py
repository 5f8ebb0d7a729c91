"""MAPS defence option of issue 15 (planner.py, keeper_kick_margin_m): off by default; with it the
keeper, not a field robot, has a ball just outside our defence area; bad values named."""
import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Stage
from roboroos_maps.planner import Planner, PlannerConfig, RefereeView
from roboroos_maps.world import make_world

PLAY = RefereeView(Stage.PLAY)
AREA_EDGE_X = -field.FIELD_LENGTH_M / 2.0 + field.DEFENCE_AREA_DEPTH_M
KEEPER = (-1.27, 0.0, 1.5708)
FIELD_ROBOTS = [(-0.9, 0.2, 3.14), (-0.3, -0.3, 0.0), (0.2, 0.3, 0.0), (0.5, -0.2, 0.0)]


def _plan(config: PlannerConfig, ball):
    world = make_world(ours=[KEEPER] + FIELD_ROBOTS, theirs=[(-0.6, 0.4, 3.14)], ball=ball)
    return Planner(config).plan(world, PLAY)


def test_off_by_default_a_field_robot_kicks_a_ball_just_outside_our_area():
    assert PlannerConfig().keeper_kick_margin_m == 0.0
    plan = _plan(PlannerConfig(), (AREA_EDGE_X + 0.05, 0.1))
    assert plan.kicker_id != field.GOALKEEPER_ID


def test_with_the_margin_the_keeper_has_a_ball_just_outside_our_area():
    config = PlannerConfig(keeper_kick_margin_m=0.08)
    plan = _plan(config, (AREA_EDGE_X + 0.05, 0.1))
    assert plan.kicker_id == field.GOALKEEPER_ID
    assert plan.commands[field.GOALKEEPER_ID].kind == CommandKind.KICK
    # no field robot is sent at it: none has a KICK
    assert all(c.kind != CommandKind.KICK for c in plan.commands[1:])
    # beyond the margin (in x or beside the area in y) a field robot kicks, as today
    assert _plan(config, (AREA_EDGE_X + 0.12, 0.1)).kicker_id != field.GOALKEEPER_ID
    beside_y = field.DEFENCE_AREA_WIDTH_M / 2.0 + 0.12
    assert _plan(config, (-1.3, beside_y)).kicker_id != field.GOALKEEPER_ID


@pytest.mark.parametrize('value', [-0.01, 0.2, float('nan')])
def test_bad_margins_are_refused_naming_the_field(value):
    errors = PlannerConfig(keeper_kick_margin_m=value).validate()
    assert errors and all(error.startswith('keeper_kick_margin_m') for error in errors)
