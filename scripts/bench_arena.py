#!/usr/bin/env python3
"""Arena speed: simulated seconds per CPU second of one full match, per vision mode.

    .venv/bin/python scripts/bench_arena.py [--half-length-s 60] [--halves 2] [--seed 1]
        [--modes render model] [--record]

Plays the default match config (chaser opponents) in the arena (roboroos_arena.engine) in this
process, one core, and prints a table: simulated time, CPU time (process_time), wall time, their
ratio and the score. --record also writes the match folder (MCAP, report) as scripts/arena.py
does, to out/bench_arena_<mode>. Targets (issue 13): >= 4x with the renderer and tracker,
>= 10x with the vision model.
"""
import argparse
import time
from pathlib import Path

from roboroos_arena.cli import play
from roboroos_arena.config import ArenaSettings, arena_config
from roboroos_arena.engine import Arena
from roboroos_bringup.match_config import default_config_path, load_config, with_overrides


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--half-length-s', type=float, default=60.0)
    parser.add_argument('--halves', type=int, default=2)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--modes', nargs='+', default=['render', 'model'],
                        choices=['render', 'model'])
    parser.add_argument('--record', action='store_true', help='write the match folder too')
    args = parser.parse_args()
    match = with_overrides(load_config(default_config_path()),
                           {'seed': args.seed, 'half_length_s': args.half_length_s,
                            'halves': args.halves})
    rows = []
    for mode in args.modes:
        config = arena_config(match, ArenaSettings(vision=mode))
        cpu0, wall0 = time.process_time(), time.monotonic()
        if args.record:
            _, result, _ = play(config, Path('out') / f'bench_arena_{mode}', progress=False)
        else:
            result = Arena(config).run()
        cpu_s, wall_s = time.process_time() - cpu0, time.monotonic() - wall0
        rows.append((mode, result.simulated_s, cpu_s, wall_s, result))
        print(f'{mode}: {result.simulated_s:.1f} s simulated in {cpu_s:.1f} s CPU', flush=True)
    print('\n| vision | record | simulated s | CPU s | wall s | simulated s per CPU s | '
          'score |\n|---|---|---|---|---|---|---|')
    for mode, simulated_s, cpu_s, wall_s, result in rows:
        print(f'| {mode} | {"yes" if args.record else "no"} | {simulated_s:.1f} | {cpu_s:.1f} '
              f'| {wall_s:.1f} | {simulated_s / cpu_s:.2f}x | {result.score_ours} : '
              f'{result.score_theirs} |')


if __name__ == '__main__':
    main()
