"""Stopping a match: the supervisor's restarts keep the crash in the node's log, its stop leaves no
hardware block in /dev/shm, and match.py's signal handling turns any number of SIGINT/SIGTERM
into one clean stop (roboroos_bringup.supervisor, roboroos_bringup.match.StopSignals)."""
import os
import signal
import time
from pathlib import Path
from types import SimpleNamespace

import pytest

from roboroos_bringup import hang_watch, match, monitor
from roboroos_bringup.match import StopSignals
from roboroos_bringup.match_config import NodeSpec
from roboroos_bringup.supervisor import Supervisor
from roboroos_common import hardware_interface


def fake_package(root: Path, package: str, executable: str, script: str) -> Path:
    """An ament prefix holding one executable shell script (see tests/unit/test_launching.py)."""
    marker = root / 'share' / 'ament_index' / 'resource_index' / 'packages' / package
    marker.parent.mkdir(parents=True)
    marker.write_text('')
    (root / 'lib' / package).mkdir(parents=True)
    path = root / 'lib' / package / executable
    path.write_text('#!/bin/sh\n' + script + '\n')
    path.chmod(0o755)
    return root


def wait_until(condition, timeout_s: float, what: str) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f'{what} not within {timeout_s} s'
        time.sleep(0.05)


def test_a_restarted_node_keeps_the_crash_that_restarted_it_in_its_log(tmp_path, monkeypatch):
    # the first run crashes with a traceback; every later one stays up
    script = ('if [ -e "$0.ran" ]; then echo "up again"; exec sleep 60; fi; touch "$0.ran"; '
              'echo "Traceback (most recent call last): boom" >&2; exit 1')
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(fake_package(tmp_path / 'prefix', 'pkg', 'node',
                                                             script)))
    spec = NodeSpec('crasher', 'pkg', 'node', 'crasher', None, {})
    supervisor = Supervisor([spec], 7, tmp_path / 'out', restart_delay_s=0.1,
                            shm_dir=str(tmp_path / 'shm'))
    (tmp_path / 'out').mkdir()
    supervisor.start_all()
    try:
        wait_until(lambda: supervisor.poll() or supervisor.restarts()['crasher'], 10.0,
                   'a restart')
        log = supervisor.running['crasher'].process.log_path
        wait_until(lambda: 'up again' in log.read_text(), 10.0, 'the restarted node\'s output')
    finally:
        supervisor.stop_all(timeout_s=0.5)
    text = log.read_text()
    assert 'Traceback (most recent call last): boom' in text
    assert text.index('boom') < text.index('restart #1') < text.index('up again')


def test_a_node_that_keeps_failing_at_start_is_given_up_and_fails_the_match(tmp_path,
                                                                             monkeypatch):
    script = 'echo "cannot start: bad parameter" >&2; exit 3'
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(fake_package(tmp_path / 'prefix', 'pkg', 'node',
                                                             script)))
    spec = NodeSpec('broken', 'pkg', 'node', 'broken', None, {})
    supervisor = Supervisor([spec], 7, tmp_path / 'out', restart_delay_s=0.01,
                            max_quick_failures=3, shm_dir=str(tmp_path / 'shm'))
    (tmp_path / 'out').mkdir()
    supervisor.start_all()
    try:
        assert supervisor.failure is None
        wait_until(lambda: supervisor.poll() is not None and supervisor.failure, 10.0,
                   'the supervisor giving up')
        for _ in range(20):                     # and it stays given up: no restart loop
            supervisor.poll()
            time.sleep(0.02)
    finally:
        supervisor.stop_all(timeout_s=0.5)
    assert supervisor.restarts()['broken'] == 2          # started 3 times, exited 3 times
    assert 'broken exited 3 times in a row' in supervisor.failure
    assert 'last exit code 3' in supervisor.failure
    assert any('not restarted again' in event for event in supervisor.events)


