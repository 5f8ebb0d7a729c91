#!/usr/bin/env python3
"""Arena speed: simulated seconds per CPU second of one full match, per vision mode.

    .venv/bin/python scripts/bench_arena.py [--half-length-s 60] [--halves 2] [--seed 1]
        [--modes render model] [--record] [--parts]

Plays the default match config (chaser opponents) in the arena (roboroos_arena.engine) in this
process, one core, and prints a table: simulated time, CPU time (process_time), wall time, their
ratio and the score. --record also writes the match folder (MCAP, report) as scripts/arena.py
does, to out/bench_arena_<mode>. Targets (issue 13): >= 4x with the renderer and tracker,
>= 10x with the vision model. --parts also times the cores on the arena's hot path by wrapping
their methods (a little high: the wrapper's own cost is in it) and prints, per mode, each one's
microseconds per call and per simulated millisecond.

This machine's speed moves from day to day (the same commit gave 9.90x and 8.32x with the vision
model on two days, docs/results.md): a fixed pure-Python loop (REFERENCE_LOOP_ITERATIONS) is
timed before and after the matches and printed beside them, so two tables are compared by their
factors and reference times together.
"""
import argparse
import time
from pathlib import Path

from roboroos_arena.cli import play
from roboroos_arena.config import ArenaSettings, arena_config
from roboroos_arena.engine import Arena
from roboroos_bringup.match_config import default_config_path, load_config, with_overrides
from roboroos_common import allocator
from roboroos_maps.maps_core import MapsCore
from roboroos_robot.onboard import Onboard
from roboroos_robot.schema_loop import SchemaLoop
from roboroos_sim.hardware_server import HardwareServer
from roboroos_sim.opponents_core import OpponentsCore
from roboroos_sim.world import World

# (class, method) of the cores timed by --parts
PARTS = ((SchemaLoop, 'tick'), (World, 'step'), (HardwareServer, 'read_commands'),
         (HardwareServer, 'write_encoders'), (Onboard, 'receive'), (MapsCore, 'on_frame'),
         (OpponentsCore, 'tick'), (Arena, '_ground_truth'))


def time_parts() -> dict:
    """Wrap PARTS; returns {name: [ns, calls]}, filled as the wrapped methods run."""
    totals = {}
    for cls, name in PARTS:
        method, key = getattr(cls, name), f'{cls.__name__}.{name}'
        totals[key] = [0, 0]

        def timed(*args, _method=method, _total=totals[key], **kwargs):
            start = time.perf_counter_ns()
            result = _method(*args, **kwargs)
            _total[0] += time.perf_counter_ns() - start
            _total[1] += 1
            return result
        setattr(cls, name, timed)
    return totals


REFERENCE_LOOP_ITERATIONS = 20_000_000


def reference_loop_cpu_s() -> float:
    """CPU seconds of a fixed pure-Python loop: the machine's speed for Python today."""
    started_s = time.process_time()
    total = 0
    for i in range(REFERENCE_LOOP_ITERATIONS):
        total += i & 7
    return time.process_time() - started_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--half-length-s', type=float, default=60.0)
    parser.add_argument('--halves', type=int, default=2)
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--modes', nargs='+', default=['render', 'model'],
                        choices=['render', 'model'])
    parser.add_argument('--record', action='store_true', help='write the match folder too')
    parser.add_argument('--parts', action='store_true',
                        help='also time the hot-path cores (by wrapping their methods)')
    args = parser.parse_args()
    allocator.keep_freed_blocks()       # as scripts/arena.py and the tournaments run the arena
    totals = time_parts() if args.parts else None
    match = with_overrides(load_config(default_config_path()),
                           {'seed': args.seed, 'half_length_s': args.half_length_s,
                            'halves': args.halves})
    rows, parts = [], []
    reference_s = [reference_loop_cpu_s()]
    for mode in args.modes:
        for total in (totals or {}).values():
            total[:] = [0, 0]
        config = arena_config(match, ArenaSettings(vision=mode))
        cpu0, wall0 = time.process_time(), time.monotonic()
        if args.record:
            _, result, _ = play(config, Path('out') / f'bench_arena_{mode}', progress=False)
        else:
            result = Arena(config).run()
        cpu_s, wall_s = time.process_time() - cpu0, time.monotonic() - wall0
        rows.append((mode, result.simulated_s, cpu_s, wall_s, result))
        simulated_ms = result.simulated_s * 1e3
        parts += [(mode, key, ns / max(calls, 1) * 1e-3, ns / simulated_ms * 1e-3,
                   ns * 1e-9 / cpu_s * 100.0) for key, (ns, calls) in (totals or {}).items()]
        print(f'{mode}: {result.simulated_s:.1f} s simulated in {cpu_s:.1f} s CPU', flush=True)
    reference_s.append(reference_loop_cpu_s())
    print(f'\nreference loop ({REFERENCE_LOOP_ITERATIONS:,} iterations): '
          f'{reference_s[0]:.3f} s of CPU before the matches, {reference_s[1]:.3f} s after')
    print('\n| vision | record | simulated s | CPU s | wall s | simulated s per CPU s | '
          'score |\n|---|---|---|---|---|---|---|')
    for mode, simulated_s, cpu_s, wall_s, result in rows:
        print(f'| {mode} | {"yes" if args.record else "no"} | {simulated_s:.1f} | {cpu_s:.1f} '
              f'| {wall_s:.1f} | {simulated_s / cpu_s:.2f}x | {result.score_ours} : '
              f'{result.score_theirs} |')
    if parts:
        print('\n| vision | core | us per call | us per simulated ms | share of CPU |\n'
              '|---|---|---|---|---|')
        for mode, key, per_call_us, per_ms_us, share in parts:
            print(f'| {mode} | {key} | {per_call_us:.1f} | {per_ms_us:.1f} | {share:.1f} % |')


if __name__ == '__main__':
    main()
