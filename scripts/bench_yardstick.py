#!/usr/bin/env python3
"""Arena speed against a reference commit, side by side: this machine's speed moves, a ratio not.

    .venv/bin/python scripts/bench_yardstick.py [--reference 969658c] [--reference-cpu-s S]
        [--passes 2] [-- scripts/arena.py --seed 1 --quiet]

This machine runs the same code up to twice as slowly from one minute to the next
(docs/arena.md, "Measuring on a machine whose speed moves"), so a CPU time alone cannot say
whether a commit is faster. Two processes pinned to the two cores see the same slow and quiet
stretches, though. So the reference commit is checked out in a temporary git worktree and its
run of the command (PYTHONPATH set to its src/*/) goes on one core while this tree's goes on
the other; the next pass swaps the cores. The table gives each run's CPU (user + system of the
process and its children), the ratio of the sums, and the ratio times --reference-cpu-s, the
reference's CPU on a day it was measured on a quiet machine (969658c: 33.0 s for the whole
`scripts/arena.py --seed 1`, 2026-12-24, the default for the default command): what this tree
would have taken that day. The
ground-truth SHA-256 of each run's summary.json says whether the two played the same match (a
commit that changes the play plays another one: the ratio then prices this tree's match in the
reference's currency). Both use this venv's installed roboroos_msgs. The worktree and the
output folders are removed at the end, on success and on failure. Run it alone: it fills both
cores.
"""
import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

from roboroos_bringup.flag_types import at_least

REPO = Path(__file__).resolve().parent.parent
DEFAULT_COMMAND = ('scripts/arena.py', '--seed', '1', '--quiet')
DEFAULT_REFERENCE = '969658c'
DEFAULT_REFERENCE_CPU_S = 33.0   # its whole scripts/arena.py --seed 1 on 2026-12-24 (docs/arena.md)
CORES = (0, 1)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--reference', default=DEFAULT_REFERENCE,
                        help='commit to compare with (any git revision); default %(default)s')
    parser.add_argument('--reference-cpu-s', type=at_least(float, 0.1),
                        help="the reference's CPU for the command on a quiet day (s, >= 0.1), "
                             "for the estimate of this tree's; default 33.0 for the default "
                             'reference and command (969658c, 2026-12-24), else no estimate')
    parser.add_argument('--passes', type=at_least(int, 1), default=2,
                        help='runs of each tree (count, >= 1; the cores swap every pass); '
                             'default %(default)s')
    parser.add_argument('--no-out', action='store_true',
                        help='add no --out to the command (one that writes no match folder, '
                             'e.g. scripts/bench_arena.py); no ground truth is compared then')
    parser.add_argument('command', nargs='*', default=list(DEFAULT_COMMAND),
                        help='the script and its flags, run from each tree with this venv\'s '
                             'python; an --out is added unless --no-out; default: '
                             + ' '.join(DEFAULT_COMMAND))
    return parser


def _pythonpath(tree: Path) -> str:
    return os.pathsep.join(str(p) for p in sorted((tree / 'src').glob('*/')) if p.is_dir())


