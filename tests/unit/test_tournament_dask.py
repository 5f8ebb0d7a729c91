"""Tournaments on Dask (roboroos_arena.tournament_dask, scripts/tournament.py): a local cluster of
two workers plays a tiny tournament and a re-run plays nothing new and gives the same results; a
failing and a timed-out match are rows of the table, not the end of it; and the same tournament
runs on a scheduler and two workers started as separate processes. Each match is one 1 s half
with the vision model (~1 s of CPU).
"""
import contextlib
import dataclasses
import json
import os
import signal
import socket
import subprocess
import sys
from pathlib import Path

import pytest
from dask.distributed import Client

from roboroos_arena import tournament, tournament_cli, tournament_dask

TINY = ['--pairings', 'improved:chaser', 'paper:static', '--matches', '2',
        '--half-length-s', '1', '--halves', '1', '--vision', 'model', '--quiet']
DASK = Path(sys.executable).parent / 'dask'


def rows_of(out: Path) -> dict:
    return {path.name: json.loads(path.read_text()) for path in (out / 'rows').glob('*.json')}


def test_a_local_cluster_plays_the_tournament_and_a_rerun_only_what_is_missing(tmp_path,
                                                                                capsys):
    out = tmp_path / 't'
    assert tournament_cli.main(TINY + ['--workers', '2', '--out', str(out)]) == 0
    rows = rows_of(out)
    assert len(rows) == 4 and all(row['status'] == 'ok' for row in rows.values())
    assert len({row['worker'] for row in rows.values()}) == 2
    assert 'played 4 matches now (0 were done)' in capsys.readouterr().out
    results = json.loads((out / 'results.json').read_text())
    assert [(line['pairing'], line['played'], line['failed']) for line in results['table']] == \
        [('improved:chaser', 2, 0), ('paper:static', 2, 0)]
    assert [m['seed'] for m in results['matches']] == \
        [s.seed for s in tournament.match_specs(tournament.TournamentSettings(
            (tournament.Pairing('improved', 'chaser'), tournament.Pairing('paper', 'static')),
            2, 1.0, 1, vision='model'))]
    first = (out / 'results.json').read_bytes()
    table = (out / 'results.csv').read_text().splitlines()
    assert [line.split(',')[:3] for line in table[1:]] == \
        [['improved:chaser', '2', '2'], ['paper:static', '2', '2']]
    assert (out / 'results.png').read_bytes().startswith(b'\x89PNG')
    written = {path: path.stat().st_mtime_ns for path in (out / 'rows').iterdir()}

    assert tournament_cli.main(TINY + ['--workers', '2', '--out', str(out)]) == 0
    assert 'played 0 matches now (4 were done)' in capsys.readouterr().out
    assert {path: path.stat().st_mtime_ns for path in (out / 'rows').iterdir()} == written
    assert (out / 'results.json').read_bytes() == first

    (out / 'rows' / 'paper_static-001.json').unlink()
    assert tournament_cli.main(TINY + ['--workers', '2', '--out', str(out)]) == 0
    printed = capsys.readouterr().out
    assert 'played 1 matches now (3 were done)' in printed
    assert (out / 'results.md').read_text() in printed
    assert (out / 'results.json').read_bytes() == first     # the same match, replayed exactly
    assert (out / 'results.csv').read_text().splitlines() == table


def test_a_failing_and_a_timed_out_match_are_rows_not_the_end(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('robot: {look_ahead_cells: -1}\n')
    settings = tournament.TournamentSettings(
        (tournament.Pairing('improved', 'chaser'), tournament.Pairing(str(bad), 'chaser')),
        2, 1.0, 1, vision='model')
    specs = tournament.match_specs(settings)
    specs[2] = dataclasses.replace(specs[2], timeout_s=1e-6)   # improved, index 1
    factory = lambda: tournament_dask.cluster_client(None, 2)  # noqa: E731
    rows, played = tournament_dask.play(specs, tmp_path / 't', factory, progress=False)
    assert [row['status'] for row in rows] == ['ok', 'error', 'timeout', 'error']
    assert 'look_ahead_cells -1' in rows[1]['error'] and rows[1]['seed'] == specs[1].seed
    improved, broken = tournament.aggregate(specs, rows, settings.seed)
    assert (improved.played, improved.failed, broken.played, broken.failed) == (1, 1, 0, 2)
    failed = tournament.failures(specs, rows)
    assert [(f['index'], f['status'], f['seed']) for f in failed] == \
        [(0, 'error', specs[1].seed), (1, 'timeout', specs[2].seed), (1, 'error', specs[3].seed)]
    # a timeout is the machine's, not the match's: it is played again; an error is final
    again, replayed = tournament_dask.play(specs, tmp_path / 't', factory, progress=False)
    assert [row['key'] for row in replayed] == [specs[2].key]
    assert again[1] == rows[1]


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def stop(process: subprocess.Popen) -> None:
    """SIGTERM to the process group it leads (the worker's nanny and its worker), then SIGKILL."""
    if process.poll() is not None:
        return
    os.killpg(process.pid, signal.SIGTERM)
    try:
        process.wait(timeout=10)
    except subprocess.TimeoutExpired:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=10)


def test_no_scheduler_at_the_address_is_refused_naming_it():
    address = f'tcp://127.0.0.1:{free_port()}'
    with pytest.raises(tournament.TournamentError, match=f'scheduler: none answered at {address}'):
        with tournament_dask.cluster_client(address, 1, connect_timeout_s=1.0):
            pass


def test_a_scheduler_and_two_workers_in_their_own_processes_play_it(tmp_path, capsys):
    port = free_port()
    address = f'tcp://127.0.0.1:{port}'
    logs = tmp_path / 'logs'
    logs.mkdir()
    commands = [[str(DASK), 'scheduler', '--host', '127.0.0.1', '--port', str(port),
                 '--no-dashboard']] + [
        [str(DASK), 'worker', address, '--nthreads', '1', '--host', '127.0.0.1',
         '--no-dashboard', '--name', f'w{n}'] for n in (1, 2)]
    processes = []
    with contextlib.ExitStack() as stack:
        try:
            for n, command in enumerate(commands):
                log = stack.enter_context(open(logs / f'{n}.log', 'w'))
                processes.append(subprocess.Popen(command, stdout=log, stderr=log,
                                                  start_new_session=True))
            with Client(address, timeout=20) as client:
                client.wait_for_workers(2, timeout=30)
                names = {info['name'] for info in client.scheduler_info()['workers'].values()}
            assert names == {'w1', 'w2'}
            out = tmp_path / 't'
            assert tournament_cli.main(TINY + ['--scheduler', address, '--out', str(out)]) == 0
            rows = rows_of(out)
            assert len(rows) == 4 and all(row['status'] == 'ok' for row in rows.values())
            assert len({row['worker'] for row in rows.values()}) == 2
            assert f'on {address}' in capsys.readouterr().out
        finally:
            for process in reversed(processes):
                stop(process)
    assert all(process.poll() is not None for process in processes)
