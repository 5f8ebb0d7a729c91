"""Stopping scripts/match.py with signals the way people do: Ctrl-C, then Ctrl-C again half a
second later while the first stop is under way (or SIGTERM from a service manager, then a Ctrl-C).
The second signal must not abort the stop: the match exits 128 + the first signal's number with
the reason in summary.md, its MCAP reads back, and no node process or /dev/shm hardware block of
the match is left (docs/architecture.md, Matches)."""
import json
import signal
import time

import pytest

from roboroos_bringup.recording import read_recording

pytestmark = pytest.mark.graph
SECOND_SIGNAL_AFTER_S = 0.5
STOP_TIMEOUT_S = 60.0


@pytest.mark.parametrize('first, second, expected_code', [
    (signal.SIGINT, signal.SIGINT, 130),
    (signal.SIGTERM, signal.SIGINT, 143),
], ids=['sigint-sigint', 'sigterm-sigint'])
def test_a_second_signal_during_the_stop_does_not_abort_it(tmp_path, start_match, first,
                                                           second, expected_code):
    out = tmp_path / 'match'
    match = start_match(out, ['--halves', '1', '--half-length-s', '30', '--opponents', 'wander',
                              '--seed', '3', '--wall-limit-s', '150'])
    try:
        match.wait_playing()
        time.sleep(2.0)   # robots moving, the MCAP well under way
        match.signal(first)
        time.sleep(SECOND_SIGNAL_AFTER_S)
        assert match.process.poll() is None, 'the match ended before the second signal'
        match.signal(second)
        code = match.process.wait(timeout=STOP_TIMEOUT_S)
    finally:
        # whatever happened, leave nothing behind (and remember what there was to clean up)
        leftovers, leftover_blocks = match.cleanup()
    console = match.console
    text = console.read_text()
    assert 'Fatal Python error' not in text, text[-3000:]
    assert 'Traceback' not in text, text[-3000:]
    assert code == expected_code, text[-3000:]
    name = signal.Signals(first).name
    summary = (out / 'summary.md').read_text()
    assert f'stopped by {name} at ' in summary and '(during play)' in summary, summary
    assert f'{signal.Signals(second).name} at ' in match.log() and 'ignored' in match.log()
    assert json.loads((out / 'summary.json').read_text())['failure'].startswith(
        f'stopped by {name}')
    recording = read_recording(out / 'match.mcap')
    assert len(recording['/referee/state']) > 0 and len(recording['/sim/ground_truth']) > 10
    for key, entry in json.loads((out / 'processes.json').read_text()).items():
        assert not entry['alive'], key
    assert leftovers == []
    assert leftover_blocks == []
