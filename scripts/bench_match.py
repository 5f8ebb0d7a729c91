#!/usr/bin/env python3
"""CPU budget of a whole match on this machine (docs/results.md): a table against the targets.

Runs scripts/match.py (one half, default 60 s of play) with a bare 1 kHz deadline loop running
alongside as a separate process, samples every node's CPU over a window of play with psutil, and
reads loop rates, frame ages and the simulator's real-time factor from the match recording.

    .venv/bin/python scripts/bench_match.py [--play-s 60] [--window-s 30] [--out out/bench_match]
"""
import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

import psutil

from roboroos_bringup.recording import read_recording
from roboroos_common import stamps
from roboroos_common.deadline import DeadlinePacer

REPO = Path(__file__).resolve().parents[1]


def bare_loop(duration_s: float) -> None:
    """A bare loop paced like the schema loops (same DeadlinePacer); prints ticks per second."""
    pacer = DeadlinePacer(0.001)
    start = time.monotonic()
    ticks = 0
    while time.monotonic() - start < duration_s:
        pacer.wait()
        ticks += 1
    print(json.dumps({'ticks_per_s': ticks / (time.monotonic() - start)}))


def cpu_seconds(pid: int) -> float:
    try:
        times = psutil.Process(pid).cpu_times()
        return times.user + times.system
    except psutil.NoSuchProcess:
        return float('nan')


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--play-s', type=float, default=60.0)
    parser.add_argument('--window-s', type=float, default=30.0)
    parser.add_argument('--out', type=Path, default=REPO / 'out' / 'bench_match')
    parser.add_argument('--bare-loop', type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.bare_loop:
        bare_loop(args.bare_loop)
        return 0

    print(f'$ scripts/match.py --halves 1 --half-length-s {args.play_s} --out {args.out}',
          flush=True)
    match = subprocess.Popen([sys.executable, str(REPO / 'scripts' / 'match.py'), '--halves',
                              '1', '--half-length-s', str(args.play_s), '--out', str(args.out)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, cwd=REPO)
    log = args.out / 'match.log'
    while match.poll() is None and not (log.exists() and ' PLAY ' in log.read_text()):
        time.sleep(0.5)
    time.sleep(3.0)   # let the kickoff settle
    processes = json.loads((args.out / 'processes.json').read_text())
    pids = {key: entry['pid'] for key, entry in processes.items()}
    pids['match (monitor, recorder)'] = match.pid
    bare = subprocess.Popen([sys.executable, __file__, '--bare-loop', str(args.window_s)],
                            stdout=subprocess.PIPE, text=True)
    before = {key: cpu_seconds(pid) for key, pid in pids.items()}
    started = time.monotonic()
    window_start_wall = time.time()
    bare_out, _ = bare.communicate()
    elapsed = time.monotonic() - started
    after = {key: cpu_seconds(pid) for key, pid in pids.items()}
    window_end_wall = time.time()
    match.wait()
    bare_rate = json.loads(bare_out)['ticks_per_s']
    cpu = {key: 100.0 * (after[key] - before[key]) / elapsed for key in pids}

    recording = read_recording(args.out / 'match.mcap')

    def in_window(msg) -> bool:
        return window_start_wall <= stamps.to_s(msg.header.stamp) <= window_end_wall

    schema, cognitive, age_ms = {}, {}, []
    for robot_id in range(5):
        statuses = [m for _, m in recording.get(f'/robot_{robot_id}/status', [])
                    if in_window(m)]
        if statuses:
            schema[robot_id] = statistics.median(s.schema_rate_hz for s in statuses)
            cognitive[robot_id] = statistics.median(s.cognitive_rate_hz for s in statuses)
            age_ms += [s.frame_age * 1e3 for s in statuses]
    summary = json.loads((args.out / 'summary.json').read_text())
    factors = [float(v.value) for _, array in recording.get('/diagnostics', [])
               for status in array.status for v in status.values if v.key == 'real_time_factor']
    age_ms.sort()

    total = sum(v for v in cpu.values() if v == v)
    rows = [('total CPU of the graph (% of 200 %)', f'{total:.0f}', '<= 150'),
            ('bare 1 kHz deadline loop (ticks/s)', f'{bare_rate:.0f}', 'reference')]
    for key, value in sorted(cpu.items(), key=lambda kv: -kv[1]):
        rows.append((f'CPU {key} (%)', f'{value:.1f}', ''))
    for robot_id, rate in schema.items():
        rows.append((f'robot_{robot_id} schema loop rate / bare loop',
                     f'{rate:.0f} Hz / {bare_rate:.0f} = {rate / bare_rate:.3f}', '>= 0.98'))
    for robot_id, rate in cognitive.items():
        rows.append((f'robot_{robot_id} cognitive loop (Hz)', f'{rate:.1f}', '25'))
    rows.append(('vision frames processed', f"{summary['vision_frames']} / "
                 f"{summary['camera_images']} images", '>= 99 %'))
    if factors:
        rows.append(('simulator real-time factor (median, min)',
                     f'{statistics.median(factors):.3f}, {min(factors):.3f}', '>= 0.99'))
    if age_ms:
        rows.append(('capture-to-wheel latency median / p95 (ms)',
                     f'{age_ms[len(age_ms) // 2]:.0f} / {age_ms[int(len(age_ms) * 0.95)]:.0f}',
                     '~120 (+ <= 1 ms servo)'))
    width = max(len(r[0]) for r in rows)
    print(f'\nCPU window {elapsed:.1f} s of play; {psutil.cpu_count()} cores\n')
    print(f'| {"measure":<{width}} | value | target |\n|{"-" * (width + 2)}|---|---|')
    for name, value, target in rows:
        print(f'| {name:<{width}} | {value} | {target} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
