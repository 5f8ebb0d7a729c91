"""Robots on their own hosts: one network namespace per host on this machine (no ROS here).

The 1998 system ran vision and MAPS on a PC and each robot's navigation on the robot, joined only
by a radio. A HostSet makes that layout with Linux network namespaces (root only):

    <tag>_pc   the PC: sim, camera, referee, opponents, vision, MAPS, RF, the match itself
    <tag>_r0 … <tag>_r4   one robot each (robot_node N)
    <tag>_br   the bridge br0 ("the air"): a veth pair joins each host's eth0 to it

<tag> is rr_<pid of the creating process>, so concurrent runs never meet and a set whose creator
is dead is stale (clean_stale() removes it and the processes still in it). Links are created
directly inside the namespaces (`ip link add ... netns`), addresses exist only on them, and no
process of the run is left in the machine's own namespace: even the bridge has a namespace.
Discovery is unicast (discovery_env): every process keeps ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
and gets ROS_STATIC_PEERS (the PC knows every robot's address, each robot the PC's), or a Fast
DDS discovery server on the PC (ROS_DISCOVERY_SERVER). The network gives the radio's real faults
that this kernel allows (it has no netem): a rate cap per robot link (tbf, both directions) and a
link that goes down and up (cut()). link_counters() reads what each robot's eth0 received.
"""
import contextlib
import json
import os
import re
import signal
import subprocess
import time
from dataclasses import dataclass

TAG_PREFIX = 'rr_'
SUBNET = '10.213.0'                 # /24 inside our namespaces only; .1 the PC, .10+N robot N
PC_ADDRESS = f'{SUBNET}.1'
DISCOVERY_SERVER_PORT = 11811
DISCOVERY_MODES = ('static', 'server')
FM_RATE_KBITPS = 40.0               # the 1998 FM radio's data rate
_TAG_RE = re.compile(r'^(rr_(\d+))_(pc|br|r\d+)$')


class HostsError(RuntimeError):
    """A namespace, link or qdisc could not be made or changed; the message has ip's words."""


def robot_address(robot_id: int) -> str:
    return f'{SUBNET}.{10 + robot_id}'


def _run(argv: list[str], check: bool = True) -> subprocess.CompletedProcess:
    """argv to completion in its own session: a Ctrl-C at the terminal goes to the harness (which
    stops the match and cleans up), never to an `ip`/`tc` call it has in flight; killed, that
    call's failure would end the harness before its clean-up and report."""
    result = subprocess.run(argv, capture_output=True, text=True, start_new_session=True)
    if check and result.returncode != 0:
        raise HostsError(f'{" ".join(argv)}: {result.stderr.strip() or result.returncode}')
    return result


def list_namespaces() -> list[str]:
    """Names of the machine's named network namespaces (`ip netns list`)."""
    result = _run(['ip', 'netns', 'list'], check=False)
    return [line.split()[0] for line in result.stdout.splitlines() if line.strip()]


def netns_usable() -> str:
    """'' when `ip netns` works here, else why not (tests skip with it)."""
    if os.geteuid() != 0:
        return 'network namespaces need root'
    probe = f'{TAG_PREFIX}{os.getpid()}_probe'
    result = _run(['ip', 'netns', 'add', probe], check=False)
    if result.returncode != 0:
        return f'ip netns add refused: {result.stderr.strip()}'
    _run(['ip', 'netns', 'del', probe], check=False)
    return ''


def _pid_alive(pid: int) -> bool:
    try:
        state = open(f'/proc/{pid}/stat').read().rsplit(')', 1)[1].split()[0]
    except (FileNotFoundError, IndexError):
        return False
    return state != 'Z'


def namespace_pids(namespace: str) -> list[int]:
    """Pids of the processes in a namespace (`ip netns pids`)."""
    result = _run(['ip', 'netns', 'pids', namespace], check=False)
    return [int(p) for p in result.stdout.split() if p.isdigit()]


def _remove_namespace(namespace: str, grace_s: float = 3.0) -> None:
    """SIGTERM what runs in it, SIGKILL what is left after grace_s, then delete it (which
    removes its links: each veth's peer goes with it)."""
    for sig, wait_s in ((signal.SIGTERM, grace_s), (signal.SIGKILL, 1.0)):
        pids = namespace_pids(namespace)
        if not pids:
            break
        for pid in pids:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, sig)
        deadline = time.monotonic() + wait_s
        while namespace_pids(namespace) and time.monotonic() < deadline:
            time.sleep(0.1)
    _run(['ip', 'netns', 'del', namespace], check=False)


