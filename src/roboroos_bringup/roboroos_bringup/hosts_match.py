"""A whole match across hosts: scripts/match.py in the PC's namespace, each robot in its own.

    scripts/hosts.py [--discovery static|server] [--cap-kbitps 40] [--cut 3:5:2] -- <match.py args>

scripts/match.py is run unchanged: it starts on the PC host (roboroos_bringup.hosts) and so do
the nodes it starts, except robot_node. That one it finds, the way `ros2 run` does, through
AMENT_PREFIX_PATH, whose first entry here is an overlay prefix of this run: its
lib/roboroos_robot/robot_node is a wrapper that moves the node into the namespace of the robot its
`-r __ns:=/robot_<id>` names, with that host's discovery environment, and execs the real one (same
pid: the supervisor's signals, restarts and CPU readings work as on one host). The match config
is the given one with hw_backend 'topic' for sim, robots and opponents: no shared memory crosses
a host. Everything else (output folder, exit code, the report) is match.py's own.

While the match runs the harness reads each robot's eth0 counters every second, cuts links on
schedule (--cut ROBOT:AT_S:FOR_S, AT_S after the referee's first PLAY) and, at the end, writes
hosts.json and hosts.md into the output folder: the layout, the discovery mode, the caps, the cuts
with their wall times, the bytes per second each robot received and sent during play, tbf's
counters. SIGINT/SIGTERM go to the match (it stops cleanly); the namespaces, links and every
process in them are removed on any exit, and a killed run's leftovers on the next start.
"""
import argparse
import json
import logging
import os
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from roboroos_bringup.hosts import (
    DISCOVERY_MODES,
    FM_RATE_KBITPS,
    HostSet,
    clean_stale,
    discovery_server_argv,
)
from roboroos_bringup.match_config import default_config_path
from roboroos_common.launching import ament_prefixes, find_executable

LOG = logging.getLogger('roboroos.hosts')
REPO = Path(__file__).resolve().parents[3]
TOPIC_NODES = ('sim', 'robot', 'opponents')   # the nodes with an hw_backend parameter
SAMPLE_PERIOD_S = 1.0
IP = shutil.which('ip') or '/usr/sbin/ip'


@dataclass(frozen=True)
class Cut:
    """Robot robot_id's link down at_s after the first PLAY, for down_s."""

    robot_id: int
    at_s: float
    down_s: float

    @classmethod
    def parse(cls, text: str) -> 'Cut':
        try:
            robot, at, down = text.split(':')
            cut = cls(int(robot), float(at), float(down))
        except ValueError as error:
            raise argparse.ArgumentTypeError(
                f'--cut {text!r}: expected ROBOT:AT_S:FOR_S, e.g. 3:5:2') from error
        if cut.at_s < 0 or not cut.down_s > 0:
            raise argparse.ArgumentTypeError(f'--cut {text!r}: AT_S >= 0 and FOR_S > 0 needed')
        return cut


def parse_args(argv: list[str]) -> tuple[argparse.Namespace, list[str]]:
    parser = argparse.ArgumentParser(
        description='Play scripts/match.py with the PC and each robot on a host of its own '
                    '(network namespaces; root only). Arguments after -- go to match.py.')
    parser.add_argument('--discovery', choices=DISCOVERY_MODES, default='server',
                        help="'static': unicast ROS_STATIC_PEERS; 'server': a Fast DDS "
                             'discovery server on the PC (default server: measured better, '
                             'docs/architecture.md)')
    parser.add_argument('--cap-kbitps', type=float, nargs='?', const=FM_RATE_KBITPS,
                        help=f'cap every robot link at this rate with tbf (kbit/s; alone: the '
                             f'1998 FM rate, {FM_RATE_KBITPS:.0f})')
    parser.add_argument('--robot-cap', type=_robot_cap, action='append', default=[],
                        metavar='ROBOT:KBITPS', help='cap one robot link at its own rate '
                        '(overrides --cap-kbitps for it; repeatable)')
    parser.add_argument('--caps-at-play', action='store_true',
                        help='apply the caps at the first PLAY, not before the start (at the FM '
                             'rate discovery itself does not get through)')
    parser.add_argument('--cut', type=Cut.parse, action='append', default=[],
                        help='ROBOT:AT_S:FOR_S: take that robot\'s link down AT_S after the '
                             'first PLAY for FOR_S (repeatable)')
    parser.add_argument('--clean', action='store_true',
                        help='only remove the namespaces of killed runs, then exit')
    if '--' in argv:
        split = argv.index('--')
        own, match_args = argv[:split], argv[split + 1:]
    else:
        own, match_args = argv, []
    args = parser.parse_args(own)
    if args.cap_kbitps is not None and not args.cap_kbitps > 0:
        parser.error(f'--cap-kbitps {args.cap_kbitps} must be > 0')
    return args, match_args