def _start(tree: Path, core: int, command: list[str], out: Path | None,
           log: Path) -> subprocess.Popen:
    """The command from tree on core, its folder to out (None: no --out), errors to log."""
    env = dict(os.environ, PYTHONPATH=_pythonpath(tree),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    out_flag = [] if out is None else ['--out', str(out)]
    with open(log, 'w') as errors:
        return subprocess.Popen(['taskset', '-c', str(core), sys.executable, *command,
                                 *out_flag], cwd=tree, env=env,
                                stdout=subprocess.DEVNULL, stderr=errors)


def _cpu_s(process: subprocess.Popen, log: Path) -> float:
    """Wait for the process; user + system CPU of it and its children (s)."""
    _, status, usage = os.wait4(process.pid, 0)
    process.returncode = os.waitstatus_to_exitcode(status)
    if process.returncode != 0:
        raise RuntimeError(f'{" ".join(process.args)} exited with {process.returncode}: '
                           f'{log.read_text()[-2000:]}')
    return usage.ru_utime + usage.ru_stime


def _truth(out: Path) -> str:
    summary = out / 'summary.json'
    if not summary.exists():
        return '-'
    return json.loads(summary.read_text()).get('ground_truth_sha256', '-')[:8]


def main() -> int:
    args = build_parser().parse_args()
    if (os.cpu_count() or 1) < len(CORES) or shutil.which('taskset') is None:
        print('bench_yardstick: needs two cores and taskset', file=sys.stderr)
        return 2
    resolved = subprocess.run(['git', 'rev-parse', '--verify', '--quiet',
                               f'{args.reference}^{{commit}}'], cwd=REPO,
                              capture_output=True, text=True)
    if resolved.returncode != 0:
        print(f'bench_yardstick: --reference {args.reference!r} is not a commit of this '
              f'repository', file=sys.stderr)
        return 2
    reference = resolved.stdout.strip()
    head = subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], cwd=REPO,
                          capture_output=True, text=True).stdout.strip()
    # a SIGTERM ends the run through the finally below (the worktree removed), as Ctrl-C does
    signal.signal(signal.SIGTERM, lambda signum, frame: sys.exit(128 + signum))
    scratch = Path(tempfile.mkdtemp(prefix='bench_yardstick_'))
    worktree = scratch / 'reference'
    rows = []
    try:
        subprocess.run(['git', 'worktree', 'add', '--detach', '--quiet', str(worktree),
                        reference], cwd=REPO, check=True)
        for index in range(args.passes):
            cores = CORES if index % 2 == 0 else CORES[::-1]
            outs = scratch / f'reference_{index}', scratch / f'head_{index}'
            logs = tuple(out.with_suffix('.log') for out in outs)
            processes = tuple(_start(tree, core, args.command, None if args.no_out else out,
                                     log)
                              for tree, core, out, log in zip((worktree, REPO), cores, outs,
                                                              logs, strict=True))
            try:
                cpu = [_cpu_s(process, log) for process, log in zip(processes, logs,
                                                                       strict=True)]
            finally:
                for process in processes:
                    if process.returncode is None:
                        process.kill()
                        process.wait()
            rows.append((index + 1, cores[0], cpu[0], cpu[1], _truth(outs[0]), _truth(outs[1])))
            print(f'pass {index + 1}: reference {cpu[0]:.1f} s, HEAD {cpu[1]:.1f} s', flush=True)
    finally:
        subprocess.run(['git', 'worktree', 'remove', '--force', str(worktree)], cwd=REPO,
                       capture_output=True)
        shutil.rmtree(scratch, ignore_errors=True)
    known_s = args.reference_cpu_s
    if known_s is None and args.reference == DEFAULT_REFERENCE \
            and tuple(args.command) == DEFAULT_COMMAND:
        known_s = DEFAULT_REFERENCE_CPU_S
    total_reference = sum(r[2] for r in rows)
    total_head = sum(r[3] for r in rows)
    ratio = total_head / total_reference
    print(f'\n`{" ".join(args.command)}`, reference {reference[:7]}, HEAD {head}\n')
    print('| pass | reference on core | reference CPU s | HEAD CPU s | ground truth, reference '
          '/ HEAD |')
    print('|---|---|---|---|---|')
    for number, core, ref_s, head_s, ref_truth, head_truth in rows:
        print(f'| {number} | {core} | {ref_s:.1f} | {head_s:.1f} | {ref_truth} / {head_truth} |')
    print(f'| all | | {total_reference:.1f} | {total_head:.1f} | |')
    print(f'\nHEAD / reference: {ratio:.3f}')
    if known_s is not None:
        print(f"on the reference's quiet day ({known_s:.1f} s): about {ratio * known_s:.1f} s")
    return 0


if __name__ == '__main__':
    sys.exit(main())
