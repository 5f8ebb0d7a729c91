#!/usr/bin/env python3
"""Kicking study (paper sections 3.2.2 and 4.2; docs/results.md) on the arena or the real graph.

Starts the engine (--engine: the arena in simulated time, the default, or the real graph; either
runs sim with 100 Hz ground truth so the touch is seen, camera, vision, RF at the match's
latency, one robot node) per variant and runs scenarios.kicking_suite: kicks at
their goal's centre from seeded start poses with the ball at rest, rolling toward the robot and
rolling across the kick line, the robot starting far off, at the kick point aligned or
misaligned, or on the line of a ball rolling at it. Prints success rate and kick-direction
error (median, p95 of the absolute error, degrees) per ball motion and per the first kicking
case the robot reported (the paper's four), and Figure 6's trail (robot and ball through the
cases) to
<out>/figure6_kick.png.

    .venv/bin/python scripts/eval_kicking.py [--trials 10] [--seed 1]
        [--variants paper improved] [--engine arena|graph] [--out out/eval_kicking]
"""
import argparse
import math
import sys
from pathlib import Path

from roboroos_bringup.flag_types import at_least
from roboroos_bringup.variants import VARIANTS
from roboroos_eval import plots, tables
from roboroos_eval.engines import GraphOptions, add_engine_argument, engine_class
from roboroos_eval.evaluator import EvalError
from roboroos_eval.runs import ME, run_kick
from roboroos_eval.scenarios import KICK_CASES, kicking_suite

REPO = Path(__file__).resolve().parents[1]
CASE_NAMES = {0: 'none', 1: '1 kick', 2: '2 align', 3: '3 wait', 4: '4 navigate'}
TRUTH_RATE_HZ = 100.0


def summarise(label: str, variant: str, results) -> list:
    errors = [abs(r.error_deg) for r in results if r.kicked]
    within = sum(e <= 10.0 for e in errors)
    return [variant, label, len(results), sum(r.kicked for r in results) / max(len(results), 1),
            tables.quantile(errors, 50), tables.quantile(errors, 95),
            max(errors) if errors else math.nan, within / max(len(errors), 1),
            tables.quantile([r.time_s for r in results if r.kicked], 50)]


def build_parser() -> argparse.ArgumentParser:
    """The study's flags, each with its unit, range and default in the help."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trials', type=at_least(int, 1), default=5,
                        help='kicks per start (count, >= 1; ball motion x start pose, six '
                             'starts); default %(default)s')
    parser.add_argument('--seed', type=at_least(int, 0), default=1,
                        help='seed of the scenarios (integer >= 0, no unit); default %(default)s')
    parser.add_argument('--variants', nargs='+', default=list(VARIANTS),
                        choices=list(VARIANTS), help='robot variants to compare; default all')
    add_engine_argument(parser)
    parser.add_argument('--out', type=Path, default=REPO / 'out' / 'eval_kicking',
                        help='output folder; default out/eval_kicking')
    return parser


def main() -> int:
    args = build_parser().parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    trials = kicking_suite(args.seed, args.trials)
    by_motion, by_case, per_run, panels = [], [], [], []
    try:
        for variant in args.variants:
            print(f'{variant}: {len(trials)} kicks, seed {args.seed}, on the {args.engine}',
                  flush=True)
            options = GraphOptions(params=dict(
                VARIANTS[variant], sim={'ground_truth_rate_hz': TRUTH_RATE_HZ}))
            results = []
            with engine_class(args.engine)(options, args.out / 'logs' / variant) as graph:
                for trial in trials:
                    result, recording = run_kick(graph, trial)
                    results.append(result)
                    print(f'  {variant:8s} {result.name}: first case {result.first_case}, '
                          f'kicked {result.kicked}, error {result.error_deg:.1f} deg, '
                          f'{result.time_s:.2f} s', flush=True)
                    if trial is trials[0]:
                        panels.append({
                            'title': f'{variant}: {trial.name}, error {result.error_deg:.1f} deg',
                            'trail': [(s.x_m, s.y_m) for s in recording.robots.get(ME, [])],
                            'ball': [(s.x_m, s.y_m) for s in recording.ball],
                            'notes': _case_notes(recording)})
            per_run += [dict(r.row(), variant=variant) for r in results]
            for motion in KICK_CASES:
                by_motion.append(summarise(motion, variant,
                                           [r for r in results if r.ball_motion == motion]))
            by_motion.append(summarise('all', variant, results))
            for case in sorted({r.first_case for r in results}):
                by_case.append(summarise(CASE_NAMES.get(case, str(case)), variant,
                                         [r for r in results if r.first_case == case]))
    except EvalError as error:
        print(f'evaluation failed: {error}', file=sys.stderr)
        return 1
    headers = ['variant', '{}', 'kicks', 'success', '|error| median deg', '|error| p95 deg',
               '|error| max deg', 'within 10 deg', 'time median s']
    print()
    print(tables.markdown_table([h.format('ball') for h in headers], by_motion))
    print()
    print(tables.markdown_table([h.format('first case') for h in headers], by_case))
    print()
    print(tables.markdown_table(
        ['run', 'ball', 'start', 'first case', 'kicked', 'time s', 'error deg',
         'ball speed m/s', 'variant'],
        [[r['name'], r['ball_motion'], r['start_kind'], r['first_case'], r['kicked'], r['time_s'],
          r['error_deg'], r['ball_speed_mps'], r['variant']] for r in per_run]))
    tables.write_results(args.out / 'results.json',
                              {'seed': args.seed, 'trials': args.trials, 'engine': args.engine,
                               'runs': per_run})
    if panels:
        plots.plot_trails(args.out / 'figure6_kick.png', panels,
                                'Figure 6 (paper 4.2): a kick, robot and ball, cases labelled')
        print(f'\ntrail: {args.out / "figure6_kick.png"}')
    return 0


def _case_notes(recording) -> list:
    """The robot's pose each time its reported kicking case changes, labelled with the case."""
    notes, last = [], None
    for status in recording.statuses:
        if status.kick_case and status.kick_case != last:
            pose = status.compensated_pose
            notes.append((pose.x, pose.y, f'case {status.kick_case}'))
            last = status.kick_case
    return notes


if __name__ == '__main__':
    sys.exit(main())
