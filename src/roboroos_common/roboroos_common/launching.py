"""Start ROS node executables as real processes and always stop them (no ROS imported here).

Used by the test harness, scripts/match.py and `scripts/ros2 run`. Executables are found the way
the real `ros2 run` finds them: <prefix>/lib/<pkg>/<exe> for the first prefix on
AMENT_PREFIX_PATH whose ament index lists <pkg>. Each process gets its own session (process group)
so stopping it also stops anything it spawned.
"""
import os
import signal
import subprocess
import sys
import time
from pathlib import Path


class ExecutableNotFound(LookupError):
    """No <prefix>/lib/<pkg>/<exe> on AMENT_PREFIX_PATH."""


def ament_prefixes() -> list[Path]:
    """AMENT_PREFIX_PATH as paths (the venv itself when unset, as the venv's .pth file sets it)."""
    value = os.environ.get('AMENT_PREFIX_PATH') or sys.prefix
    return [Path(p) for p in value.split(os.pathsep) if p]


def find_executable(package: str, executable: str) -> Path:
    """Path of <prefix>/lib/<package>/<executable> for the first prefix that has <package>.

    Raises:
        ExecutableNotFound: the package is not in the ament index, or has no such executable.
    """
    for prefix in ament_prefixes():
        marker = prefix / 'share' / 'ament_index' / 'resource_index' / 'packages' / package
        if marker.is_file():
            path = prefix / 'lib' / package / executable
            if path.is_file() and os.access(path, os.X_OK):
                return path
            available = sorted(p.name for p in (prefix / 'lib' / package).glob('*'))
            raise ExecutableNotFound(
                f'No executable {executable!r} in package {package!r} '
                f'(found: {", ".join(available) or "none"})')
    raise ExecutableNotFound(f'Package {package!r} not found on AMENT_PREFIX_PATH')


def ros_args(name: str | None = None, namespace: str | None = None,
             params: dict | None = None, remaps: dict | None = None,
             params_file: str | None = None, log_level: str | None = None) -> list[str]:
    """The --ros-args part of a node command line."""
    args = ['--ros-args']
    if name:
        args += ['-r', f'__node:={name}']
    if namespace:
        args += ['-r', f'__ns:={namespace}']
    for source, target in (remaps or {}).items():
        args += ['-r', f'{source}:={target}']
    if params_file:
        args += ['--params-file', params_file]
    for key, value in (params or {}).items():
        args += ['-p', f'{key}:={_param_literal(value)}']
    if log_level:
        args += ['--log-level', log_level]
    return args if len(args) > 1 else []


def _param_literal(value) -> str:
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, str):
        return value if value else "''"
    if isinstance(value, (list, tuple)):
        return '[' + ','.join(_param_literal(v) for v in value) + ']'
    return repr(value)


def ros_environment(domain_id: int, base: dict | None = None) -> dict:
    """Environment for a node process: localhost-only discovery on the given domain."""
    env = dict(os.environ if base is None else base)
    env['ROS_DOMAIN_ID'] = str(domain_id)
    env['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    env.setdefault('RMW_IMPLEMENTATION', 'rmw_fastrtps_cpp')
    env['PYTHONUNBUFFERED'] = '1'
    return env


class NodeProcess:
    """One running node executable, its output going to a log file.

    restart: 0 for a first start, which begins a new log; n > 0 for the n-th restart of the same
    node, whose output is appended after a line saying so, so that the log still holds the
    traceback of the crash that caused the restart.
    """

    def __init__(self, argv: list[str], env: dict, log_path: Path, label: str, restart: int = 0):
        self.argv = argv
        self.label = label
        self.log_path = log_path
        self._log = open(log_path, 'ab' if restart else 'wb')
        if restart:
            self._log.write(f'\n===== {label}: restart #{restart} at '
                            f'{time.strftime("%Y-%m-%d %H:%M:%S")} =====\n'.encode())
            self._log.flush()
        self.started_at = time.monotonic()
        self.popen = subprocess.Popen(argv, env=env, stdout=self._log, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, start_new_session=True)
        self.killed_hard = False

    @property
    def pid(self) -> int:
        return self.popen.pid

    def alive(self) -> bool:
        return self.popen.poll() is None

    def stop(self, timeout_s: float = 5.0) -> int:
        """SIGINT the process group, then SIGTERM, then SIGKILL; returns the exit code."""
        return stop_processes([self], timeout_s)[0]

    def kill(self) -> None:
        """SIGKILL the process group at once (a hung node: it would not answer SIGINT)."""
        self._signal_group(signal.SIGKILL)

    def _signal_group(self, sig: signal.Signals) -> None:
        self.killed_hard = self.killed_hard or sig == signal.SIGKILL
        try:
            os.killpg(self.popen.pid, sig)
        except ProcessLookupError:
            pass

    def _reap_group(self) -> None:
        """Kill anything the node left behind in its process group."""
        try:
            os.killpg(self.popen.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass

    def log_tail(self, lines: int = 30) -> str:
        self._log.flush()
        try:
            text = self.log_path.read_text(errors='replace')
        except FileNotFoundError:
            return ''
        return '\n'.join(text.splitlines()[-lines:])


def stop_processes(processes: list[NodeProcess], timeout_s: float = 5.0) -> list[int | None]:
    """Stop every process at once: SIGINT to each process group, SIGTERM to those still running
    timeout_s later, SIGKILL 2 s after that; then SIGKILL whatever is left in each group.

    All at once, so a dozen nodes take as long to stop as the slowest one, not the sum of them.

    Returns:
        The exit codes, in the order of processes (None for one that outlived even SIGKILL's 2 s).
    """
    for sig, wait_s in ((signal.SIGINT, timeout_s), (signal.SIGTERM, 2.0), (signal.SIGKILL, 2.0)):
        running = [p for p in processes if p.alive()]
        if not running:
            break
        for process in running:
            process._signal_group(sig)
        deadline = time.monotonic() + wait_s
        for process in running:
            try:
                process.popen.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                continue
    for process in processes:
        process._reap_group()
        process._log.close()
    return [process.popen.returncode for process in processes]


def start_node(package: str, executable: str, domain_id: int, log_dir: Path,
               name: str | None = None, namespace: str | None = None,
               params: dict | None = None, remaps: dict | None = None,
               params_file: str | None = None, extra_env: dict | None = None,
               restart: int = 0) -> NodeProcess:
    """Start <package> <executable> with the given ROS arguments on domain_id.

    Its output goes to <log_dir>/<namespace>_<name>.log, appended to on a restart (NodeProcess).
    """
    argv = [str(find_executable(package, executable))] + ros_args(
        name, namespace, params, remaps, params_file)
    env = ros_environment(domain_id)
    env.update(extra_env or {})
    label = (namespace or '').strip('/').replace('/', '_') + '_' + (name or executable)
    log_dir.mkdir(parents=True, exist_ok=True)
    log_path = log_dir / f'{label.strip("_")}.log'
    return NodeProcess(argv, env, log_path, label.strip('_'), restart)