def _robot_cap(text: str) -> tuple[int, float]:
    try:
        robot, rate = text.split(':')
        cap = int(robot), float(rate)
    except ValueError as error:
        raise argparse.ArgumentTypeError(
            f'--robot-cap {text!r}: expected ROBOT:KBITPS, e.g. 4:40') from error
    if not cap[1] > 0:
        raise argparse.ArgumentTypeError(f'--robot-cap {text!r}: the rate must be > 0')
    return cap


def link_caps(args: argparse.Namespace, robot_ids) -> dict[int, float]:
    """The rate cap of each capped robot link (kbit/s)."""
    caps = {i: args.cap_kbitps for i in robot_ids if args.cap_kbitps is not None}
    for robot_id, rate in args.robot_cap:
        if robot_id not in robot_ids:
            raise ValueError(f'--robot-cap: no robot {robot_id} (robots {sorted(robot_ids)})')
        caps[robot_id] = rate
    return caps


def _option(argv: list[str], name: str) -> str | None:
    """The value of --name in argv (either '--name v' or '--name=v'), else None."""
    for i, arg in enumerate(argv):
        if arg == name and i + 1 < len(argv):
            return argv[i + 1]
        if arg.startswith(name + '='):
            return arg.split('=', 1)[1]
    return None


def topic_config(source: Path, target: Path) -> int:
    """Write source's match config with hw_backend 'topic' for TOPIC_NODES; returns the robot
    count."""
    document = yaml.safe_load(source.read_text()) or {}
    nodes = document.get('nodes', {})
    for key in TOPIC_NODES:
        if key in nodes:
            nodes[key]['params'] = dict(nodes[key].get('params') or {}, hw_backend='topic')
    target.write_text(yaml.safe_dump(document, sort_keys=False))
    return int(nodes.get('robot', {}).get('count', 1))


def write_robot_overlay(prefix: Path, hosts: HostSet, discovery: str) -> None:
    """An ament prefix whose roboroos_robot/robot_node runs the real one on its robot's host."""
    real = find_executable('roboroos_robot', 'robot_node')
    index = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages'
    index.mkdir(parents=True, exist_ok=True)
    (index / 'roboroos_robot').write_text('')
    cases = []
    for robot_id, host in hosts.robots.items():
        exports = ' '.join(f'export {k}={shlex.quote(v)};'
                           for k, v in hosts.discovery_env(host.key, discovery).items())
        cases.append(f'    __ns:=/robot_{robot_id}) ns={host.namespace}; {exports} ;;')
    wrapper = prefix / 'lib' / 'roboroos_robot' / 'robot_node'
    wrapper.parent.mkdir(parents=True, exist_ok=True)
    wrapper.write_text('\n'.join([
        '#!/bin/sh',
        '# robot_node on the host of the robot that -r __ns:= names (roboroos_bringup.hosts_match)',
        'ns=',
        'for arg in "$@"; do',
        '  case "$arg" in',
        *cases,
        '  esac',
        'done',
        '[ -n "$ns" ] || { echo "robot_node wrapper: no -r __ns:=/robot_<id> of this run in: $*"'
        ' >&2; exit 2; }',
        f'exec {IP} netns exec "$ns" {shlex.quote(str(real))} "$@"',
        '']))
    wrapper.chmod(0o755)


class LinkLog:
    """Each robot's eth0 counters, read every SAMPLE_PERIOD_S: (wall s, rx bytes, tx bytes)."""

    def __init__(self, hosts: HostSet):
        self._hosts = hosts
        self.samples: dict[int, list[tuple[float, int, int]]] = {i: [] for i in hosts.robots}
        self._next_s = 0.0

    def sample(self) -> None:
        now = time.monotonic()
        if now < self._next_s:
            return
        self._next_s = now + SAMPLE_PERIOD_S
        wall_s = time.time()
        for robot_id in self.samples:
            rx, tx = self._hosts.link_counters(f'robot_{robot_id}')
            self.samples[robot_id].append((wall_s, rx, tx))

    def rates(self, from_s: float, to_s: float) -> dict[int, dict]:
        """Per robot: median and peak received and sent bytes/s over whole sample periods
        between from_s and to_s (wall clock)."""
        table = {}
        for robot_id, samples in self.samples.items():
            window = [s for s in samples if from_s <= s[0] <= to_s]
            pairs = [(a, b) for a, b in zip(window, window[1:], strict=False) if b[0] > a[0]]
            rx = [(b[1] - a[1]) / (b[0] - a[0]) for a, b in pairs]
            tx = [(b[2] - a[2]) / (b[0] - a[0]) for a, b in pairs]
            table[robot_id] = {
                'rx_median_Bps': statistics.median(rx) if rx else None,
                'rx_max_Bps': max(rx) if rx else None,
                'tx_median_Bps': statistics.median(tx) if tx else None,
                'rx_total_bytes': window[-1][1] - window[0][1] if len(window) > 1 else None,
                'seconds': window[-1][0] - window[0][0] if len(window) > 1 else 0.0}
        return table


