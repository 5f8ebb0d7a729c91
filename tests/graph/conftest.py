"""Fixtures that run real node processes over DDS and always stop them.

`graph` gives a test its own ROS_DOMAIN_ID (localhost-only discovery), starts node executables as
real processes (`graph.start('roboroos_sim', 'sim_node', params={...})`), and owns a probe node in
the test process to wait for topics, publish and collect messages. Every process it started is
stopped when the test ends, passes, fails or is interrupted; a process that died early fails the
test with the end of its log.
"""
import contextlib
import itertools
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest
import rclpy
from rcl_interfaces.srv import SetParameters
from rclpy.context import Context
from rclpy.exceptions import InvalidHandle
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, qos_profile_system_default

from roboroos_common import hardware_interface
from roboroos_common.launching import NodeProcess, start_node
from roboroos_common.spin_thread import SpinThread

REPO = Path(__file__).resolve().parents[2]

# Domain ids 101-230 for tests, offset by pid so concurrent suites on one machine do not meet.
_DOMAIN_BASE = 101
_DOMAIN_SPAN = 130
_domains = itertools.count((os.getpid() * 17) % _DOMAIN_SPAN)
_used_domains: set[str] = set()


def next_domain_id() -> int:
    domain_id = _DOMAIN_BASE + next(_domains) % _DOMAIN_SPAN
    _used_domains.add(str(domain_id))
    return domain_id


class WaitTimeout(AssertionError):
    """A wait ran past its deadline; the message says what was awaited."""


def _spin_on_after_invalid_handle(error: Exception) -> bool:
    """collect() destroyed its subscription while the probe's wait was using it: the next spin
    builds the wait set without it (stopping would lose every later callback)."""
    if isinstance(error, InvalidHandle):
        return True
    raise error


