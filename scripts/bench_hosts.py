#!/usr/bin/env python3
"""Measure discovery across hosts: matches through scripts/hosts.py with each discovery mode, and
a table of how long the graph took to come up and what each robot link carried during play.

    sudo .venv/bin/python scripts/bench_hosts.py --runs 2 --half-length-s 20

Every run is a whole match (root only; docs/architecture.md, "Robots on their own hosts"); each
leaves its folder under --out. Rates are the medians over the five robots of each robot's median
1 s window (bytes of Ethernet frames on its eth0).
"""
import argparse
import json
import statistics
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def one_run(out: Path, mode: str, half_length_s: float, seed: int, domain_id: int) -> dict:
    argv = [sys.executable, str(REPO / 'scripts' / 'hosts.py'), '--discovery', mode, '--',
            '--out', str(out), '--domain-id', str(domain_id), '--halves', '1',
            '--half-length-s', str(half_length_s), '--opponents', 'wander', '--seed', str(seed)]
    with (out.parent / f'{out.name}.console.txt').open('w') as console:
        code = subprocess.run(argv, stdout=console, stderr=subprocess.STDOUT, cwd=REPO).returncode
    report = json.loads((out / 'hosts.json').read_text())
    rates = report['link_rates'].values()
    return {'code': code, 'up_s': report['graph_up_after_s'],
            'rx': statistics.median(r['rx_median_Bps'] for r in rates),
            'rx_max': max(r['rx_max_Bps'] for r in rates),
            'tx': statistics.median(r['tx_median_Bps'] for r in rates)}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=2, help='matches per discovery mode')
    parser.add_argument('--half-length-s', type=float, default=20.0, help='play per match (s)')
    parser.add_argument('--seed', type=int, default=3)
    parser.add_argument('--domain-id', type=int, default=90, help='ROS domain of the matches')
    parser.add_argument('--out', type=Path, default=Path('out/bench_hosts'))
    args = parser.parse_args()
    if args.runs < 1 or not args.half_length_s > 0:
        parser.error('--runs must be >= 1 and --half-length-s > 0')
    rows = []
    for mode in ('static', 'server'):
        for run in range(args.runs):
            out = args.out / f'{mode}_{run}'
            out.mkdir(parents=True, exist_ok=True)
            result = one_run(out, mode, args.half_length_s, args.seed, args.domain_id)
            rows.append((mode, run, result))
            print(f'{mode} run {run}: {result}', flush=True)
    print('\n| discovery | run | exit | graph up after (s) | robot received B/s median '
          '(max 1 s) | robot sent B/s median |\n|---|---|---|---|---|---|')
    for mode, run, r in rows:
        up = '-' if r['up_s'] is None else f'{r["up_s"]:.1f}'
        print(f'| {mode} | {run} | {r["code"]} | {up} | {r["rx"]:.0f} ({r["rx_max"]:.0f}) '
              f'| {r["tx"]:.0f} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
