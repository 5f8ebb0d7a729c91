#!/usr/bin/env python3
"""Tournament scaling: the same matches on a local Dask cluster of 1 and of 2 workers.

    .venv/bin/python scripts/bench_tournament.py [--matches 8] [--pairing improved:chaser]
        [--half-length-s 30] [--halves 2] [--vision model] [--workers 1 2]

Plays the matches from scratch once per worker count (each in a fresh folder, so nothing is
skipped), checks that every count gave the same rows (the tournament is a pure function of its
settings), and prints a table: wall time, the CPU the matches used, the speed-up over one worker
and the throughput in matches per core-hour (matches / (wall hours x workers)). Target (issue
14): >= 1.8x on 2 workers on this 2-core machine. Run it with nothing else busy: the wall time is
what it measures.
"""
import argparse
import functools
import sys
import tempfile
import time
from pathlib import Path

from roboroos_arena import tournament_dask
from roboroos_arena.config import VISION_MODES
from roboroos_arena.tournament import (
    MACHINE_FIELDS,
    OK,
    TournamentSettings,
    match_specs,
    parse_pairing,
)
from roboroos_arena.tournament_cli import flag_named
from roboroos_bringup.flag_types import at_least


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--matches', type=int, default=8,
                        help='matches played on each worker count (default 8)')
    parser.add_argument('--pairing', default='improved:chaser',
                        help='VARIANT:OPPONENT of every match (default improved:chaser)')
    parser.add_argument('--half-length-s', type=float, default=30.0,
                        help='playing time per half, s (default 30)')
    parser.add_argument('--halves', type=int, default=2, help='halves (default 2)')
    parser.add_argument('--vision', choices=VISION_MODES, default='model',
                        help="'model' (default) or 'render'")
    parser.add_argument('--workers', type=at_least(int, 1), nargs='+', default=[1, 2],
                        help='worker counts to compare, the first is the reference '
                             '(default 1 2)')
    parser.add_argument('--seed', type=int, default=1, help='tournament seed (default 1)')
    args = parser.parse_args()
    settings = TournamentSettings((parse_pairing(args.pairing),), args.matches,
                                  args.half_length_s, args.halves, args.seed, args.vision)
    errors = settings.validate()
    if errors:
        parser.error('; '.join(flag_named(error) for error in errors))
    specs = match_specs(settings)
    results = []
    for workers in args.workers:
        with tempfile.TemporaryDirectory(prefix='bench_tournament_') as folder:
            started_s = time.monotonic()
            rows, _ = tournament_dask.play(
                specs, Path(folder), functools.partial(tournament_dask.cluster_client, None,
                                                       workers), progress=False)
            wall_s = time.monotonic() - started_s
        failed = sum(row['status'] != OK for row in rows)
        cpu_s = sum(row.get('cpu_s', 0.0) for row in rows)
        outcome = [{k: v for k, v in row.items() if k not in MACHINE_FIELDS} for row in rows]
        results.append((workers, wall_s, cpu_s, failed, outcome))
        print(f'{workers} worker(s): {len(rows)} matches in {wall_s:.1f} s wall, '
              f'{cpu_s:.1f} s CPU in the matches, {failed} failed', flush=True)
    reference = results[0]
    same = all(outcome == reference[4] for *_, outcome in results)
    print(f'\n{args.matches} matches of {args.pairing}, {args.halves} x {args.half_length_s:g} s, '
          f'vision {args.vision}, seed {args.seed}; rows identical on every worker count: '
          f'{"yes" if same else "NO"}\n')
    print('| workers | wall s | CPU s in matches | failed | speed-up | matches per core-hour |\n'
          '|---|---|---|---|---|---|')
    for workers, wall_s, cpu_s, failed, _ in results:
        print(f'| {workers} | {wall_s:.1f} | {cpu_s:.1f} | {failed} | '
              f'{reference[1] / wall_s:.2f}x | {len(specs) / (wall_s / 3600.0 * workers):.0f} |')
    return 0 if same and not any(failed for _, _, _, failed, _ in results) else 1


if __name__ == '__main__':
    sys.exit(main())
