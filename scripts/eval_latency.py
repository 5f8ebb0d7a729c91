#!/usr/bin/env python3
"""Latency study (paper section 3.3; docs/results.md) on the arena or the real graph.

For each variant, path integration off and on, and each RF delay (frame ages from the ~30 ms
that camera, vision and planning take alone up to ~200 ms), it starts the engine (--engine: the
arena in simulated time, the default, or the real graph) and drives the
seeded crossings of scenarios.latency_suite, then prints: the frame age the robot applied
(median), the pose error at the moment of use (compensated pose against the ground truth at
that instant: position and heading, median and p95), Aligns per run, and twitches (Aligns
toward the cell already being driven to, RobotStatus.aligns_same_target) per run.

    .venv/bin/python scripts/eval_latency.py [--trials 4] [--seed 1]
        [--delays-ms 5 30 70 110 150 175] [--variants paper improved] [--engine arena|graph]
        [--out out/eval_latency]
"""
import argparse
import math
import statistics
import sys
from pathlib import Path

from roboroos_bringup.flag_types import at_least, within
from roboroos_bringup.match_config import default_config_path, load_config
from roboroos_bringup.variants import VARIANTS
from roboroos_eval import tables
from roboroos_eval.engines import GraphOptions, add_engine_argument, engine_class
from roboroos_eval.evaluator import EvalError
from roboroos_eval.runs import measure_pose_errors, run_navigation
from roboroos_eval.scenarios import latency_suite

REPO = Path(__file__).resolve().parents[1]


def run_setting(engine: type, variant: str, path_integration: bool, delay_s: float, trials,
                out: Path):
    # the match's jitter (config/match.yaml); short delays get half their mean (gamma needs > 0)
    match_jitter_s = load_config(default_config_path()).param('rf', 'delay_jitter_s')
    options = GraphOptions(params={
        'robot': dict(VARIANTS[variant]['robot'], path_integration=path_integration),
        'rf': {'delay_mean_s': delay_s, 'delay_jitter_s': min(match_jitter_s, delay_s / 2)}})
    label = f'{variant}_pi{int(path_integration)}_d{round(delay_s * 1000)}'
    position, heading, ages, results = [], [], [], []
    with engine(options, out / 'logs' / label) as graph:
        for trial in trials:
            result, recording = run_navigation(graph, trial)
            errors = measure_pose_errors(trial, recording)
            position += errors.position_m
            heading += errors.heading_deg
            ages += errors.frame_age_s
            results.append(result)
    row = [variant, 'on' if path_integration else 'off', round(delay_s * 1000),
           1000 * statistics.median(ages) if ages else math.nan,
           1000 * tables.quantile(position, 50), 1000 * tables.quantile(position, 95),
           tables.quantile(heading, 50), tables.quantile(heading, 95),
           sum(r.reached for r in results), sum(r.aligns for r in results) / len(results),
           sum(r.twitches for r in results) / len(results),
           tables.quantile([r.efficiency for r in results], 50)]
    print('  ' + ', '.join(str(v) if not isinstance(v, float) else f'{v:.3g}' for v in row),
          flush=True)
    return row


def build_parser() -> argparse.ArgumentParser:
    """The study's flags, each with its unit, range and default in the help."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trials', type=at_least(int, 1), default=4,
                        help='crossings per setting (count, >= 1); default %(default)s')
    parser.add_argument('--seed', type=at_least(int, 0), default=1,
                        help='seed of the scenarios (integer >= 0, no unit); default %(default)s')
    parser.add_argument('--delays-ms', type=within(float, 0.0, 1000.0), nargs='+',
                        default=[5, 30, 70, 110, 150, 175],
                        help='mean RF delays to try (ms, 0..1000; the match default is 70); '
                             'default %(default)s')
    parser.add_argument('--variants', nargs='+', default=list(VARIANTS),
                        choices=list(VARIANTS), help='robot variants to compare; default all')
    parser.add_argument('--path-integration', nargs='+', default=['off', 'on'],
                        choices=['off', 'on'], help='path integration settings to try; '
                                                    'default both')
    add_engine_argument(parser)
    parser.add_argument('--out', type=Path, default=REPO / 'out' / 'eval_latency',
                        help='output folder; default out/eval_latency')
    return parser


def main() -> int:
    args = build_parser().parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    trials = latency_suite(args.seed, args.trials)
    rows = []
    try:
        for variant in args.variants:
            for pi in args.path_integration:
                for delay_ms in args.delays_ms:
                    print(f'{variant}, path integration {pi}, RF delay {delay_ms:.0f} ms: '
                          f'{len(trials)} crossings, seed {args.seed}, on the {args.engine}',
                          flush=True)
                    rows.append(run_setting(engine_class(args.engine), variant, pi == 'on',
                                            delay_ms / 1000.0, trials, args.out))
    except EvalError as error:
        print(f'evaluation failed: {error}', file=sys.stderr)
        return 1
    headers = ['variant', 'path integration', 'RF delay ms', 'frame age median ms',
               'position error median mm', 'position error p95 mm', 'heading error median deg',
               'heading error p95 deg', 'reached', 'aligns/run', 'twitches/run',
               'efficiency median']
    print()
    print(tables.markdown_table(headers, rows))
    tables.write_results(args.out / 'results.json', {'seed': args.seed, 'trials': args.trials,
                                                          'engine': args.engine,
                                                          'headers': headers, 'rows': rows})
    return 0


if __name__ == '__main__':
    sys.exit(main())
