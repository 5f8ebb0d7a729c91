#!/usr/bin/env python3
"""Benchmark of the referee and the opponents: CPU of each node and the opponents' loop rate.

Usage: .venv/bin/python scripts/bench_opponents.py [--seconds 30] [--domain 51]
       [--strategy chaser] [--half-length 20]
Starts sim_node, referee_node and opponents_node as real processes (localhost discovery, the
given ROS_DOMAIN_ID), lets a match run, samples each process's CPU with psutil, and prints one
table with the opponents' control-loop log lines and the referee's events. Always stops them.
"""
import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import psutil

from roboroos_common import launching


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=30.0)
    parser.add_argument('--domain', type=int, default=51)
    parser.add_argument('--strategy', default='chaser')
    parser.add_argument('--half-length', type=float, default=20.0)
    args = parser.parse_args()
    os.chdir(Path(__file__).resolve().parents[1])
    print(f'running: {" ".join(sys.argv)}')
    log_dir = Path(tempfile.mkdtemp(prefix='bench_opponents_'))
    nodes = []
    try:
        nodes.append(launching.start_node('roboroos_sim', 'sim_node', args.domain, log_dir))
        time.sleep(1.0)
        nodes.append(launching.start_node(
            'roboroos_sim', 'referee_node', args.domain, log_dir,
            params={'half_length_s': float(args.half_length), 'kickoff_first': 'theirs'}))
        nodes.append(launching.start_node(
            'roboroos_sim', 'opponents_node', args.domain, log_dir,
            params={'strategy': args.strategy, 'status_period_s': 5.0}))
        time.sleep(3.0)   # start-up and discovery are not what we measure
        processes = [psutil.Process(node.pid) for node in nodes]
        for process in processes:
            process.cpu_percent(None)
        time.sleep(args.seconds)
        cpu = [process.cpu_percent(None) for process in processes]
        for node in nodes:
            if not node.alive():
                print(f'{node.label} died:\n{node.log_tail()}')
                return 1
    finally:
        for node in reversed(nodes):
            node.stop()
    print(f'\n| node | CPU % of one core over {args.seconds:.0f} s |')
    print('|---|---|')
    for node, percent in zip(nodes, cpu, strict=True):
        print(f'| {node.label} | {percent:.1f} |')
    opponents_log = nodes[2].log_path.read_text(errors='replace').splitlines()
    referee_log = nodes[1].log_path.read_text(errors='replace').splitlines()
    print('\nopponents_node:')
    for line in opponents_log:
        if 'control loop' in line:
            print('  ' + line.split(']: ', 1)[-1])
    print('referee_node:')
    for line in referee_log:
        if ': half ' in line:
            print('  ' + line.split(']: ', 1)[-1])
    return 0


if __name__ == '__main__':
    sys.exit(main())
