#!/usr/bin/env python3
"""Matches of either engine side by side: mean and 95 % confidence interval per engine.

    .venv/bin/python scripts/compare_matches.py out/fidelity/graph_* out/fidelity/arena_*

Reads the summary.json of each match folder (scripts/match.py or scripts/arena.py; a folder with
arena.json is the arena's) and prints one row per engine: matches, goals for and against, shots,
kick direction error median, contacts with opponents, frame age median and cognitive rate
(mean over matches, with the t-distribution's 95 % interval of the mean, roboroos_common.intervals).
"""
import argparse
import json
import statistics
import sys
from pathlib import Path

from roboroos_common import intervals

COLUMNS = (('goals ours', lambda s: s['score_ours']),
           ('goals theirs', lambda s: s['score_theirs']),
           ('shots', lambda s: s['shots']),
           ('kick error median deg', lambda s: s['kick_error_deg_median']),
           ('contacts', lambda s: s['collisions_with_opponents']),
           ('frame age median ms', lambda s: s['frame_age_ms_median']),
           ('cognitive Hz', lambda s: statistics.median(s['cognitive_rate_hz_median'].values())
            if s['cognitive_rate_hz_median'] else None))


def mean_interval(values: list[float]) -> str:
    interval = intervals.mean_interval(values)
    return '-' if interval is None else interval.text()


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
