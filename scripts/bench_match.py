#!/usr/bin/env python3
"""CPU budget of a whole match on this machine (issue 16, docs/results.md): a table against the
targets, one column per run.

Each run is scripts/match.py (one half, default 60 s of play, the default match config against
`chaser`) with a bare 1 kHz deadline loop alongside as its own process. Over a window of play:
- CPU of every node and of the match process, from the pids in the match's processes.json
  (psutil), and independently the whole process tree under the match process read from /proc
  (utime + stime of every descendant), so a node the table does not know is still counted;
- loop rates, the frame age at use and the simulator's real-time factor from the recording, and
  the share of camera images vision processed from the gaps in the frames' numbers.

    .venv/bin/python scripts/bench_match.py [--runs 3] [--play-s 60] [--window-s 40]
"""
import argparse
import json
import os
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
CLOCK_TICKS_PER_S = os.sysconf('SC_CLK_TCK')
MATCH_KEY = 'match (monitor, recorder, video)'


def bare_loop(duration_s: float) -> None:
    """A bare loop paced like the schema loops (same DeadlinePacer); prints ticks per second."""
    pacer = DeadlinePacer(0.001)
    start, start_cpu_s = time.monotonic(), time.process_time()
    ticks = 0
    while time.monotonic() - start < duration_s:
        pacer.wait()
        ticks += 1
    elapsed_s = time.monotonic() - start
    print(json.dumps({'ticks_per_s': ticks / elapsed_s,
                      'cpu_percent': 100.0 * (time.process_time() - start_cpu_s) / elapsed_s}))


def cpu_seconds(pid: int) -> float:
    try:
        times = psutil.Process(pid).cpu_times()
        return times.user + times.system
    except psutil.NoSuchProcess:
        return float('nan')


def read_stat(path: str) -> tuple[str, int, float] | None:
    """(command name, parent pid, CPU s: utime + stime) of a /proc/.../stat file; None once the
    process or thread has gone."""
    try:
        with open(path) as stat_file:
            stat = stat_file.read()
    except OSError:
        return None
    fields = stat[stat.rindex(')') + 2:].split()        # after the command name
    return (stat[stat.index('(') + 1:stat.rindex(')')], int(fields[1]),
            (int(fields[11]) + int(fields[12])) / CLOCK_TICKS_PER_S)


def tree_cpu_seconds(root_pid: int) -> dict[int, float]:
    """{pid: CPU s} of root_pid and all its descendants, read from /proc/<pid>/stat."""
    parents, cpu = {}, {}
    for entry in os.listdir('/proc'):
        stat = read_stat(f'/proc/{entry}/stat') if entry.isdigit() else None
        if stat is not None:
            parents[int(entry)], cpu[int(entry)] = stat[1], stat[2]
    tree, frontier = {root_pid}, [root_pid]
    while frontier:
        parent = frontier.pop()
        children = [pid for pid, ppid in parents.items() if ppid == parent and pid not in tree]
        tree.update(children)
        frontier += children
    return {pid: cpu[pid] for pid in tree if pid in cpu}


def thread_cpu_seconds(pid: int) -> dict[str, float]:
    """{thread label: CPU s} of one process: 'main' is the thread whose id is the pid (the
    executor's, for a node), the others are named by /proc's comm (Fast DDS names its own:
    dds.shm.*, dds.udp.*, dds.ev.*; Python threads carry the executable's name)."""
    cpu: dict[str, float] = {}
    try:
        tids = os.listdir(f'/proc/{pid}/task')
    except OSError:
        return cpu
    for tid in tids:
        stat = read_stat(f'/proc/{pid}/task/{tid}/stat')
        if stat is None:
            continue
        comm, _, cpu_s = stat
        label = 'main' if int(tid) == pid else ('dds' if comm.startswith('dds.') else 'thread')
        cpu[label] = cpu.get(label, 0.0) + cpu_s
    return cpu


def percentile(values: list[float], ratio: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(ratio * len(ordered)))]


