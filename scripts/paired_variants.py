#!/usr/bin/env python3
"""Team variants on the same seeds: what each does, and what it changes seed by seed.

    .venv/bin/python scripts/paired_variants.py improved my_robots.yaml --matches 16
    .venv/bin/python scripts/paired_variants.py --help

A tournament (scripts/tournament.py) draws each pairing's seeds on their own, so two pairings
are independent samples and a difference of a few tenths of a goal between two variants is
lost in the match-to-match spread. Here every variant plays the same seeded arena matches
(seed 1000 + 17 i, i < --matches; the tournament's run_match, the same row), and the second and
later variants are compared with the first seed by seed: the mean difference and its 95 %
t interval (roboroos_common/intervals.py), far narrower when the seed decides most of a match.
Rows are kept in --out, one JSON file per variant and seed, so a re-run plays only what is
missing or was played with other parameters (MatchSpec.kept_row); the matches run on --workers
processes.
"""
import argparse
import json
import sys
from multiprocessing import Pool
from pathlib import Path

from roboroos_arena import tournament
from roboroos_bringup.flag_types import at_least
from roboroos_bringup.variants import VariantError, load_variant
from roboroos_common import intervals

FIRST_SEED = 1000
SEED_STEP = 17
COLUMNS = ('goals_for', 'goals_against', 'shots', 'kick_error_deg_median',
           'kick_hit_error_deg_median', 'contacts_caused_by_ours',
           'hard_contacts_caused_by_ours', 'own_goals')


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('variants', nargs='+',
                        help="'paper', 'improved' or YAML files of node parameters; the "
                             'first is the one the others are compared with')
    parser.add_argument('--opponent', default='chaser',
                        help="'static', 'wander', 'chaser' or a variant (team against team); "
                             'default chaser')
    parser.add_argument('--matches', type=at_least(int, 2), default=16,
                        help='seeds every variant plays (count, >= 2; default 16)')
    parser.add_argument('--half-length-s', type=at_least(float, 1.0), default=30.0,
                        help='playing time per half (s, >= 1; default 30)')
    parser.add_argument('--vision', choices=('render', 'model'), default='model',
                        help="'render' or 'model' (docs/arena.md); default model")
    parser.add_argument('--workers', type=at_least(int, 1), default=2,
                        help='worker processes (count, >= 1; default 2)')
    parser.add_argument('--out', type=Path, default=Path('out/paired_variants'),
                        help='folder of the rows (default out/paired_variants)')
    return parser


def seeds(matches: int) -> list[int]:
    return [FIRST_SEED + SEED_STEP * i for i in range(matches)]


def _spec(args, variant: str, seed: int) -> tuple[tournament.MatchSpec, Path]:
    pairing = tournament.parse_pairing(f'{variant}:{args.opponent}')
    spec = tournament.MatchSpec(
        pairing=pairing.label, variant=variant, variant_params=load_variant(variant),
        opponent=args.opponent, index=0, seed=seed, half_length_s=args.half_length_s, halves=2,
        vision=args.vision, timeout_s=120.0 + 10.0 * args.half_length_s,
        opponent_params=load_variant(args.opponent) if pairing.team_against_team else None)
    name = f'{Path(variant).stem}_{args.opponent.replace("/", "_")}_{seed}.json'
    return spec, args.out / name


def _play(job) -> dict:
    """The kept row when it is of this very match (MatchSpec.kept_row: a variant file changed
    since, or 'improved' redefined, plays again), else the match played and its row kept."""
    spec, path = job
    kept = spec.kept_row(path)
    if kept is not None:
        return kept
    row = tournament.run_match(spec)
    path.write_text(json.dumps(row, indent=1))
    return row


def _cell(values) -> str:
    interval = intervals.mean_interval(values)
    return '-' if interval is None else interval.text()


def table(variants: list[str], rows: dict, seed_list: list[int]) -> str:
    """Markdown: each variant's means, then each later one's seed-by-seed differences."""
    lines = ['| variant | ' + ' | '.join(COLUMNS) + ' |', '|---' * (len(COLUMNS) + 1) + '|']
    for variant in variants:
        lines.append(f'| {variant} | ' + ' | '.join(
            _cell([rows[variant, s].get(c) for s in seed_list]) for c in COLUMNS) + ' |')
    lines += ['', f'| seed by seed, minus {variants[0]} | goal difference | '
              'hard contacts caused by ours | kick error median |', '|---|---|---|---|']
    changes = (lambda r: r['goals_for'] - r['goals_against'],
               lambda r: r['hard_contacts_caused_by_ours'],
               lambda r: r['kick_error_deg_median'])
    for variant in variants[1:]:
        cells = []
        for column_of in changes:
            pairs = [(column_of(rows[variant, s]), column_of(rows[variants[0], s]))
                     for s in seed_list]
            cells.append(_cell([a - b for a, b in pairs if a is not None and b is not None]))
        lines.append(f'| {variant} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines)


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        jobs = [_spec(args, v, s) for s in seeds(args.matches) for v in args.variants]
        for spec, _ in jobs[:len(args.variants)]:   # bad values refused before anything plays
            tournament.spec_config(spec)
    except (VariantError, ValueError) as error:     # TournamentError, MatchConfigError too
        print(f'paired_variants: {error}', file=sys.stderr)
        return 2
    args.out.mkdir(parents=True, exist_ok=True)
    with Pool(args.workers) as pool:
        played = pool.map(_play, jobs, chunksize=1)
    rows = {(spec.variant, spec.seed): row for (spec, _), row in zip(jobs, played, strict=True)}
    failed = [row for row in played if row['status'] != tournament.OK]
    for row in failed:
        print(f'failed: {row["variant"]} seed {row["seed"]}: {row["error"]}', file=sys.stderr)
    if failed:
        return 1
    print(f'{args.matches} seeds ({FIRST_SEED} + {SEED_STEP} i), 2 x {args.half_length_s:g} s, '
          f'vision {args.vision}, against {args.opponent}; mean ± 95 % t interval\n')
    print(table(args.variants, rows, seeds(args.matches)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
