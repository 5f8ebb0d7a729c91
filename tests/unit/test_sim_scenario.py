"""Scenario files: shipped ones load, defaults fill gaps, bad files are rejected by field."""
import math

import pytest

from roboroos_common.vocabulary import Team
from roboroos_sim import scenario, world


def test_shipped_scenarios_load_and_place_ten_robots():
    names = scenario.list_scenarios()
    assert {'kickoff', 'static_obstacles', 'ball_to_goal', 'ball_in_corner'} <= set(names)
    for name in names:
        loaded = scenario.load_scenario(name)
        assert len(loaded.robots) == 10
        assert len({(r.team, r.robot_id) for r in loaded.robots}) == 10


def test_world_starts_where_the_scenario_says():
    loaded = scenario.load_scenario('static_obstacles')
    w = world.World(loaded)
    for placed in loaded.robots:
        state = w.robot_state(placed.team, placed.robot_id)
        assert (state.x_m, state.y_m) == pytest.approx((placed.x_m, placed.y_m))
    assert w.ball_state().x_m == pytest.approx(loaded.ball_x_m)


def test_robots_left_out_take_default_poses_and_ball_velocity_is_read():
    loaded = scenario.parse_scenario({
        'robots': [{'team': 'ours', 'id': 2, 'x_m': 0.5, 'y_m': 0.1}],
        'ball': {'x_m': 0.2, 'y_m': 0.0, 'vx_mps': 1.5}})
    poses = {(r.team, r.robot_id): r for r in loaded.robots}
    assert poses[(Team.OURS, 2)].x_m == 0.5
    assert poses[(Team.OURS, 2)].heading_rad == 0.0
    assert poses[(Team.THEIRS, 4)] == scenario.DEFAULT_POSES[(Team.THEIRS, 4)]
    assert loaded.ball_vx_mps == 1.5


def test_file_by_path(tmp_path):
    path = tmp_path / 'mine.yaml'
    path.write_text('ball: {x_m: 0.3, y_m: -0.2}\n')
    loaded = scenario.load_scenario(str(path))
    assert loaded.name == 'mine'
    assert (loaded.ball_x_m, loaded.ball_y_m) == (0.3, -0.2)


@pytest.mark.parametrize('data, fragment', [
    ({'robots': [{'team': 'blue', 'id': 1, 'x_m': 0, 'y_m': 0}]}, 'team'),
    ({'robots': [{'team': 'ours', 'id': 5, 'x_m': 0, 'y_m': 0}]}, 'id'),
    ({'robots': [{'team': 'ours', 'id': 1, 'x_m': 3.0, 'y_m': 0}]}, 'off the table'),
    ({'robots': [{'team': 'ours', 'id': 1, 'x_m': 'far', 'y_m': 0}]}, 'x_m'),
    ({'robots': [{'team': 'ours', 'id': 1, 'y_m': 0}]}, 'missing x_m'),
    ({'robots': [{'team': 'ours', 'id': 1, 'x_m': 0, 'y_m': 0},
                 {'team': 'ours', 'id': 1, 'x_m': 0.5, 'y_m': 0}]}, 'twice'),
    ({'ball': {'x_m': 0.0, 'y_m': 0.9}}, 'ball'),
    ({'ball': {'x_m': float('nan'), 'y_m': 0.0}}, 'finite'),
    ([1, 2], 'mapping'),
])
def test_bad_scenarios_name_the_field(data, fragment):
    with pytest.raises(scenario.ScenarioError, match=fragment):
        scenario.parse_scenario(data)


def test_unknown_name_lists_the_shipped_ones():
    with pytest.raises(scenario.ScenarioError, match='kickoff'):
        scenario.load_scenario('no_such_scenario')


def test_random_scenario_is_seeded_and_spread_out():
    a, b = scenario.load_scenario('random', seed=4), scenario.load_scenario('random', seed=4)
    assert a == b
    assert a != scenario.load_scenario('random', seed=5)
    points = [(r.x_m, r.y_m) for r in a.robots] + [(a.ball_x_m, a.ball_y_m)]
    gaps = [math.hypot(p[0] - q[0], p[1] - q[1]) for i, p in enumerate(points)
            for q in points[i + 1:]]
    assert min(gaps) >= scenario.RANDOM_MIN_GAP_M
    for robot in a.robots:
        assert (robot.x_m < 0) == (robot.team == Team.OURS)
