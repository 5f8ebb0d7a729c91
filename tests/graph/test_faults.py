"""Faults of a playing match (issue 19): kill -9 of every node, then SIGSTOP of every node for
2 s. After each the node's output flows again (roboroos_bringup.faults measures how
soon), play goes on, and the match stops cleanly at the end: the report's score is the
referee's, the MCAP reads back, and no process, hardware block or unused Fast DDS file of the
match is left. The recovery table is printed (pytest -s) and written to recovery.md. Last, MAPS
is stopped for good, as a node whose reader is stuck would run and say nothing: the match's hang
watch (roboroos_bringup/hang_watch.py) kills it and the supervisor starts it again."""
import os
import signal
import time
from pathlib import Path

import pytest

from roboroos_bringup import hang_watch
from roboroos_bringup.faults import FaultProbe, recovery_table, run_faults, watched_topic
from roboroos_bringup.recording import read_recording
from roboroos_common import dds_shm, topics

pytestmark = pytest.mark.graph
NODES = ['sim', 'camera', 'referee', 'opponents', 'vision', 'maps', 'rf',
         'robot_0', 'robot_1', 'robot_2', 'robot_3', 'robot_4']
KILLS = ['camera', 'vision', 'maps', 'rf', 'referee', 'opponents', 'robot_0', 'robot_2',
         'robot_4', 'robot_1', 'robot_3', 'sim']
STOPS = NODES
# restart back-off 0.5 s, start-up and discovery on a loaded machine; the opponents recover when
# their robots drive again, which after a goal waits out the pause, placement and kickoff
RECOVERY_LIMIT_S = 40.0


def log_tail(out: Path, node: str, lines: int = 25) -> str:
    """The end of a node's log (robots' logs are named robot_<id>_robot.log)."""
    for name in (f'{node}.log', f'{node}_robot.log'):
        path = out / 'logs' / name
        if path.exists():
            return f'--- {name} ---\n' + '\n'.join(path.read_text().splitlines()[-lines:]) + '\n'
    return f'--- no log of {node} ---\n'


def pid_of(probe: FaultProbe, node: str) -> int | None:
    """The node's pid in processes.json; None when the file has no entry or is being written."""
    try:
        return probe.pid(node)
    except (KeyError, ValueError):
        return None


def modified_before(path: Path, time_s: float) -> bool:
    try:
        return path.stat().st_mtime < time_s
    except FileNotFoundError:
        return False


def test_every_node_recovers_from_kill_and_stop_and_the_match_ends_clean(tmp_path, start_match):
    out = tmp_path / 'match'
    match = start_match(out, ['--halves', '1', '--half-length-s', '600', '--opponents', 'chaser',
                              '--seed', '4', '--wall-limit-s', '900'])
    probe, stop_s = None, time.time()
    try:
        match.wait_playing()
        probe = FaultProbe(match.domain_id, out, NODES)
        time.sleep(3.0)
        results = run_faults(probe, KILLS, STOPS, timeout_s=RECOVERY_LIMIT_S + 10)
        table = recovery_table(results)
        (tmp_path / 'recovery.md').write_text(table + '\n')
        print('\n' + table)
        slow = [r for r in results if r.recovery_s is None or r.recovery_s > RECOVERY_LIMIT_S]
        assert not slow, (f'did not recover within {RECOVERY_LIMIT_S} s:\n{table}\n'
                          + ''.join(log_tail(out, r.node) for r in slow))
        # robot 1's packets flow again at vision's frame rate: one a frame, less the RF model's
        # 2 + 2 % loss (a loaded machine slows vision, and the packets with it, to 10-12 Hz)
        packets, frames = watched_topic('rf')[0], watched_topic('vision')[0]
        before = len(probe.arrivals(packets)), len(probe.arrivals(frames))
        time.sleep(2.0)
        sent = len(probe.arrivals(packets)) - before[0]
        seen = len(probe.arrivals(frames)) - before[1]
        assert seen > 10 and sent > 0.7 * seen, \
            f'after the faults, in 2 s: {seen} vision frames, {sent} packets to robot 1'
        stuck_pid = pid_of(probe, 'maps')
        os.killpg(stuck_pid, signal.SIGSTOP)
        stuck_s = time.monotonic()
        deadline_s = stuck_s + hang_watch.HANG_S + RECOVERY_LIMIT_S
        while pid_of(probe, 'maps') in (stuck_pid, None) and time.monotonic() < deadline_s:
            time.sleep(0.2)
        assert pid_of(probe, 'maps') not in (stuck_pid, None), \
            'the hang watch did not kill a maps that said nothing:\n' + match.log()
        commands = watched_topic('maps')[0]
        while (not [t for t in probe.arrivals(commands) if t > stuck_s + hang_watch.HANG_S]
               and time.monotonic() < deadline_s):
            time.sleep(0.2)
        assert [t for t in probe.arrivals(commands) if t > stuck_s + hang_watch.HANG_S], \
            'no command list from the restarted maps:\n' + log_tail(out, 'maps')
        assert match.process.poll() is None, 'the match ended during the faults:\n' + match.log()
        probe.close()                  # it maps the queues of every node it heard
        probe = None
        # Fast DDS unmaps a killed peer's segment some seconds after its participant is gone;
        # until then the match's clean-up at its stop must leave that file alone
        assert dds_shm.released_by(os.getpid(), timeout_s=20.0), dds_shm.files_used_by(os.getpid())
        stop_s = time.time()
        match.signal(signal.SIGINT)
        code = match.process.wait(timeout=60)
    finally:
        if probe is not None:
            probe.close()
        leftovers, leftover_blocks = match.cleanup()
    console = match.console
    text = console.read_text()
    assert 'Traceback' not in text, text[-3000:]
    assert code == 130, text[-3000:]
    assert 'maps sent no command list for' in text, text[-3000:]
    assert not leftovers, leftovers
    assert not leftover_blocks, leftover_blocks
    # unused at the match's stop, they would be gone; a later one is another process's
    left = [p for p in dds_shm.stale_files(min_age_s=0.0) if modified_before(p, stop_s - 1.0)]
    assert not left, f'Fast DDS files no process uses were left: {left}'
    recording = read_recording(out / 'match.mcap')
    last = recording[topics.REFEREE_STATE][-1][1]
    assert (out / 'score.txt').read_text().split() == [str(last.score_ours),
                                                       str(last.score_theirs)]
    summary = (out / 'summary.md').read_text()
    assert 'stopped by SIGINT' in summary
    restarts = summary.split('node restarts')[1].splitlines()[0]
    for key in KILLS:
        assert key in restarts, f'{key} was not restarted: {restarts}'
