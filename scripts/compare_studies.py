#!/usr/bin/env python3
"""One study run on either engine side by side, with the interval of each gap.

    .venv/bin/python scripts/compare_studies.py out/nav_arena out/nav_graph [more ...] [--seed 1]

Reads results.json of each folder (scripts/eval_navigation.py or scripts/eval_kicking.py, all of
one study) and prints, per suite and variant, one row per folder: the study's own statistics
(efficiency median and p5, contacts, aligns and twitches a run; or kick success and |error|
median and p95) and each one minus the first folder's, with the 95 % bootstrap interval of that
difference (roboroos_eval/compare.py). Issue 13's fidelity targets are on these gaps.
"""
import argparse
import sys
from pathlib import Path

from roboroos_bringup.flag_types import at_least
from roboroos_eval import compare, tables


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('folders', nargs='+', type=Path,
                        help='study output folders, each with results.json; the first is the '
                             'one the others are measured against')
    parser.add_argument('--seed', type=at_least(int, 0), default=1,
                        help='seed of the bootstrap resamples (integer >= 0, no unit); default 1')
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        studies = [compare.load(folder) for folder in args.folders]
        headers, rows = compare.rows(studies, args.seed)
    except compare.StudyError as error:
        print(f'compare_studies: {error}', file=sys.stderr)
        return 2
    print(tables.markdown_table(headers, rows))
    return 0


if __name__ == '__main__':
    sys.exit(main())
