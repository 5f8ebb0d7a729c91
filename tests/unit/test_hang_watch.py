"""A running node that says nothing is killed and restarted (roboroos_bringup.hang_watch, the
supervisor's kill, match.py's watch over vision)."""
import time
from types import SimpleNamespace

from test_match_shutdown import fake_package, wait_until

from roboroos_bringup import hang_watch, match
from roboroos_bringup.match_config import NodeSpec
from roboroos_bringup.supervisor import Supervisor

HANG_S = hang_watch.VISION_HANG_S


def test_silent_since_its_start_while_the_upstream_ran_is_a_hang():
    assert hang_watch.hung(None, 100.0, 50.0, 100.0 + HANG_S, HANG_S)
    assert not hang_watch.hung(None, 100.0, 50.0, 100.0 + HANG_S - 0.1, HANG_S)


def test_output_since_the_start_counts_from_the_last_output():
    assert not hang_watch.hung(105.0, 100.0, 50.0, 105.0 + HANG_S - 0.1, HANG_S)
    assert hang_watch.hung(105.0, 100.0, 50.0, 105.0 + HANG_S, HANG_S)
    # output of an earlier incarnation does not count for the new one
    assert hang_watch.quiet_s(90.0, 100.0, 103.0) == 3.0


def test_a_recently_restarted_upstream_explains_the_silence():
    assert not hang_watch.hung(None, 100.0, 100.0 + HANG_S - 1.0, 100.0 + HANG_S, HANG_S)


def test_a_hung_vision_is_killed_and_restarted_and_a_working_one_is_not(tmp_path, monkeypatch):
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
    try:
        started_s = supervisor.started_at('vision')
        talking = SimpleNamespace(vision_last_s=started_s + HANG_S)
        match._kill_hung_vision(talking, supervisor, started_s + HANG_S + 1.0)
        supervisor.poll()
        assert supervisor.restarts()['vision'] == 0
        silent = SimpleNamespace(vision_last_s=None)
        match._kill_hung_vision(silent, supervisor, time.monotonic() + HANG_S)
        wait_until(lambda: supervisor.poll() or supervisor.restarts()['vision'], 10.0,
                   'vision restarted')
    finally:
        supervisor.stop_all(timeout_s=0.5)
    assert supervisor.restarts() == {'vision': 1, 'camera': 0}
    assert any('vision sent no frame for' in event and 'killed to be restarted' in event
               for event in supervisor.events)