class Graph:
    """Node processes plus an in-process probe node, on one isolated domain."""

    def __init__(self, domain_id: int, log_dir: Path):
        self.domain_id = domain_id
        self.log_dir = log_dir
        self.processes: list[NodeProcess] = []
        self.context = Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.node = rclpy.create_node('test_probe', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self._lock = threading.Lock()
        self._spinner = SpinThread(self.context, self.executor, self.node, timeout_s=0.05,
                                   on_error=_spin_on_after_invalid_handle, name='test_probe')

    def start(self, package: str, executable: str, **kwargs) -> NodeProcess:
        """Start `package executable` on this graph's domain (see launching.start_node)."""
        process = start_node(package, executable, self.domain_id, self.log_dir, **kwargs)
        self.processes.append(process)
        return process

    def check_alive(self) -> None:
        """Fail with the log tail of any started process that has exited."""
        for process in self.processes:
            if not process.alive():
                raise AssertionError(
                    f'{process.label} exited with {process.popen.returncode}:\n'
                    f'{process.log_tail()}')

    def wait_for_topic(self, topic: str, timeout_s: float = 15.0, publishers: int = 1) -> str:
        """Wait until `topic` has at least `publishers` publishers; returns its type name."""
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.check_alive()
            infos = self.node.get_publishers_info_by_topic(topic)
            if len(infos) >= publishers:
                return infos[0].topic_type
            time.sleep(0.1)
        raise WaitTimeout(f'no publisher on {topic} after {timeout_s} s; known topics: '
                          f'{sorted(n for n, _ in self.node.get_topic_names_and_types())}'
                          + self._logs())

    def wait_for_node(self, fully_qualified_name: str, timeout_s: float = 15.0) -> None:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            self.check_alive()
            names = {ns.rstrip('/') + '/' + n
                     for n, ns in self.node.get_node_names_and_namespaces()}
            if fully_qualified_name in names:
                return
            time.sleep(0.1)
        raise WaitTimeout(f'node {fully_qualified_name} did not appear in {timeout_s} s'
                          + self._logs())

    def collect(self, topic: str, msg_type, count: int = 1, timeout_s: float = 15.0,
                qos: QoSProfile = qos_profile_system_default, until=None) -> list:
        """Receive `count` messages on `topic` (or until until(msg) is true), or fail.

        Returns the messages received, in order.
        """
        received = []
        done = threading.Event()

        def on_message(msg) -> None:
            with self._lock:
                if done.is_set():
                    return
                received.append(msg)
                if (until is not None and until(msg)) or (until is None and len(received) >= count):
                    done.set()

        subscription = self.node.create_subscription(msg_type, topic, on_message, qos)
        try:
            deadline = time.monotonic() + timeout_s
            while not done.wait(0.1):
                self.check_alive()
                if time.monotonic() > deadline:
                    what = 'the awaited message' if until else f'{count} messages'
                    raise WaitTimeout(f'{topic}: got {len(received)} messages in {timeout_s} s, '
                                      f'wanted {what}' + self._logs())
        finally:
            self.node.destroy_subscription(subscription)
        return list(received)

    def set_parameters(self, node_name: str, values: dict, timeout_s: float = 15.0) -> None:
        """Set parameters of a running node through its set_parameters service, or fail."""
        client = self.node.create_client(SetParameters, f'{node_name}/set_parameters')
        try:
            if not client.wait_for_service(timeout_sec=timeout_s):
                raise WaitTimeout(f'{node_name}/set_parameters not up in {timeout_s} s'
                                  + self._logs())
            request = SetParameters.Request(parameters=[
                Parameter(name, value=value).to_parameter_msg() for name, value in values.items()])
            future = client.call_async(request)
            deadline = time.monotonic() + timeout_s
            while not future.done():
                self.check_alive()
                if time.monotonic() > deadline:
                    raise WaitTimeout(f'setting {values} on {node_name}: no answer in '
                                      f'{timeout_s} s' + self._logs())
                time.sleep(0.05)
            refused = [r.reason for r in future.result().results if not r.successful]
            assert not refused, f'{node_name} refused {values}: {refused}'
        finally:
            self.node.destroy_client(client)

    def publisher(self, topic: str, msg_type, qos: QoSProfile = qos_profile_system_default):
        return self.node.create_publisher(msg_type, topic, qos)

    def _logs(self) -> str:
        return ''.join(f'\n--- {p.label} (pid {p.pid}) log tail ---\n{p.log_tail(15)}'
                       for p in self.processes)

    def close(self) -> None:
        for process in reversed(self.processes):
            process.stop()
        self._spinner.close()


@pytest.fixture(scope='session')
def new_graph():
    """new_graph(domain_id, log_dir) -> a Graph on that domain (for a module's fixture: the
    caller closes it)."""
    return Graph


@pytest.fixture
def graph(tmp_path):
    """An isolated ROS graph for one test; every process it starts is stopped afterwards."""
    instance = Graph(next_domain_id(), tmp_path / 'logs')
    try:
        yield instance
    finally:
        instance.close()


def node_processes(domains: set[str]) -> list[tuple[int, str, str]]:
    """(pid, domain, command line) of each live (not zombie) roboroos node executable
    (<prefix>/lib/roboroos_*/...) whose ROS_DOMAIN_ID is one of domains."""
    found = []
    for proc in Path('/proc').iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            cmdline = (proc / 'cmdline').read_bytes().replace(b'\0', b' ').decode(errors='replace')
            state = (proc / 'stat').read_text().rsplit(')', 1)[1].split()[0]
            environ = (proc / 'environ').read_bytes().split(b'\0')
        except (FileNotFoundError, ProcessLookupError, PermissionError):
            continue
        domain = next((e[len(b'ROS_DOMAIN_ID='):].decode() for e in environ
                       if e.startswith(b'ROS_DOMAIN_ID=')), None)
        if '/lib/roboroos_' in cmdline and state != 'Z' and domain in domains:
            found.append((int(proc.name), domain, cmdline.strip()))
    return found


def _leftover_node_processes() -> list[str]:
    """Node processes still running on a domain this test session used (other sessions on the
    machine are not ours to judge)."""
    return [f'{pid} (domain {domain}): {cmdline}'
            for pid, domain, cmdline in node_processes(_used_domains)]


@pytest.fixture(scope='session')
def find_node_processes():
    """node_processes(domains), for tests that run a whole graph themselves."""
    return node_processes


@pytest.fixture(scope='session', autouse=True)
def no_node_left_behind():
    """After the graph tests, no roboroos node process may still run."""
    yield
    deadline = time.monotonic() + 5.0
    while _leftover_node_processes() and time.monotonic() < deadline:
        time.sleep(0.2)
    leftovers = _leftover_node_processes()
    assert not leftovers, 'node processes left running:\n' + '\n'.join(leftovers)


@pytest.fixture(scope='session')
def allocate_domain_id():
    """For tests that run a whole graph themselves (scripts/match.py): a fresh domain id."""
    return next_domain_id


class MatchProcess:
    """scripts/match.py as a child process on its own domain, in its own process group as at a
    terminal, for tests of whole matches; cleanup() leaves nothing of it behind."""

    def __init__(self, out: Path, domain_id: int, args: list[str], finder):
        self.out, self.domain_id, self._finder = out, domain_id, finder
        out.mkdir(parents=True, exist_ok=True)
        self.console = out / 'console.txt'   # a file, not a pipe: a full pipe would stall it
        argv = [sys.executable, str(REPO / 'scripts' / 'match.py'), '--out', str(out),
                '--domain-id', str(domain_id), *args]
        with self.console.open('w') as console:
            self.process = subprocess.Popen(argv, stdout=console, stderr=subprocess.STDOUT,
                                            cwd=REPO, start_new_session=True)

    def log(self) -> str:
        path = self.out / 'match.log'
        return path.read_text() if path.exists() else ''

    def wait_playing(self, timeout_s: float = 120.0) -> None:
        """Until the referee announces PLAY (the match log's progress line says so)."""
        deadline = time.monotonic() + timeout_s
        while ' PLAY ' not in self.log():
            assert self.process.poll() is None, self.console.read_text()[-3000:]
            assert time.monotonic() < deadline, 'the match never played:\n' + self.log()
            time.sleep(0.5)

    def signal(self, signum: int) -> None:
        os.killpg(self.process.pid, signum)

    def cleanup(self) -> tuple[list, list]:
        """Kill the match if it still runs, then any node process and hardware block of its
        domain; returns what there was to clean up: (node processes, blocks)."""
        if self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()
        deadline = time.monotonic() + 2.0   # a process SIGKILLed a moment ago may be dying
        while ((leftovers := self._finder({str(self.domain_id)}))
               and time.monotonic() < deadline):
            time.sleep(0.1)
        for pid, _, _ in leftovers:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(pid, signal.SIGKILL)   # each node leads its own session
        blocks = hardware_interface.run_blocks(f'm{self.domain_id}')
        for path in blocks:
            path.unlink(missing_ok=True)
        return leftovers, blocks


@pytest.fixture(scope='session')
def new_match(allocate_domain_id):
    """new_match(out, args) -> a MatchProcess on a fresh domain; the caller cleans it up."""
    def start(out: Path, args: list[str]) -> MatchProcess:
        return MatchProcess(out, allocate_domain_id(), args, node_processes)
    return start


@pytest.fixture
def start_match(new_match):
    """start_match(out, args) -> a MatchProcess on a fresh domain, cleaned up after the test."""
    started = []

    def start(out: Path, args: list[str]) -> MatchProcess:
        started.append(new_match(out, args))
        return started[-1]
    yield start
    for match in started:
        match.cleanup()