class _MatchLog:
    """Wall times at which match.log first said the graph is up, PLAY and full time (read as it
    grows, so within one poll of the line)."""

    def __init__(self, path: Path):
        self._path = path
        self._offset = 0
        self._partial = ''
        self.up_s: float | None = None
        self.play_s: float | None = None
        self.full_time_s: float | None = None

    def poll(self) -> None:
        if self.full_time_s is not None or not self._path.exists():
            return
        with self._path.open(errors='replace') as file:
            file.seek(self._offset)
            text = self._partial + file.read()
            self._offset = file.tell()
        text, _, self._partial = text.rpartition('\n')
        now = time.time()
        if self.up_s is None and 'nodes are up' in text:
            self.up_s = now
        if self.play_s is None and ' PLAY ' in text:
            self.play_s = now
        if 'full time' in text:
            self.full_time_s = now


def run(args: argparse.Namespace, match_args: list[str]) -> int:
    removed = clean_stale()
    if removed:
        LOG.info('removed namespaces of killed runs: %s', ', '.join(removed))
    out = Path(_option(match_args, '--out') or
               Path('out') / time.strftime('match_%Y%m%d_%H%M%S'))
    if _option(match_args, '--out') is None:
        match_args = ['--out', str(out), *match_args]
    out.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix='roboroos_hosts_'))
    config = work / 'match_topic.yaml'
    robot_count = topic_config(Path(_option(match_args, '--config') or default_config_path()),
                               config)
    match_args = _strip_option(match_args, '--config') + ['--config', str(config)]
    hosts = HostSet(robot_count)
    stop = {'signum': None}

    def on_signal(signum, frame):
        stop['signum'] = signum
    previous = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        hosts.create()
        return _play(args, match_args, hosts, work, out, stop)
    finally:
        hosts.remove()
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        for path in sorted(work.rglob('*'), reverse=True):
            path.rmdir() if path.is_dir() else path.unlink()
        work.rmdir()


def _strip_option(argv: list[str], name: str) -> list[str]:
    kept, skip = [], False
    for i, arg in enumerate(argv):
        if skip:
            skip = False
            continue
        if arg == name and i + 1 < len(argv):
            skip = True
            continue
        if arg.startswith(name + '='):
            continue
        kept.append(arg)
    return kept


def _play(args, match_args: list[str], hosts: HostSet, work: Path, out: Path, stop) -> int:
    write_robot_overlay(work / 'overlay', hosts, args.discovery)
    caps = link_caps(args, hosts.robots)
    if not args.caps_at_play:
        _apply_caps(hosts, caps)
    env = {'AMENT_PREFIX_PATH': os.pathsep.join(
        [str(work / 'overlay')] + [str(p) for p in ament_prefixes()])}
    env.update(hosts.discovery_env('pc', args.discovery))
    server = None
    if args.discovery == 'server':
        fastdds = str(Path(sys.executable).parent / 'fastdds')
        with (out / 'discovery_server.log').open('w') as server_log:
            server = subprocess.Popen(hosts.exec_argv('pc', discovery_server_argv(fastdds), {}),
                                      stdout=server_log, stderr=subprocess.STDOUT,
                                      start_new_session=True)
    argv = hosts.exec_argv('pc', [sys.executable, str(REPO / 'scripts' / 'match.py'),
                                  *match_args], env)
    LOG.info('hosts %s: PC %s, robots %s; discovery %s; caps (kbit/s) %s; cuts %s', hosts.tag,
             hosts.pc.address, ', '.join(h.address for h in hosts.robots.values()),
             args.discovery, caps or 'none', args.cut or 'none')
    if stop['signum'] is not None:        # Ctrl-C while the hosts were being made
        return 128 + stop['signum']
    started_s = time.time()
    match = subprocess.Popen(argv, start_new_session=True)
    links, log = LinkLog(hosts), _MatchLog(out / 'match.log')
    cuts = [{'robot_id': c.robot_id, 'at_s': c.at_s, 'down_s': c.down_s,
             'down_wall_s': None, 'up_wall_s': None} for c in args.cut]
    signalled = False
    while match.poll() is None:
        if stop['signum'] is not None and not signalled:
            os.killpg(match.pid, stop['signum'])   # match.py stops its nodes and reports
            signalled = True
        log.poll()
        links.sample()
        _apply_cuts(hosts, cuts, log.play_s)
        if args.caps_at_play and log.play_s is not None and caps and not hosts.caps_kbitps:
            _apply_caps(hosts, caps)
        time.sleep(0.05)
    for cut in cuts:                                  # a link left down comes back up
        if cut['down_wall_s'] is not None and cut['up_wall_s'] is None:
            hosts.set_link(cut['robot_id'], True)
    if server is not None:
        server.terminate()
        server.wait(timeout=5)
    ended_s = time.time()
    _write_report(out, hosts, args, cuts, links, log, started_s, ended_s)
    return match.returncode if stop['signum'] is None else 128 + stop['signum']


