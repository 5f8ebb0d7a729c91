#!/usr/bin/env python3
"""Navigation study (paper section 4.1; docs/results.md) on the arena or the real graph.

For each variant (paper: Traverse/Align toward the next cell; improved: Curve schema with
look-ahead, docs/robot.md) it starts the engine (--engine: the arena in simulated time, the
default, or the real graph; either runs sim, camera, vision, RF at the match's latency, one
robot node; the opponents for the moving suite), runs the seeded crossings of
scenarios.navigation_suite (and, with --suites beside, scenarios.beside_suite: turns in place
beside a parked robot) and prints per run and per variant: time to goal, path length,
collisions, boundary-effect events, Aligns, twitches and the navigation efficiency (reference /
achieved: the time-optimal lower bound of roboroos_eval.metrics for standing robots; for moving
ones the oracle of roboroos_eval.moving_reference that knows their recorded trails, with the
straight-line bound's figure beside it). Figure 5's trails (one static, one moving
crossing, paper next to improved) go to <out>/figure5_navigation.png.

    .venv/bin/python scripts/eval_navigation.py [--trials 10] [--seed 1]
        [--suites static moving beside]
        [--variants paper improved docs/experiments/x.yaml] [--engine arena|graph]
        [--out out/eval_navigation]
"""
import argparse
import json
import sys
from pathlib import Path

from roboroos_bringup.flag_types import at_least
from roboroos_bringup.variants import VARIANTS, VariantError, is_variant_name, load_variant
from roboroos_common.field import Cell
from roboroos_common.vocabulary import Team
from roboroos_eval import plots, tables
from roboroos_eval.engines import GraphOptions, add_engine_argument, engine_class
from roboroos_eval.evaluator import EvalError
from roboroos_eval.runs import ME, run_navigation
from roboroos_eval.scenarios import beside_suite, navigation_suite

REPO = Path(__file__).resolve().parents[1]
HEADERS = ['run', 'reached', 'time s', 'bound s', 'reference s', 'efficiency',
           'efficiency (straight)', 'path m', 'shortest m', 'collisions', 'ours drove in',
           'boundary events', 'aligns', 'twitches']


def variant_label(variant: str) -> str:
    """A VARIANTS name as it is, a YAML file by its stem (for tables and folder names)."""
    return variant if variant in VARIANTS else Path(variant).stem


def run_variant(engine: type, variant: str, suite: str, trials, out: Path,
                arena_vision: str = 'render') -> tuple[list, dict]:
    label = variant_label(variant)
    options = GraphOptions(params=load_variant(variant),
                           opponents='wander' if suite == 'moving' else None,
                           arena_vision=arena_vision)
    results, trails = [], {}
    with engine(options, out / 'logs' / f'{label}_{suite}') as graph:
        for trial in trials:
            result, recording = run_navigation(graph, trial)
            results.append(result)
            print(f'  {label:8s} {result.name}: reached {result.reached}, '
                  f'{result.time_s:.2f} s vs reference {result.reference_s:.2f} s, efficiency '
                  f'{result.efficiency:.2f} (straight line {result.efficiency_straight:.2f}), '
                  f'collisions {result.collisions} '
                  f'({result.collisions_ours} ours), boundary events '
                  f'{result.boundary_events}, aligns {result.aligns}', flush=True)
            trails[trial.name] = {
                'trail': [(s.x_m, s.y_m) for s in recording.robots.get(ME, [])],
                'obstacles': [[(s.x_m, s.y_m) for s in samples]
                              for key, samples in recording.robots.items()
                              if key != ME and key[0] == Team.THEIRS and key[1] != 0],
                'goal': [trial.goal.col, trial.goal.row]}
    return results, trails


def summary_row(variant: str, suite: str, results) -> list:
    efficiencies = [r.efficiency for r in results]
    straight = [r.efficiency_straight for r in results]
    times = [r.time_s for r in results]
    return [variant, suite, len(results), sum(r.reached for r in results),
            tables.quantile(efficiencies, 50), tables.median_interval(efficiencies),
            tables.quantile(efficiencies, 5),
            tables.quantile(straight, 50), tables.quantile(straight, 5),
            tables.quantile(times, 50), tables.quantile(times, 95),
            sum(r.collisions for r in results), sum(r.collisions_ours for r in results),
            sum(r.contacts_unseen for r in results),
            tables.quantile([r.theirs_seen for r in results], 50),
            sum(r.boundary_events for r in results) / max(len(results), 1),
            sum(r.aligns for r in results) / max(len(results), 1),
            sum(r.twitches for r in results) / max(len(results), 1)]


