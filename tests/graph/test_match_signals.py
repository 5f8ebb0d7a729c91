"""Stopping scripts/match.py with signals the way people do: Ctrl-C, then Ctrl-C again half a
second later while the first stop is under way (or SIGTERM from a service manager, then a Ctrl-C).
The second signal must not abort the stop: the match exits 128 + the first signal's number with
the reason in summary.md, its MCAP reads back, and no node process or /dev/shm hardware block of
the match is left (docs/architecture.md, Matches)."""
import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from roboroos_bringup.recording import read_recording
from roboroos_common import hardware_interface

pytestmark = pytest.mark.graph
REPO = Path(__file__).resolve().parents[2]
SECOND_SIGNAL_AFTER_S = 0.5
STOP_TIMEOUT_S = 60.0


def log_text(out: Path) -> str:
    path = out / 'match.log'
    return path.read_text() if path.exists() else ''


@pytest.mark.parametrize('first, second, expected_code', [
    (signal.SIGINT, signal.SIGINT, 130),
    (signal.SIGTERM, signal.SIGINT, 143),
], ids=['sigint-sigint', 'sigterm-sigint'])
def test_a_second_signal_during_the_stop_does_not_abort_it(tmp_path, allocate_domain_id,
                                                           find_node_processes, first,
                                                           second, expected_code):
    out = tmp_path / 'match'
    domain_id = allocate_domain_id()
    argv = [sys.executable, str(REPO / 'scripts' / 'match.py'), '--out', str(out),
            '--domain-id', str(domain_id), '--halves', '1', '--half-length-s', '30',
            '--opponents', 'wander', '--seed', '3', '--wall-limit-s', '150']
    out.mkdir()
    console = out / 'console.txt'   # a file, not a pipe: a full pipe would stall the match
    with console.open('w') as console_file:
        process = subprocess.Popen(argv, stdout=console_file, stderr=subprocess.STDOUT,
                                   cwd=REPO, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while ' PLAY ' not in log_text(out):
            assert process.poll() is None, console.read_text()[-3000:]
            assert time.monotonic() < deadline, 'the match never played:\n' + log_text(out)
            time.sleep(0.5)
        time.sleep(2.0)   # robots moving, the MCAP well under way
        os.killpg(process.pid, first)    # the match alone is in its group, as at a terminal
        time.sleep(SECOND_SIGNAL_AFTER_S)
        assert process.poll() is None, 'the match ended before the second signal'
        os.killpg(process.pid, second)
        code = process.wait(timeout=STOP_TIMEOUT_S)
    finally:
        # whatever happened, leave nothing behind (and remember what there was to clean up)
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        deadline = time.monotonic() + 2.0   # a process SIGKILLed a moment ago may still be dying
        while (leftovers := find_node_processes({str(domain_id)})) and time.monotonic() < deadline:
            time.sleep(0.1)
        for pid, _, _ in leftovers:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(pid, signal.SIGKILL)   # each node leads its own session
        leftover_blocks = hardware_interface.run_blocks(f'm{domain_id}')
        for path in leftover_blocks:
            path.unlink(missing_ok=True)
    text = console.read_text()
    assert 'Fatal Python error' not in text, text[-3000:]
    assert 'Traceback' not in text, text[-3000:]
    assert code == expected_code, text[-3000:]
    name = signal.Signals(first).name
    summary = (out / 'summary.md').read_text()
    assert f'stopped by {name} at ' in summary and '(during play)' in summary, summary
    assert f'{signal.Signals(second).name} at ' in log_text(out) and 'ignored' in log_text(out)
    assert json.loads((out / 'summary.json').read_text())['failure'].startswith(
        f'stopped by {name}')
    recording = read_recording(out / 'match.mcap')
    assert len(recording['/referee/state']) > 0 and len(recording['/sim/ground_truth']) > 10
    for key, entry in json.loads((out / 'processes.json').read_text()).items():
        assert not entry['alive'], key
    assert leftovers == []
    assert leftover_blocks == []
