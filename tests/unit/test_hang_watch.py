"""A running node that says nothing while its input flows is killed and restarted
(roboroos_bringup.hang_watch, the supervisor's kill, match.py's watch over the PC's pipeline)."""
from types import SimpleNamespace

from test_match_shutdown import fake_package, wait_until

from roboroos_bringup import hang_watch, match
from roboroos_bringup.match_config import NodeSpec
from roboroos_bringup.supervisor import Supervisor
from roboroos_common import topics

HANG_S = hang_watch.HANG_S
NOW_S = 1000.0


def test_silent_since_its_start_while_its_input_flows_is_a_hang():
    assert hang_watch.hung(None, 100.0, 100.0 + HANG_S, 50.0, 100.0 + HANG_S)
    assert not hang_watch.hung(None, 100.0, 100.0 + HANG_S, 50.0, 100.0 + HANG_S - 0.1)


def test_output_since_the_start_counts_from_the_last_output():
    assert not hang_watch.hung(105.0, 100.0, 115.0, 50.0, 105.0 + HANG_S - 0.1)
    assert hang_watch.hung(105.0, 100.0, 115.0, 50.0, 105.0 + HANG_S)
    # output of an earlier incarnation does not count for the new one
    assert hang_watch.quiet_s(90.0, 100.0, 103.0) == 3.0


def test_a_recently_restarted_input_publisher_explains_the_silence():
    assert not hang_watch.hung(None, 100.0, 110.0, 100.0 + HANG_S - 1.0, 100.0 + HANG_S)


def test_a_node_whose_input_stopped_is_waiting_not_hung():
    now_s = 100.0 + HANG_S
    assert not hang_watch.hung(None, 100.0, None, 50.0, now_s)
    assert not hang_watch.hung(None, 100.0, now_s - hang_watch.INPUT_HEARD_S - 0.1, 50.0, now_s)
    assert hang_watch.hung(None, 100.0, now_s - hang_watch.INPUT_HEARD_S, 50.0, now_s)


def _pipeline_heard(**quiet_s) -> dict:
    """heard_s with every topic of the pipeline heard just now, less the quiet ones (s ago)."""
    heard = {topics.CAMERA_IMAGE: NOW_S, topics.VISION_FRAME: NOW_S,
             topics.MAPS_COMMANDS: NOW_S, '/robot_0/rf/packet': NOW_S,
             '/robot_1/rf/packet': NOW_S}
    for topic, ago_s in quiet_s.items():
        heard[topic.replace('__', '/')] = NOW_S - ago_s
    return heard


def _hung(heard_s, kills=None, started=None) -> list[str]:
    started = started or {}
    return [entry.node for entry, _ in hang_watch.hung_nodes(
        hang_watch.pipeline(2), heard_s, lambda node: started.get(node, 0.0), kills or {},
        NOW_S)]


def test_each_stage_of_the_pipeline_is_judged_on_its_own_input_and_output():
    assert _hung(_pipeline_heard()) == []
    silent_maps = _pipeline_heard(**{'__maps__commands': HANG_S})
    assert _hung(silent_maps) == ['maps']
    # RF hangs only when no robot's packets come, not when the channel drops one robot's
    one_lost = _pipeline_heard(**{'__robot_0__rf__packet': 3 * HANG_S})
    assert _hung(one_lost) == []
    none_sent = _pipeline_heard(**{'__robot_0__rf__packet': HANG_S,
                                   '__robot_1__rf__packet': HANG_S})
    assert _hung(none_sent) == ['rf']
    # maps silent because vision is: vision is the hung one, maps waits for its input
    silent_vision = _pipeline_heard(**{'__vision__frame': 2 * HANG_S,
                                       '__maps__commands': 2 * HANG_S})
    assert _hung(silent_vision) == ['vision']


def test_a_node_killed_max_kills_times_is_left_alone_and_an_absent_one_is_not_watched():
    silent_maps = _pipeline_heard(**{'__maps__commands': HANG_S})
    assert _hung(silent_maps, kills={'maps': hang_watch.MAX_KILLS - 1}) == ['maps']
    assert _hung(silent_maps, kills={'maps': hang_watch.MAX_KILLS}) == []
    # no vision process running: maps's input has no publisher, so maps is not judged
    assert [entry.node for entry, _ in hang_watch.hung_nodes(
        hang_watch.pipeline(2), silent_maps, lambda node: None if node == 'vision' else 0.0,
        {}, NOW_S)] == []


def test_a_hung_node_is_killed_and_restarted_and_a_working_one_is_not(tmp_path, monkeypatch):
    prefix = tmp_path / 'prefix'
    fake_package(prefix / 'vision', 'pkg_v', 'node', 'exec sleep 60')
    fake_package(prefix / 'camera', 'pkg_c', 'node', 'exec sleep 60')
    monkeypatch.setenv('AMENT_PREFIX_PATH', f'{prefix / "vision"}:{prefix / "camera"}')
    specs = [NodeSpec('vision', 'pkg_v', 'node', 'vision', None, {}),
             NodeSpec('camera', 'pkg_c', 'node', 'camera', None, {})]
    supervisor = Supervisor(specs, 7, tmp_path / 'out', restart_delay_s=0.05,
                            shm_dir=str(tmp_path / 'shm'))
    (tmp_path / 'out').mkdir()
    supervisor.start_all()
    watched, kills = hang_watch.pipeline(5), {}
    try:
        later_s = supervisor.started_at('vision') + HANG_S + 1.0
        talking = SimpleNamespace(heard_s={topics.CAMERA_IMAGE: later_s,
                                           topics.VISION_FRAME: later_s})
        match._kill_hung(watched, talking, supervisor, kills, later_s)
        supervisor.poll()
        assert supervisor.restarts()['vision'] == 0
        silent = SimpleNamespace(heard_s={topics.CAMERA_IMAGE: later_s})
        match._kill_hung(watched, silent, supervisor, kills, later_s)
        wait_until(lambda: supervisor.poll() or supervisor.restarts()['vision'], 10.0,
                   'vision restarted')
    finally:
        supervisor.stop_all(timeout_s=0.5)
    assert supervisor.restarts() == {'vision': 1, 'camera': 0}
    assert kills == {'vision': 1}
    assert any('vision sent no frame for' in event and 'killed to be restarted' in event
               and '/camera/image_raw' in event for event in supervisor.events)
