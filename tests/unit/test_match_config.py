"""Match settings and the node list they give (roboroos_bringup.match_config)."""
import pytest

from roboroos_bringup import variants
from roboroos_bringup.match import default_config_path, parse_args
from roboroos_bringup.match_config import (
    FLAGS,
    MatchConfig,
    MatchConfigError,
    MatchSettings,
    build_node_specs,
    config_type,
    load_config,
    validate_nodes,
    with_overrides,
)
from roboroos_robot.parameters import RobotConfig
from roboroos_sim.parameters import CameraConfig, OpponentsNodeConfig, SimConfig


def specs_of(overrides=None):
    config = with_overrides(load_config(default_config_path()), overrides or {})
    return {s.key: s for s in validate_nodes(build_node_specs(config, run_id='x'))}


def test_default_config_starts_the_whole_graph():
    config = load_config(default_config_path())
    specs = validate_nodes(build_node_specs(config, run_id='m7'))
    keys = [s.key for s in specs]
    assert keys == ['sim', 'camera', 'referee', 'opponents', 'vision', 'maps', 'rf',
                    'robot_0', 'robot_1', 'robot_2', 'robot_3', 'robot_4']
    robots = [s for s in specs if s.package == 'roboroos_robot']
    assert [s.fully_qualified_name for s in robots] == [f'/robot_{i}/robot' for i in range(5)]
    assert [s.params['role'] for s in robots] == ['goalkeeper'] + ['field'] * 4
    assert [s.params['robot_id'] for s in robots] == list(range(5))
    # seed and run id reach exactly the nodes that declare them
    by_key = {s.key: s for s in specs}
    assert by_key['rf'].params['seed'] == config.settings.seed
    assert by_key['sim'].params['hw_run_id'] == 'm7' and by_key['robot_2'].params['hw_run_id']
    assert 'hw_run_id' not in by_key['referee'].params and 'seed' not in by_key['maps'].params


def test_the_match_plays_with_the_documented_settings():
    config = load_config(default_config_path())
    assert config.param('rf', 'delay_mean_s') == 0.07
    assert config.param('referee', 'half_length_s') == 60.0
    assert config.param('opponents', 'strategy') == 'chaser'
    # a parameter the file does not set is the node's own default
    assert config.param('maps', 'field_rate_hz') == config_type('roboroos_maps',
                                                               'maps_node')().field_rate_hz


def test_overrides_reach_the_nodes_they_concern_under_the_nodes_names():
    by_key = specs_of({'half_length_s': 20, 'opponents': 'static', 'rf_delay_mean_s': 0.15,
                       'path_integration': False, 'lighting': 'low', 'seed': None,
                       'motion_mode': 'curve', 'look_ahead_cells': 3,
                       'frame_age_mode': 'estimated'})
    assert by_key['referee'].params['half_length_s'] == 20.0
    assert isinstance(by_key['referee'].params['half_length_s'], float)
    assert by_key['opponents'].params['strategy'] == 'static'
    assert by_key['rf'].params['delay_mean_s'] == 0.15
    assert by_key['camera'].params['lighting_profile'] == 'low'
    assert by_key['robot_3'].params['path_integration'] is False
    assert by_key['robot_1'].params['motion_mode'] == 'curve'
    assert by_key['robot_1'].params['look_ahead_cells'] == 3
    assert by_key['robot_4'].params['frame_age_mode'] == 'estimated'
    assert 'strategy' not in by_key['sim'].params


@pytest.mark.parametrize('overrides, message', [
    ({'opponents': 'tiger'}, "opponents: strategy 'tiger'"),
    ({'half_length_s': 0}, 'referee: half_length_s 0.0 must be > 0'),
    ({'rf_receiver_loss_ratio': 1.5}, 'rf: .*receiver_loss_ratio'),
    ({'rf_delay_mean_s': float('inf')}, 'rf: .*delay_mean_s'),
    ({'rf_delay_mean_s': float('nan')}, 'rf: .*delay_mean_s'),
    ({'lighting': 'dark'}, "camera: lighting_profile 'dark'"),
    ({'motion_mode': 'spline'}, 'robot_0: .*motion_mode'),
    ({'look_ahead_cells': 11}, 'robot_0: .*look_ahead_cells'),
    ({'frame_age_mode': 'guess'}, 'robot_0: .*frame_age_mode'),
    ({'seed': -1}, 'seed must be >= 0'),
    ({'halftime': 3}, "unknown match setting 'halftime'"),
    ({'halves': 'two'}, 'match setting halves'),
    ({'look_ahead_cells': 2.5}, 'match setting look_ahead_cells: 2.5 is not a whole number'),
    ({'path_integration': 'yes'}, 'match setting path_integration'),
])
def test_bad_settings_are_refused_naming_the_node_and_field(overrides, message):
    with pytest.raises(MatchConfigError, match=message):
        specs_of(overrides)


def test_a_parameter_no_node_declares_is_an_error():
    config = load_config(default_config_path())
    nodes = dict(config.nodes, rf=dict(config.nodes['rf'], params={'delay_mean': 0.1}))
    with pytest.raises(MatchConfigError, match='rf: unknown parameter.*delay_mean'):
        validate_nodes(build_node_specs(MatchConfig(config.settings, nodes), run_id='x'))


def test_a_node_entry_without_an_executable_is_an_error():
    config = MatchConfig(MatchSettings(), {'sim': {'package': 'roboroos_sim'}})
    with pytest.raises(MatchConfigError, match='nodes.sim'):
        build_node_specs(config, run_id='x')


def test_every_flag_has_help_and_sets_a_parameter_its_node_declares():
    nodes = load_config(default_config_path()).nodes
    for flag in FLAGS:
        assert flag.help
        if flag.node is not None:
            entry = nodes[flag.node]
            assert hasattr(config_type(entry['package'], entry['executable'])(), flag.param)
    args = parse_args(['--rf-delay-mean-s', '0.1', '--no-path-integration'])
    assert args.rf_delay_mean_s == 0.1 and args.path_integration is False


@pytest.mark.parametrize('config, field', [
    (RobotConfig(schema_rate_hz=1e9), 'schema_rate_hz'),
    (RobotConfig(grid_rate_hz=50.0, status_rate_hz=25.0), 'grid_rate_hz'),
    (RobotConfig(history_s=1e12), 'history_s'),
    (OpponentsNodeConfig(seed=-1), 'seed'),
    (SimConfig(seed=-1), 'seed'),
    (CameraConfig(seed=-1), 'seed'),
])
def test_values_that_would_burn_a_core_or_mean_nothing_are_refused(config, field):
    errors = config.validate()
    assert errors and field in errors[0]


def test_a_variant_sets_its_node_parameters_under_the_flags(tmp_path):
    config = variants.with_variant(load_config(default_config_path()),
                                   variants.load_variant('improved'))
    assert config.param('robot', 'kick_stop_short') is True
    assert config.param('robot', 'motion_mode') == 'curve'
    flagged = with_overrides(config, {'motion_mode': 'paper'})
    assert flagged.param('robot', 'motion_mode') == 'paper'
    (tmp_path / 'v.yaml').write_text('radio: {delay_mean_s: 0.1}\n')
    with pytest.raises(MatchConfigError, match="no 'radio' node"):
        variants.with_variant(config, variants.load_variant(str(tmp_path / 'v.yaml')))
    (tmp_path / 'list.yaml').write_text('- robot\n')
    with pytest.raises(variants.VariantError, match='must map node keys'):
        variants.load_variant(str(tmp_path / 'list.yaml'))