def clean_stale() -> list[str]:
    """Remove every rr_<pid>_* namespace whose creating process is gone (a killed run's), with
    the processes still in it; returns the namespaces removed."""
    removed = []
    for namespace in list_namespaces():
        match = _TAG_RE.match(namespace)
        if match and not _pid_alive(int(match.group(2))):
            _remove_namespace(namespace, grace_s=1.0)
            removed.append(namespace)
    return removed


@dataclass(frozen=True)
class Host:
    """One "machine": its namespace, its address on eth0 and the bridge's port to it."""

    key: str            # 'pc' or 'robot_<id>'
    namespace: str
    address: str
    bridge_port: str    # the veth end in the bridge namespace


class HostSet:
    """The namespaces of one run: make them with create(), always remove() them.

    Use as a context manager; SIGINT/SIGTERM in the with-block are the caller's to turn into an
    exception (scripts/hosts.py does), so the exit runs remove().

    Args:
        robot_count: robots, each on a host of its own.
        tag: the run's name prefix (default rr_<our pid>).
    """

    def __init__(self, robot_count: int = 5, tag: str | None = None):
        if not 1 <= robot_count <= 10:
            raise ValueError(f'robot_count {robot_count} must be in 1..10')
        self.tag = tag or f'{TAG_PREFIX}{os.getpid()}'
        self.bridge = f'{self.tag}_br'
        self.pc = Host('pc', f'{self.tag}_pc', PC_ADDRESS, 'v_pc')
        self.robots = {i: Host(f'robot_{i}', f'{self.tag}_r{i}', robot_address(i), f'v_r{i}')
                       for i in range(robot_count)}
        self.caps_kbitps: dict[int, float] = {}

    @property
    def hosts(self) -> list[Host]:
        return [self.pc, *self.robots.values()]

    def namespaces(self) -> list[str]:
        return [self.bridge] + [host.namespace for host in self.hosts]

    def __enter__(self) -> 'HostSet':
        self.create()
        return self

    def __exit__(self, *exc) -> None:
        self.remove()

    def create(self) -> None:
        """Make the bridge and every host, each joined to the bridge and up; on any failure
        remove what was made and raise HostsError."""
        try:
            _run(['ip', 'netns', 'add', self.bridge])
            _run(['ip', '-n', self.bridge, 'link', 'add', 'br0', 'type', 'bridge'])
            _run(['ip', '-n', self.bridge, 'link', 'set', 'br0', 'up'])
            for host in self.hosts:
                _run(['ip', 'netns', 'add', host.namespace])
                _run(['ip', 'link', 'add', 'eth0', 'netns', host.namespace, 'type', 'veth',
                      'peer', 'name', host.bridge_port, 'netns', self.bridge])
                _run(['ip', '-n', self.bridge, 'link', 'set', host.bridge_port,
                      'master', 'br0', 'up'])
                _run(['ip', '-n', host.namespace, 'addr', 'add', f'{host.address}/24',
                      'dev', 'eth0'])
                _run(['ip', '-n', host.namespace, 'link', 'set', 'lo', 'up'])
                _run(['ip', '-n', host.namespace, 'link', 'set', 'eth0', 'up'])
        except HostsError:
            self.remove()
            raise

    def remove(self) -> None:
        """Stop every process in the run's namespaces and delete them (and so their links)."""
        present = set(list_namespaces())
        for namespace in reversed(self.namespaces()):
            if namespace in present:
                _remove_namespace(namespace)

    def host(self, key: str) -> Host:
        """'pc' or 'robot_<id>'."""
        for host in self.hosts:
            if host.key == key:
                return host
        raise KeyError(f'no host {key!r} (hosts: {", ".join(h.key for h in self.hosts)})')

    # --- the radio as a network ---------------------------------------------------------------
    def cap(self, robot_id: int, rate_kbitps: float, latency_s: float = 0.4) -> None:
        """Cap robot robot_id's link at rate_kbitps in both directions (tbf on the robot's eth0
        and on the bridge's port to it). The bucket holds 0.25 s at the rate but at least two
        full-size frames (a bucket smaller than the MTU would drop every large datagram, and
        DDS sends in bursts); what would wait longer than latency_s is dropped."""
        if not rate_kbitps > 0.0:
            raise ValueError(f'rate_kbitps {rate_kbitps} must be > 0')
        burst_bytes = max(2 * 1514, int(rate_kbitps * 1000 / 8 * 0.25))
        host = self.robots[robot_id]
        for namespace, device in ((host.namespace, 'eth0'), (self.bridge, host.bridge_port)):
            _run(['tc', '-n', namespace, 'qdisc', 'replace', 'dev', device, 'root', 'tbf',
                  'rate', f'{rate_kbitps}kbit', 'burst', str(burst_bytes), 'latency',
                  f'{int(latency_s * 1000)}ms'])
        self.caps_kbitps[robot_id] = rate_kbitps

    def qdisc_stats(self, robot_id: int) -> dict[str, dict]:
        """tc's counters of the robot link's root qdiscs (bytes and packets sent, drops,
        overlimits, backlog), {'to_robot': ..., 'from_robot': ...}."""
        host = self.robots[robot_id]
        stats = {}
        for direction, namespace, device in (('to_robot', self.bridge, host.bridge_port),
                                             ('from_robot', host.namespace, 'eth0')):
            result = _run(['tc', '-n', namespace, '-s', '-j', 'qdisc', 'show', 'dev', device])
            qdiscs = json.loads(result.stdout or '[]')
            root = next((q for q in qdiscs if q.get('root')), qdiscs[0] if qdiscs else {})
            stats[direction] = {key: root.get(key) for key in (
                'kind', 'bytes', 'packets', 'drops', 'overlimits', 'backlog')}
        return stats

    def set_link(self, robot_id: int, up: bool) -> None:
        """Robot robot_id's eth0 up or down (down: nothing in or out, as out of radio range)."""
        _run(['ip', '-n', self.robots[robot_id].namespace, 'link', 'set', 'eth0',
              'up' if up else 'down'])

    def link_counters(self, host_key: str) -> tuple[int, int]:
        """(received bytes, sent bytes) on the host's eth0 so far."""
        result = _run(['ip', '-n', self.host(host_key).namespace, '-s', '-j', 'link', 'show',
                       'dev', 'eth0'])
        stats = json.loads(result.stdout)[0]['stats64']
        return stats['rx']['bytes'], stats['tx']['bytes']

    # --- running processes on a host ----------------------------------------------------------
    def exec_argv(self, host_key: str, argv: list[str], env: dict[str, str]) -> list[str]:
        """argv run in the host's namespace with env set (`ip netns exec` execs in place: the
        pid stays that of the process started, so signals to it reach the program)."""
        return (['ip', 'netns', 'exec', self.host(host_key).namespace, 'env']
                + [f'{key}={value}' for key, value in env.items()] + argv)

    def discovery_env(self, host_key: str, mode: str) -> dict[str, str]:
        """What a process on host_key needs to find the others without multicast.

        'static': unicast to listed peers (the PC lists every robot, a robot the PC);
        'server': a client of the Fast DDS discovery server on the PC (discovery_server_argv).
        Both keep ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST: no multicast anywhere.
        """
        if mode not in DISCOVERY_MODES:
            raise ValueError(f"discovery mode {mode!r} is not 'static' or 'server'")
        env = {'ROS_AUTOMATIC_DISCOVERY_RANGE': 'LOCALHOST'}
        if mode == 'server':
            env['ROS_DISCOVERY_SERVER'] = f'{PC_ADDRESS}:{DISCOVERY_SERVER_PORT}'
            env['ROS_STATIC_PEERS'] = ''
        elif host_key == 'pc':
            env['ROS_STATIC_PEERS'] = ';'.join(h.address for h in self.robots.values())
        else:
            env['ROS_STATIC_PEERS'] = PC_ADDRESS
        return env


def discovery_server_argv(fastdds: str) -> list[str]:
    """The Fast DDS discovery server of 'server' mode, listening on the PC's address."""
    return [fastdds, 'discovery', '-i', '0', '-l', PC_ADDRESS, '-p', str(DISCOVERY_SERVER_PORT)]