def _apply_caps(hosts: HostSet, caps: dict[int, float]) -> None:
    for robot_id, rate_kbitps in caps.items():
        hosts.cap(robot_id, rate_kbitps)
    LOG.info('links capped (kbit/s): %s', caps)


def _apply_cuts(hosts: HostSet, cuts: list[dict], play_s: float | None) -> None:
    if play_s is None:
        return
    now = time.time()
    for cut in cuts:
        if cut['down_wall_s'] is None and now >= play_s + cut['at_s']:
            hosts.set_link(cut['robot_id'], False)
            cut['down_wall_s'] = time.time()
            LOG.info('robot_%d link down for %.1f s', cut['robot_id'], cut['down_s'])
        elif (cut['down_wall_s'] is not None and cut['up_wall_s'] is None
              and now >= cut['down_wall_s'] + cut['down_s']):
            hosts.set_link(cut['robot_id'], True)
            cut['up_wall_s'] = time.time()
            LOG.info('robot_%d link up again', cut['robot_id'])


def _write_report(out: Path, hosts: HostSet, args, cuts, links: LinkLog, log: _MatchLog,
                  started_s: float, ended_s: float) -> None:
    play_from = log.play_s if log.play_s is not None else started_s
    play_to = log.full_time_s if log.full_time_s is not None else ended_s
    rates = links.rates(play_from, play_to)
    qdiscs = {}
    qdiscs = {robot_id: hosts.qdisc_stats(robot_id) for robot_id in hosts.caps_kbitps}
    report = {
        'tag': hosts.tag, 'discovery': args.discovery, 'caps_kbitps': hosts.caps_kbitps,
        'pc': {'namespace': hosts.pc.namespace, 'address': hosts.pc.address},
        'robots': {i: {'namespace': h.namespace, 'address': h.address}
                   for i, h in hosts.robots.items()},
        'graph_up_after_s': None if log.up_s is None else log.up_s - started_s,
        'play_wall_s': [play_from, play_to], 'cuts': cuts, 'link_rates': rates,
        'qdiscs': qdiscs, 'link_samples': links.samples}
    (out / 'hosts.json').write_text(json.dumps(report, indent=1))
    lines = ['# Hosts', '',
             f'PC `{hosts.pc.namespace}` {hosts.pc.address}; discovery {args.discovery}; '
             f'graph up after '
             + ('never' if log.up_s is None else f'{log.up_s - started_s:.1f} s')
             + '; rates over play', '',
             '| robot | namespace | cap (kbit/s) | received B/s (median, max) | '
             'sent B/s (median) | tbf drops to / from it |', '|---|---|---|---|---|---|']
    for robot_id, host in hosts.robots.items():
        rate = rates[robot_id]
        drops = '/'.join(str(qdiscs[robot_id][d]['drops']) for d in ('to_robot', 'from_robot')) \
            if robot_id in qdiscs else '-'
        lines.append(f'| {robot_id} | {host.namespace} | '
                     f'{hosts.caps_kbitps.get(robot_id, "-")} | {_fmt(rate["rx_median_Bps"])}, '
                     f'{_fmt(rate["rx_max_Bps"])} | {_fmt(rate["tx_median_Bps"])} | {drops} |')
    for cut in cuts:
        lines.append(f'\nrobot_{cut["robot_id"]} link down {cut["down_s"]:.1f} s from '
                     f'{cut["at_s"]:.1f} s after the first PLAY')
    (out / 'hosts.md').write_text('\n'.join(lines) + '\n')
    print('\n'.join(lines))


def _fmt(value) -> str:
    return '-' if value is None else f'{value:.0f}'


def main(argv=None) -> int:
    logging.basicConfig(level=logging.INFO, format='%(asctime)s hosts: %(message)s',
                        datefmt='%H:%M:%S', stream=sys.stdout)
    args, match_args = parse_args(sys.argv[1:] if argv is None else argv)
    if args.clean:
        removed = clean_stale()
        print('removed: ' + (', '.join(removed) or 'nothing'))
        return 0
    return run(args, match_args)