def test_stopping_removes_the_blocks_a_killed_simulator_left(tmp_path):
    shm = tmp_path / 'shm'
    shm.mkdir()
    ours = [shm / hardware_interface.block_name('m7', team, robot_id)
            for team in ('ours', 'theirs') for robot_id in range(5)]
    others = [shm / hardware_interface.block_name('m70', 'ours', 1), shm / 'unrelated']
    for path in ours + others:
        path.write_bytes(b'\0')
    specs = [NodeSpec('sim', 'roboroos_sim', 'sim_node', 'sim', None, {'hw_run_id': 'm7'})]
    out = tmp_path / 'out'
    out.mkdir()
    Supervisor(specs, 7, out, shm_dir=str(shm)).stop_all()
    assert sorted(shm.iterdir()) == sorted(others)


def test_an_empty_run_id_means_the_ros_domain(tmp_path):
    shm = tmp_path / 'shm'
    shm.mkdir()
    (shm / hardware_interface.block_name('7', 'ours', 0)).write_bytes(b'\0')
    specs = [NodeSpec('sim', 'roboroos_sim', 'sim_node', 'sim', None, {'hw_run_id': ''})]
    out = tmp_path / 'out'
    out.mkdir()
    Supervisor(specs, 7, out, shm_dir=str(shm)).stop_all()
    assert list(shm.iterdir()) == []


@pytest.fixture
def stop_signals():
    stop = StopSignals(time.monotonic())
    yield stop
    stop.restore()


def deliver(signum: int) -> None:
    """Send signum to this process and give the main thread a moment to run the handler."""
    os.kill(os.getpid(), signum)
    time.sleep(0.05)


def test_the_first_signal_asks_for_a_stop_and_no_exception_is_raised(stop_signals):
    assert not stop_signals.requested
    deliver(signal.SIGINT)     # a KeyboardInterrupt here would fail the test
    assert stop_signals.requested
    assert stop_signals.exit_code() == 130
    assert stop_signals.reason('during play').startswith('stopped by SIGINT at ')
    assert stop_signals.reason('during play').endswith(' s (during play)')


def test_signals_after_the_first_are_noted_and_ignored(stop_signals):
    deliver(signal.SIGTERM)
    stop_signals.begin_stop()
    deliver(signal.SIGINT)
    deliver(signal.SIGTERM)
    assert stop_signals.exit_code() == 143
    assert 'SIGTERM' in stop_signals.reason('during play')
    assert [signum for signum, _ in stop_signals.ignored] == [signal.SIGINT, signal.SIGTERM]


def test_a_signal_once_the_stop_has_begun_does_not_count(stop_signals):
    stop_signals.begin_stop()    # full time was reached; Ctrl-C during the stop
    deliver(signal.SIGINT)
    assert not stop_signals.requested
    assert len(stop_signals.ignored) == 1


def test_restore_gives_the_handlers_back():
    before = signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)
    stop = StopSignals(time.monotonic())
    assert signal.getsignal(signal.SIGINT) != before[0]
    stop.restore()
    assert (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before


def test_play_and_the_wait_for_the_graph_end_on_a_stop_signal(monkeypatch, stop_signals):
    polls = []

    def poll():
        polls.append(1)
        if len(polls) == 3:
            deliver(signal.SIGINT)

    monkeypatch.setattr(match.time, 'sleep', lambda s: None)
    supervisor = SimpleNamespace(poll=poll, failure=None, started_at=lambda key: None)
    view = SimpleNamespace(failure=None, node=SimpleNamespace(snapshot=monitor.MatchView),
                           node_names=set)
    assert match._play(view, supervisor, wall_limit_s=60.0, stop=stop_signals,
                       watched=hang_watch.pipeline(5)) is None
    assert len(polls) == 3 and stop_signals.requested
    specs = [NodeSpec('sim', 'roboroos_sim', 'sim_node', 'sim', None, {})]
    assert match._wait_for_graph(view, supervisor, specs, 60.0, stop_signals) is None
    assert len(polls) == 3
