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
model on two days, docs/results.md) and within a minute: a fixed pure-Python loop runs at its
quiet speed for some seconds, then up to 2.2 times slower for some seconds (2026-12-25,
docs/arena.md, "Measuring on a machine whose speed moves"). So a short probe of that loop
(SpeedProbe) runs once every simulated second, its own CPU left out, and each second's CPU is
also given scaled to the loop's quiet speed (NOMINAL_S_PER_ITERATION): the "at quiet speed"
columns compare across runs and days, the raw ones are what the run took. The whole loop is
still timed before and after the matches and printed beside them.
"""
import argparse
import statistics
import time
from pathlib import Path

from roboroos_arena.cli import play
from roboroos_arena.config import ArenaSettings, arena_config
from roboroos_arena.engine import Arena
from roboroos_bringup.match_config import default_config_path, load_config, with_overrides
from roboroos_common import allocator, collector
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
# the reference loop's CPU per iteration when the machine is quiet: 20 M iterations in 0.50 s
# (0.45-0.53 s in the quiet stretches of 2026-12-24 and -25)
NOMINAL_S_PER_ITERATION = 25e-9
PROBE_ITERATIONS = 100_000          # one probe run: 2.5 ms at the quiet speed
PROBE_RUNS = 2                      # the faster of two: a probe cut by a stall is not the speed


def reference_loop_cpu_s(iterations: int = REFERENCE_LOOP_ITERATIONS) -> float:
    """CPU seconds of a fixed pure-Python loop: the machine's speed for Python now."""
    started_s = time.process_time()
    total = 0
    for i in range(iterations):
        total += i & 7
    return time.process_time() - started_s


class SpeedProbe:
    """Called once a simulated second: the CPU since the last call, raw and scaled by the
    reference loop's quiet speed over its speed measured now; the probe's own CPU in neither."""

    def __init__(self):
        self.raw_cpu_s = 0.0
        self.quiet_cpu_s = 0.0
        self.slowdowns: list[float] = []    # measured / quiet time of the loop, per second
        self._since_s = time.process_time()

    def __call__(self, *_when) -> None:     # (simulated s[, referee state]) or nothing
        segment_s = time.process_time() - self._since_s
        loop_s = min(reference_loop_cpu_s(PROBE_ITERATIONS) for _ in range(PROBE_RUNS))
        slowdown = max(loop_s / (PROBE_ITERATIONS * NOMINAL_S_PER_ITERATION), 1e-3)
        self.slowdowns.append(slowdown)
        self.raw_cpu_s += segment_s
        self.quiet_cpu_s += segment_s / slowdown
        self._since_s = time.process_time()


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
    collector.fewer_collections()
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
        wall0 = time.monotonic()
        probe = SpeedProbe()
        if args.record:
            _, result, _ = play(config, Path('out') / f'bench_arena_{mode}', progress=False,
                                each_second=probe)
        else:
            result = Arena(config, on_progress=probe).run()
        probe()                         # the last part second (and the report, with --record)
        wall_s = time.monotonic() - wall0
        rows.append((mode, result.simulated_s, probe, wall_s, result))
        simulated_ms = result.simulated_s * 1e3
        parts += [(mode, key, ns / max(calls, 1) * 1e-3, ns / simulated_ms * 1e-3,
                   ns * 1e-9 / probe.raw_cpu_s * 100.0)
                  for key, (ns, calls) in (totals or {}).items()]
        print(f'{mode}: {result.simulated_s:.1f} s simulated in {probe.raw_cpu_s:.1f} s CPU, '
              f'{probe.quiet_cpu_s:.1f} s at quiet speed', flush=True)
    reference_s.append(reference_loop_cpu_s())
    print(f'\nreference loop ({REFERENCE_LOOP_ITERATIONS:,} iterations): '
          f'{reference_s[0]:.3f} s of CPU before the matches, {reference_s[1]:.3f} s after')
    print('\n| vision | record | simulated s | CPU s | wall s | simulated s per CPU s | '
          'loop slowdown median / max | CPU s at quiet speed | simulated s per CPU s at '
          'quiet speed | score |\n|---|---|---|---|---|---|---|---|---|---|')
    for mode, simulated_s, probe, wall_s, result in rows:
        print(f'| {mode} | {"yes" if args.record else "no"} | {simulated_s:.1f} '
              f'| {probe.raw_cpu_s:.1f} | {wall_s:.1f} | {simulated_s / probe.raw_cpu_s:.2f}x '
              f'| {statistics.median(probe.slowdowns):.2f} / {max(probe.slowdowns):.2f} '
              f'| {probe.quiet_cpu_s:.1f} | {simulated_s / probe.quiet_cpu_s:.2f}x '
              f'| {result.score_ours} : {result.score_theirs} |')
    if parts:
        print('\n| vision | core | us per call | us per simulated ms | share of CPU |\n'
              '|---|---|---|---|---|')
        for mode, key, per_call_us, per_ms_us, share in parts:
            print(f'| {mode} | {key} | {per_call_us:.1f} | {per_ms_us:.1f} | {share:.1f} % |')


if __name__ == '__main__':
    main()
