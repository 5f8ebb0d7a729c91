"""A tournament's matches on Dask distributed: one match per task, each row on disk as it lands.

The client (this process) reads the rows already in rows/ and submits only the matches without
one (a timed-out match is played again: its outcome was the machine's, not the match's), so a
tournament stopped at any point goes on where it was. The client writes each row as its task
finishes (tournament.run_match on the worker returns it), so workers on other hosts need no
shared folder; a task that fails as a whole (its worker died, KilledWorker) becomes a failed row
too. The cluster: by default a LocalCluster of single-threaded worker processes (an arena match is
one Python thread; OpenCV is on one thread, docs/arena.md), or any running scheduler.
"""
import contextlib
import json
import os
from pathlib import Path

from dask.distributed import Client, LocalCluster, as_completed, get_worker
from tqdm import tqdm

from .tournament import (
    ERROR,
    OK,
    MatchSpec,
    TournamentError,
    failed_row,
    run_match,
)

ROWS_FOLDER = 'rows'
CONNECT_TIMEOUT_S = 10.0


def row_path(out_dir: Path, spec: MatchSpec) -> Path:
    return out_dir / ROWS_FOLDER / f'{spec.key}.json'


def finished_row(out_dir: Path, spec: MatchSpec) -> dict | None:
    """The spec's row on disk if it is of this very match and final (MatchSpec.kept_row)."""
    return spec.kept_row(row_path(out_dir, spec))


def write_json(path: Path, document) -> None:
    """document as JSON at path, written whole or not at all (a run killed mid-write leaves no
    half file to be read as a row)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    partial = path.with_name(path.name + '.partial')
    partial.write_text(json.dumps(document, indent=1))
    os.replace(partial, path)


def play_task(spec: MatchSpec) -> dict:
    """The task: the match's row, with the worker that played it."""
    return run_match(spec) | {'worker': get_worker().address}


@contextlib.contextmanager
def cluster_client(scheduler: str | None, workers: int,
                   connect_timeout_s: float = CONNECT_TIMEOUT_S):
    """A client of the scheduler at that address, or of a new LocalCluster of `workers`
    single-threaded worker processes (closed on exit).

    Raises:
        TournamentError: no scheduler answered at the address within connect_timeout_s.
    """
    if scheduler is None:
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            yield client
        return
    try:
        client = Client(scheduler, timeout=connect_timeout_s)
    except OSError as error:
        raise TournamentError(f'scheduler: none answered at {scheduler} within '
                              f'{connect_timeout_s:g} s ({error})') from error
    with client:
        yield client


def play(specs: list[MatchSpec], out_dir: Path, client_factory, progress: bool = True):
    """Play every spec without a finished row; returns (rows in spec order, rows played now).

    client_factory: () -> context manager of a dask Client; entered only when a match is due.
    """
    rows = {spec.key: finished_row(out_dir, spec) for spec in specs}
    due = [spec for spec in specs if rows[spec.key] is None]
    played = []
    if due:
        failures = sum(row['status'] != OK for row in rows.values() if row is not None)
        bar = tqdm(total=len(specs), initial=len(specs) - len(due), unit='match',
                   disable=not progress, dynamic_ncols=True)
        bar.set_postfix(failed=failures)
        with bar, client_factory() as client:
            futures = {client.submit(play_task, spec, pure=False): spec for spec in due}
            for future in as_completed(futures):
                spec = futures[future]
                try:
                    row = future.result()
                except Exception as error:  # noqa: BLE001 - KilledWorker, a lost task...
                    row = failed_row(spec, ERROR, f'task failed: {type(error).__name__}: '
                                                  f'{error}')
                write_json(row_path(out_dir, spec), row)
                rows[spec.key] = row
                played.append(row)
                failures += row['status'] != OK
                bar.set_postfix(failed=failures)
                bar.update()
    return [rows[spec.key] for spec in specs], played
