"""scripts/tournament.py: pairings x seeds -> arena matches on Dask, and the table they give.

    scripts/tournament.py --pairings improved:chaser paper:chaser --matches 20 [--seed 1]
        [--half-length-s 60] [--halves 2] [--vision render|model] [--out DIR]
        [--scheduler tcp://HOST:PORT | --workers N] [--timeout-s S] [--match-folders]

Every setting is checked, and each pairing's match config built (a variant's bad value is
refused naming the node and the field), before anything runs (exit 2). The matches run on a
LocalCluster of --workers single-threaded processes, or on the cluster of --scheduler; each
finished match's row lands in DIR/rows/ (default out/tournament_seed<S>_<H>x<L>s_<vision>), and
the same command run again plays only what is missing. A pairing against a variant
(improved:paper) is team against team: a second roboroos team plays theirs. At the end
results.md (printed), results.json and results.csv, the same for the same command on any
machine, and the plot results.png (docs/tournaments.md).
"""
import argparse
import functools
import os
import re
import sys
import time
from pathlib import Path

from roboroos_bringup.match_config import MatchConfigError

from . import tournament_dask
from .config import VISION_MODES
from .tournament import (
    OK,
    TournamentError,
    TournamentSettings,
    aggregate,
    failures,
    match_specs,
    parse_pairing,
    results_csv,
    results_document,
    results_markdown,
    results_plot,
    spec_config,
)

SCHEDULER_ADDRESS = re.compile(r'^(tcp|tls)://[^\s:/]+:\d{1,5}$')


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--pairings', nargs='+', required=True, metavar='VARIANT:OPPONENT',
                        help="our variant ('paper', 'improved' or a YAML file of node "
                             "parameters) against 'static', 'wander' or 'chaser', or against "
                             "a second roboroos team of a variant ('improved:paper': team "
                             'against team) (required, no default)')
    parser.add_argument('--matches', type=int, default=20,
                        help='matches per pairing (count, >= 1; default 20)')
    parser.add_argument('--seed', type=int, default=1,
                        help='tournament seed; each match seed derives from it, the pairing '
                             'and the match index (integer >= 0, no unit; default 1)')
    parser.add_argument('--half-length-s', type=float, default=60.0,
                        help='playing time per half (s, > 0; default 60)')
    parser.add_argument('--halves', type=int, default=2,
                        help='halves per match (count, >= 1; default 2)')
    parser.add_argument('--vision', choices=VISION_MODES, default='render',
                        help="'render': camera renderer and tracker; 'model': the tracker's "
                             'measured noise (docs/arena.md; default render)')
    parser.add_argument('--out', type=Path, help='tournament folder (default '
                        'out/tournament_seed<S>_<H>x<L>s_<vision>)')
    parser.add_argument('--scheduler', help='tcp://HOST:PORT of a running Dask scheduler '
                        '(default: a local cluster)')
    parser.add_argument('--workers', type=int, help='worker processes of the local cluster '
                        '(count, >= 1; default: one per core)')
    parser.add_argument('--timeout-s', type=float, help='wall-clock limit per match (s, > 0; '
                        'default 120 + 5 x the playing time)')
    parser.add_argument('--match-folders', action='store_true',
                        help="also write each match's folder (MCAP, summary, plots) to "
                             'DIR/matches/, on the host that plays it')
    parser.add_argument('--quiet', action='store_true', help='no progress bar')
    return parser


def parse_args(argv):
    return build_parser().parse_args(argv)


def flag_named(error: str) -> str:
    """'half_length_s: ...' -> '--half-length-s: ...': an error names the flag a user typed."""
    name, colon, rest = error.partition(':')
    return f"--{name.replace('_', '-')}{colon}{rest}" if colon and ' ' not in name else error


def checked(args):
    """(settings, specs, out_dir) of the arguments, every pairing's config built once.

    Raises:
        TournamentError: a bad value, named.
    """
    settings = TournamentSettings(tuple(parse_pairing(text) for text in args.pairings),
                                  args.matches, args.half_length_s, args.halves, args.seed,
                                  args.vision, args.timeout_s)
    errors = settings.validate()
    if args.scheduler is not None:
        if not SCHEDULER_ADDRESS.match(args.scheduler):
            errors.append(f'scheduler: {args.scheduler!r} is not tcp://HOST:PORT')
        if args.workers is not None:
            errors.append('workers: only for the local cluster, not with --scheduler')
    elif args.workers is not None and args.workers < 1:
        errors.append(f'workers: {args.workers} must be >= 1')
    if errors:
        raise TournamentError('; '.join(flag_named(error) for error in errors))
    out_dir = args.out or Path('out') / settings.name
    specs = match_specs(settings, out_dir.resolve() / 'matches' if args.match_folders else None)
    for pairing in settings.pairings:
        first = next(spec for spec in specs if spec.pairing == pairing.label)
        try:
            spec_config(first)
        except MatchConfigError as error:
            raise TournamentError(f'pairings: {pairing.label}: {error}') from error
    return settings, specs, out_dir


def main(argv=None) -> int:
    args = parse_args(sys.argv[1:] if argv is None else argv)
    try:
        settings, specs, out_dir = checked(args)
    except TournamentError as error:
        print(f'tournament: {error}', file=sys.stderr)
        return 2
    workers = args.workers or len(os.sched_getaffinity(0))
    where = args.scheduler or f'a local cluster of {workers} worker processes'
    print(f'tournament: {len(specs)} matches ({len(settings.pairings)} pairings x '
          f'{settings.matches}) on {where}, rows in {out_dir / tournament_dask.ROWS_FOLDER}',
          flush=True)
    started_s = time.monotonic()
    try:
        rows, played = tournament_dask.play(
            specs, out_dir, functools.partial(tournament_dask.cluster_client, args.scheduler,
                                              workers), progress=not args.quiet)
    except TournamentError as error:
        print(f'tournament: {error}', file=sys.stderr)
        return 2
    table, failed = aggregate(specs, rows, settings.seed), failures(specs, rows)
    markdown = results_markdown(settings, table, failed)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / 'results.md').write_text(markdown)
    tournament_dask.write_json(out_dir / 'results.json',
                               results_document(settings, specs, rows, table, failed))
    (out_dir / 'results.csv').write_text(results_csv(table))
    results_plot(settings, table, out_dir / 'results.png')
    print(markdown)
    cpu_s = sum(row.get('cpu_s', 0.0) for row in played)
    print(f'tournament: played {len(played)} matches now ({len(specs) - len(played)} were done), '
          f'{sum(row["status"] != OK for row in played)} failed, in '
          f'{time.monotonic() - started_s:.1f} s wall, {cpu_s:.1f} s CPU in the matches; '
          f'results in {out_dir}')
    return 0