def run_once(out: Path, play_s: float, window_s: float) -> dict:
    """One match with the bare loop alongside; the measures of its window of play."""
    print(f'$ scripts/match.py --halves 1 --half-length-s {play_s} --out {out}', flush=True)
    match = subprocess.Popen([sys.executable, str(REPO / 'scripts' / 'match.py'), '--halves',
                              '1', '--half-length-s', str(play_s), '--out', str(out)],
                             stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, cwd=REPO)
    log = out / 'match.log'
    while match.poll() is None and not (log.exists() and ' PLAY ' in log.read_text()):
        time.sleep(0.5)
    if match.poll() is not None:
        raise SystemExit(f'the match ended before play (exit {match.returncode}); see {log}')
    time.sleep(3.0)   # let the kickoff settle
    processes = json.loads((out / 'processes.json').read_text())
    pids = {key: entry['pid'] for key, entry in processes.items()}
    pids[MATCH_KEY] = match.pid
    bare = subprocess.Popen([sys.executable, __file__, '--bare-loop', str(window_s)],
                            stdout=subprocess.PIPE, text=True)
    before = {key: cpu_seconds(pid) for key, pid in pids.items()}
    tree_before = tree_cpu_seconds(match.pid)
    threads_before = {key: thread_cpu_seconds(pid) for key, pid in pids.items()}
    started = time.monotonic()
    window_start_wall = time.time()
    bare_out, _ = bare.communicate()
    elapsed = time.monotonic() - started
    after = {key: cpu_seconds(pid) for key, pid in pids.items()}
    tree_after = tree_cpu_seconds(match.pid)
    threads_after = {key: thread_cpu_seconds(pid) for key, pid in pids.items()}
    window_end_wall = time.time()
    match.wait()
    cpu = {key: 100.0 * (after[key] - before[key]) / elapsed for key in pids}
    tree_total = 100.0 * sum(tree_after[pid] - tree_before.get(pid, 0.0)
                             for pid in tree_after) / elapsed

    recording = read_recording(out / 'match.mcap')

    def in_window(msg) -> bool:
        return window_start_wall <= stamps.to_s(msg.header.stamp) <= window_end_wall

    schema, cognitive, age_ms = {}, {}, []
    for robot_id in range(5):
        statuses = [m for _, m in recording.get(f'/robot_{robot_id}/status', [])
                    if in_window(m)]
        if statuses:
            schema[robot_id] = statistics.median(s.schema_rate_hz for s in statuses)
            cognitive[robot_id] = [s.cognitive_rate_hz for s in statuses]
            age_ms += [s.frame_age * 1e3 for s in statuses]
    # a vision frame's number counts the camera periods since the first image, so the images
    # vision skipped are the gaps (roboroos_msgs/VisionFrame.msg); the match monitor's own
    # count of images (summary.json) is what it received, not what the camera sent
    numbers = [m.frame_number for _, m in recording.get('/vision/frame', []) if in_window(m)]
    factors = [float(v.value) for _, array in recording.get('/diagnostics', [])
               for status in array.status for v in status.values if v.key == 'real_time_factor']
    threads = {key: {label: 100.0 * (seconds - threads_before[key].get(label, 0.0)) / elapsed
                     for label, seconds in threads_after[key].items()} for key in pids}
    bare_result = json.loads(bare_out)
    return {'window_s': elapsed, 'cpu': cpu, 'tree_total': tree_total, 'threads': threads,
            'bare_hz': bare_result['ticks_per_s'], 'bare_cpu': bare_result['cpu_percent'],
            'schema_hz': schema,
            'cognitive_hz': cognitive, 'age_ms': age_ms, 'factors': factors,
            'vision': (len(numbers), max(numbers) - min(numbers) + 1 if numbers else 0)}


