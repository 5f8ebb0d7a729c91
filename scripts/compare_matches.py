#!/usr/bin/env python3
"""Matches of either engine side by side: mean and 95 % confidence interval per engine.

    .venv/bin/python scripts/compare_matches.py out/fidelity/graph_* out/fidelity/arena_*

Reads the summary.json of each match folder (scripts/match.py or scripts/arena.py; a folder with
arena.json is the arena's) and prints one row per engine: matches, goals for and against, shots,
kick direction error median, contacts with opponents, frame age median and cognitive rate
(mean over matches, with the t-distribution's 95 % interval of the mean).
"""
import argparse
import json
import math
import statistics
import sys
from pathlib import Path

# two-sided 95 % quantiles of Student's t for 1..30 degrees of freedom (beyond: the normal's)
T_975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
         2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
         2.060, 2.056, 2.052, 2.048, 2.045, 2.042)
COLUMNS = (('goals ours', lambda s: s['score_ours']),
           ('goals theirs', lambda s: s['score_theirs']),
           ('shots', lambda s: s['shots']),
           ('kick error median deg', lambda s: s['kick_error_deg_median']),
           ('contacts', lambda s: s['collisions_with_opponents']),
           ('frame age median ms', lambda s: s['frame_age_ms_median']),
           ('cognitive Hz', lambda s: statistics.median(s['cognitive_rate_hz_median'].values())
            if s['cognitive_rate_hz_median'] else None))


def mean_interval(values: list[float]) -> str:
    values = [v for v in values if v is not None and math.isfinite(v)]
    if not values:
        return '-'
    mean = statistics.fmean(values)
    if len(values) < 2:
        return f'{mean:.2f}'
    dof = len(values) - 1
    quantile = T_975[dof - 1] if dof <= len(T_975) else 1.960
    half = quantile * statistics.stdev(values) / math.sqrt(len(values))
    return f'{mean:.2f} ± {half:.2f}'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('folders', nargs='+', type=Path)
    args = parser.parse_args()
    by_engine: dict[str, list[dict]] = {}
    for folder in args.folders:
        path = folder / 'summary.json'
        if not path.is_file():
            print(f'compare_matches: {path} missing, skipped', file=sys.stderr)
            continue
        engine = 'arena' if (folder / 'arena.json').is_file() else 'graph'
        by_engine.setdefault(engine, []).append(json.loads(path.read_text()))
    print('| engine | matches | ' + ' | '.join(name for name, _ in COLUMNS) + ' |')
    print('|---|---|' + '---|' * len(COLUMNS))
    for engine, summaries in sorted(by_engine.items()):
        cells = [mean_interval([get(s) for s in summaries]) for _, get in COLUMNS]
        print(f'| {engine} | {len(summaries)} | ' + ' | '.join(cells) + ' |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
