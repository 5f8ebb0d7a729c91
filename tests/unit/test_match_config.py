"""Match settings and the node list they give (roboroos_bringup.match_config)."""
import pytest

from roboroos_bringup.match import default_config_path
from roboroos_bringup.match_config import (
    MatchConfigError,
    MatchSettings,
    build_node_specs,
    load_config,
    settings_with,
)


def test_default_config_starts_the_whole_graph():
    settings, nodes = load_config(default_config_path())
    specs = build_node_specs(settings, nodes, run_id='m7')
    keys = [s.key for s in specs]
    assert keys == ['sim', 'camera', 'referee', 'opponents', 'vision', 'maps', 'rf',
                    'robot_0', 'robot_1', 'robot_2', 'robot_3', 'robot_4']
    robots = [s for s in specs if s.package == 'roboroos_robot']
    assert [s.fully_qualified_name for s in robots] == [f'/robot_{i}/robot' for i in range(5)]
    assert [s.params['role'] for s in robots] == ['goalkeeper'] + ['field'] * 4
    assert [s.params['robot_id'] for s in robots] == list(range(5))
    assert all(s.params['hw_run_id'] == 'm7' and s.params['seed'] == settings.seed
               for s in specs)


def test_overrides_reach_the_nodes_they_concern():
    settings, nodes = load_config(default_config_path())
    settings = settings_with(settings, {'half_length_s': 20, 'opponents': 'static',
                                        'rf_delay_mean_s': 0.15, 'path_integration': False,
                                        'lighting': 'low', 'seed': None,
                                        'motion_mode': 'curve', 'look_ahead_cells': 3,
                                        'frame_age_mode': 'estimated'})
    by_key = {s.key: s for s in build_node_specs(settings, nodes, run_id='x')}
    assert by_key['referee'].params['half_length_s'] == 20.0
    assert by_key['opponents'].params['strategy'] == 'static'
    assert by_key['rf'].params['delay_mean_s'] == 0.15
    assert by_key['camera'].params['lighting_profile'] == 'low'
    assert by_key['robot_3'].params['path_integration'] is False
    assert by_key['robot_1'].params['motion_mode'] == 'curve'
    assert by_key['robot_1'].params['look_ahead_cells'] == 3
    assert by_key['robot_4'].params['frame_age_mode'] == 'estimated'
    assert 'strategy' not in by_key['sim'].params


@pytest.mark.parametrize('overrides, message', [
    ({'opponents': 'tiger'}, 'opponents must be one of'),
    ({'half_length_s': 0}, 'half_length_s must be > 0'),
    ({'rf_receiver_loss_ratio': 1.5}, 'rf_receiver_loss_ratio must be in'),
    ({'lighting': 'dark'}, 'lighting must be one of'),
    ({'motion_mode': 'spline'}, 'motion_mode must be one of'),
    ({'look_ahead_cells': 11}, 'look_ahead_cells must be in'),
    ({'frame_age_mode': 'guess'}, 'frame_age_mode must be one of'),
    ({'halftime': 3}, "unknown match setting 'halftime'"),
    ({'halves': 'two'}, 'match setting halves'),
])
def test_bad_settings_are_rejected_naming_the_key(overrides, message):
    with pytest.raises(MatchConfigError, match=message):
        settings_with(MatchSettings(), overrides)


def test_a_node_entry_without_an_executable_is_an_error():
    with pytest.raises(MatchConfigError, match='nodes.sim'):
        build_node_specs(MatchSettings(), {'sim': {'package': 'roboroos_sim'}}, run_id='x')