def _variant(name: str) -> str:
    """A --variants entry that load_variant can read (checked before any run starts)."""
    if not is_variant_name(name):
        raise argparse.ArgumentTypeError(
            f'{name!r} is not one of {", ".join(VARIANTS)} nor a .yaml file')
    try:
        load_variant(name)
    except VariantError as error:
        raise argparse.ArgumentTypeError(str(error)) from error
    return name


def build_parser() -> argparse.ArgumentParser:
    """The study's flags, each with its unit, range and default in the help."""
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--trials', type=at_least(int, 1), default=10,
                        help='crossings per suite (count, >= 1); default %(default)s')
    parser.add_argument('--seed', type=at_least(int, 0), default=1,
                        help='seed of the scenarios (integer >= 0, no unit); default %(default)s')
    parser.add_argument('--suites', nargs='+', default=['static', 'moving'],
                        choices=['static', 'moving', 'beside'],
                        help="standing or moving obstacles, or 'beside': turns in place beside "
                             'a parked robot (scenarios.beside_suite); default static moving')
    parser.add_argument('--variants', nargs='+', default=list(VARIANTS), type=_variant,
                        help='robot variants to compare: names of roboroos_bringup/variants.py '
                             'or YAML files of node parameters by node; default all names')
    add_engine_argument(parser, arena_vision=True)
    parser.add_argument('--out', type=Path, default=REPO / 'out' / 'eval_navigation',
                        help='output folder; default out/eval_navigation')
    return parser


def main() -> int:
    args = build_parser().parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    rows, per_run, figure = [], [], {}
    try:
        for suite in args.suites:
            trials = (beside_suite(args.seed, args.trials) if suite == 'beside'
                      else navigation_suite(args.seed, args.trials, moving=suite == 'moving'))
            for variant in args.variants:
                print(f'{variant} / {suite}: {len(trials)} crossings, seed {args.seed}, '
                      f'on the {args.engine}', flush=True)
                results, trails = run_variant(engine_class(args.engine), variant, suite,
                                              trials, args.out, args.arena_vision)
                label = variant_label(variant)
                rows.append(summary_row(label, suite, results))
                per_run += [dict(r.row(), variant=label, suite=suite) for r in results]
                figure[(label, suite)] = trails[trials[0].name]
    except EvalError as error:
        print(f'evaluation failed: {error}', file=sys.stderr)
        return 1
    print()
    print(tables.markdown_table(
        ['variant', 'suite', 'runs', 'reached', 'efficiency median', 'median 95 % CI',
         'efficiency p5', 'straight-line efficiency median', 'straight-line p5',
         'time median s', 'time p95 s', 'collisions', 'ours drove in',
         'with a robot reported unseen', 'theirs seen (median share)', 'boundary events/run',
         'aligns/run', 'twitches/run'], rows))
    print()
    print(tables.markdown_table(HEADERS + ['variant', 'suite'], [
        [r[k] for k in ('name', 'reached', 'time_s', 'bound_s', 'reference_s', 'efficiency',
                        'efficiency_straight', 'path_m', 'shortest_m', 'collisions',
                        'collisions_ours', 'boundary_events', 'aligns', 'twitches',
                        'variant', 'suite')] for r in per_run]))
    tables.write_results(args.out / 'results.json',
                              {'seed': args.seed, 'trials': args.trials, 'engine': args.engine,
                               'runs': per_run})
    panels = []
    for (variant, suite), trail in figure.items():
        panels.append({'title': f'{variant}, {suite} obstacles', 'trail': trail['trail'],
                       'obstacles': trail['obstacles'] if suite == 'moving'
                       else [o[0] for o in trail['obstacles'] if o],
                       'goal': Cell(*trail['goal'])})
    (args.out / 'figure5_trails.json').write_text(json.dumps(
        [dict(p, goal=[p['goal'].col, p['goal'].row]) for p in panels]))
    if panels:
        plots.plot_trails(args.out / 'figure5_navigation.png', panels,
                                'Figure 5 (paper 4.1): crossings, paper robot and ours')
        print(f'\ntrails: {args.out / "figure5_navigation.png"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
