"""The multi-host harness's plain parts: names, discovery environments, flags, the config it
derives, the robot_node wrapper it writes, the link rates it reports (no namespace is made here:
tests/graph/test_hosts.py runs the harness for real)."""
import argparse
import os

import pytest
import yaml

from roboroos_bringup import hosts, hosts_match
from roboroos_bringup.match_config import default_config_path


def test_a_host_set_names_every_namespace_after_its_tag():
    layout = hosts.HostSet(robot_count=3, tag='rr_42')
    assert layout.namespaces() == ['rr_42_br', 'rr_42_pc', 'rr_42_r0', 'rr_42_r1', 'rr_42_r2']
    assert [h.address for h in layout.hosts] == ['10.213.0.1', '10.213.0.10', '10.213.0.11',
                                                 '10.213.0.12']
    assert layout.host('robot_2').bridge_port == 'v_r2'
    with pytest.raises(KeyError, match='robot_7'):
        layout.host('robot_7')
    with pytest.raises(ValueError, match='robot_count 11'):
        hosts.HostSet(robot_count=11)


def test_the_default_tag_carries_our_pid_so_a_dead_creator_marks_a_stale_set():
    assert hosts.HostSet().tag == f'rr_{os.getpid()}'


def test_static_discovery_lists_unicast_peers_and_never_multicasts():
    layout = hosts.HostSet(robot_count=2, tag='rr_1')
    pc = layout.discovery_env('pc', 'static')
    assert pc == {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST',
                  'ROS_STATIC_PEERS': '10.213.0.10;10.213.0.11'}
    assert layout.discovery_env('robot_1', 'static')['ROS_STATIC_PEERS'] == '10.213.0.1'
    server = layout.discovery_env('robot_0', 'server')
    assert server['ROS_DISCOVERY_SERVER'] == '10.213.0.1:11811'
    assert server['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    with pytest.raises(ValueError, match="'multicast'"):
        layout.discovery_env('pc', 'multicast')


def test_exec_argv_runs_in_the_hosts_namespace_with_its_environment():
    layout = hosts.HostSet(robot_count=1, tag='rr_1')
    assert layout.exec_argv('robot_0', ['prog', '-x'], {'A': 'b'}) == [
        'ip', 'netns', 'exec', 'rr_1_r0', 'env', 'A=b', 'prog', '-x']


def test_cut_and_cap_flags_are_checked_naming_the_flag():
    assert hosts_match.Cut.parse('3:10:2') == hosts_match.Cut(3, 10.0, 2.0)
    for bad in ('3:10', 'x:1:2', '3:-1:2', '3:1:0'):
        with pytest.raises(argparse.ArgumentTypeError, match='--cut'):
            hosts_match.Cut.parse(bad)
    with pytest.raises(argparse.ArgumentTypeError, match='--robot-cap'):
        hosts_match._robot_cap('4:0')
    args, match_args = hosts_match.parse_args(
        ['--cap-kbitps', '--robot-cap', '4:100', '--', '--seed', '2'])
    assert match_args == ['--seed', '2']
    assert hosts_match.link_caps(args, range(5)) == {0: 40.0, 1: 40.0, 2: 40.0, 3: 40.0,
                                                     4: 100.0}
    args, _ = hosts_match.parse_args(['--robot-cap', '7:100'])
    with pytest.raises(ValueError, match='no robot 7'):
        hosts_match.link_caps(args, range(5))
    assert hosts_match.parse_args([])[0].discovery == 'server'


def test_options_of_match_args_are_found_and_stripped():
    argv = ['--seed', '1', '--config=a.yaml', '--out', 'o']
    assert hosts_match._option(argv, '--out') == 'o'
    assert hosts_match._option(argv, '--config') == 'a.yaml'
    assert hosts_match._option(argv, '--domain-id') is None
    assert hosts_match._strip_option(argv, '--config') == ['--seed', '1', '--out', 'o']


def test_the_match_config_gets_the_topic_hardware_for_every_robot_and_the_opponents(tmp_path):
    target = tmp_path / 'match.yaml'
    assert hosts_match.topic_config(default_config_path(), target) == 5
    nodes = yaml.safe_load(target.read_text())['nodes']
    for key in ('sim', 'robot', 'opponents'):
        assert nodes[key]['params']['hw_backend'] == 'topic', key
    original = yaml.safe_load(default_config_path().read_text())['nodes']
    assert nodes['sim']['params']['scenario'] == original['sim']['params']['scenario']


def test_the_robot_node_wrapper_moves_each_robot_to_its_own_host(tmp_path):
    layout = hosts.HostSet(robot_count=2, tag='rr_9')
    hosts_match.write_robot_overlay(tmp_path, layout, 'static')
    marker = tmp_path / 'share' / 'ament_index' / 'resource_index' / 'packages' / 'roboroos_robot'
    assert marker.is_file()
    script = (tmp_path / 'lib' / 'roboroos_robot' / 'robot_node').read_text()
    assert '__ns:=/robot_1) ns=rr_9_r1; export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST; ' \
           'export ROS_STATIC_PEERS=10.213.0.1;' in script
    assert 'netns exec "$ns" ' in script and '/lib/roboroos_robot/robot_node "$@"' in script
    assert 'exit 2' in script   # a robot namespace the run does not have: refuse, not guess


def test_link_rates_are_medians_over_whole_periods_within_play():
    class Counters:
        robots = {0: None}

    log = hosts_match.LinkLog(Counters())
    log.samples[0] = [(0.0, 0, 0), (1.0, 1000, 10), (2.0, 4000, 20), (3.0, 5000, 30),
                      (9.0, 99999, 40)]
    rates = log.rates(0.0, 3.5)[0]
    assert rates['rx_median_Bps'] == 1000.0 and rates['rx_max_Bps'] == 3000.0
    assert rates['tx_median_Bps'] == 10.0 and rates['rx_total_bytes'] == 5000


def test_the_harness_runs_its_ip_and_tc_calls_outside_its_own_session():
    """Ctrl-C at a terminal signals the harness's process group: an `ip` call in that group
    would die with it, and its failure end the harness before it cleans up (a CI run exited 1,
    not 130)."""
    result = hosts._run(['sh', '-c', 'ps -o sid= -p $$'])
    assert int(result.stdout) != os.getsid(0)