def table(runs: list[dict]) -> list[tuple[str, list[str], str]]:
    """(measure, one value per run, target) rows."""
    def row(name, fmt, target):
        return name, [fmt(run) for run in runs], target

    def total(run):
        return sum(v for v in run['cpu'].values() if v == v)

    rows = [row('total CPU of the graph, match process included (% of 200 %)',
                lambda r: f'{total(r):.0f}', '<= 100'),
            row('the same, the process tree read from /proc (%)',
                lambda r: f"{r['tree_total']:.0f}", '<= 100'),
            row('bare 1 kHz deadline loop (ticks/s)', lambda r: f"{r['bare_hz']:.0f}", ''),
            # the same loop's cost moves with the machine's state: a reference for the CPU rows
            row('bare 1 kHz deadline loop, its own CPU (%)', lambda r: f"{r['bare_cpu']:.2f}",
                'reference')]
    keys = sorted(runs[0]['cpu'], key=lambda k: -runs[0]['cpu'][k])
    def split(r, key):
        threads = r['threads'].get(key, {})
        return ' + '.join(f'{threads[label]:.1f}' for label in ('main', 'thread', 'dds')
                          if label in threads)

    for key in keys:
        rows.append(row(f'CPU {key} (%) = main + other threads + DDS',
                        lambda r, k=key: f"{r['cpu'].get(k, float('nan')):.1f} = {split(r, k)}",
                        ''))
    rows.append(row('schema loops / bare loop (min of the five)',
                    lambda r: f"{min(r['schema_hz'].values()) / r['bare_hz']:.3f}", '>= 0.98'))
    def slowest(r, statistic):
        return min(statistic(rates) for rates in r['cognitive_hz'].values())

    rows.append(row('cognitive loops, median Hz (min of the five)',
                    lambda r: f'{slowest(r, statistics.median):.1f}', '>= 24'))
    rows.append(row('cognitive loops, p5 Hz (min of the five)',
                    lambda r: f'{slowest(r, lambda v: percentile(v, 0.05)):.1f}', '>= 20'))
    rows.append(row('vision: camera images processed (frames / frame numbers spanned)',
                    lambda r: f"{r['vision'][0]}/{r['vision'][1]} = "
                              f"{100.0 * r['vision'][0] / max(r['vision'][1], 1):.1f} %",
                    '>= 99.8 %'))
    rows.append(row('frame age at use, median / p95 (ms)',
                    lambda r: f"{percentile(r['age_ms'], 0.5):.0f} / "
                              f"{percentile(r['age_ms'], 0.95):.0f}", '<= 125 / <= 160'))
    rows.append(row('simulator real-time factor (median, min)',
                    lambda r: (f"{statistics.median(r['factors']):.3f}, {min(r['factors']):.3f}"
                               if r['factors'] else '-'), '>= 0.99'))
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=3, help='matches, one after another')
    parser.add_argument('--play-s', type=float, default=60.0, help='play of the one half (s)')
    parser.add_argument('--window-s', type=float, default=40.0,
                        help='the window of play measured (s), at most play-s - 10')
    parser.add_argument('--out', type=Path, default=REPO / 'out' / 'bench_match')
    parser.add_argument('--bare-loop', type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.bare_loop:
        bare_loop(args.bare_loop)
        return 0
    if args.runs < 1:
        parser.error(f'--runs {args.runs}: at least 1')
    if not 5.0 <= args.window_s <= args.play_s - 10.0:
        parser.error(f'--window-s {args.window_s}: must be in [5, play-s - 10 = '
                     f'{args.play_s - 10.0}] s')
    runs = [run_once(args.out / f'run_{k + 1}', args.play_s, args.window_s)
            for k in range(args.runs)]
    rows = table(runs)
    width = max(len(r[0]) for r in rows)
    windows = ', '.join(f"{run['window_s']:.1f}" for run in runs)
    print(f'\nCPU windows {windows} s of play; {psutil.cpu_count()} cores; '
          f'load average {os.getloadavg()[0]:.1f}\n')
    header = ' | '.join(f'run {k + 1}' for k in range(len(runs)))
    print(f'| {"measure":<{width}} | {header} | target |')
    print(f'|{"-" * (width + 2)}|' + '---|' * len(runs) + '---|')
    for name, values, target in rows:
        print(f'| {name:<{width}} | ' + ' | '.join(values) + f' | {target} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
