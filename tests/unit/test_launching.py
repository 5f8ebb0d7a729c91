"""Finding executables the way `ros2 run` does, and building --ros-args command lines."""
import os
import sys
import time
from pathlib import Path

import pytest

from roboroos_common import launching


def make_prefix(root: Path, package: str, executables: list[str]) -> Path:
    (root / 'share' / 'ament_index' / 'resource_index' / 'packages').mkdir(parents=True)
    (root / 'share' / 'ament_index' / 'resource_index' / 'packages' / package).write_text('')
    (root / 'lib' / package).mkdir(parents=True)
    for name in executables:
        path = root / 'lib' / package / name
        path.write_text('#!/bin/sh\n')
        path.chmod(0o755)
    return root


def test_first_prefix_with_the_package_wins(tmp_path, monkeypatch):
    first = make_prefix(tmp_path / 'a', 'pkg_a', ['one'])
    second = make_prefix(tmp_path / 'b', 'pkg_b', ['two'])
    monkeypatch.setenv('AMENT_PREFIX_PATH', f'{first}{os.pathsep}{second}')
    assert launching.find_executable('pkg_b', 'two') == second / 'lib' / 'pkg_b' / 'two'


def test_missing_executable_lists_what_the_package_has(tmp_path, monkeypatch):
    prefix = make_prefix(tmp_path, 'pkg_a', ['one', 'three'])
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    with pytest.raises(launching.ExecutableNotFound, match='one, three'):
        launching.find_executable('pkg_a', 'two')
    with pytest.raises(launching.ExecutableNotFound, match='not found'):
        launching.find_executable('pkg_missing', 'one')


def test_installed_packages_are_in_the_venv_layout(monkeypatch):
    monkeypatch.delenv('AMENT_PREFIX_PATH', raising=False)
    path = launching.find_executable('roboroos_maps', 'rf_node')
    assert path == Path(sys.prefix) / 'lib' / 'roboroos_maps' / 'rf_node'


def test_ros_args_command_line():
    args = launching.ros_args(name='sim', namespace='/robot_1',
                              params={'rate_hz': 25.0, 'enabled': True, 'team': 'ours',
                                      'ids': [1, 2], 'empty': ''},
                              remaps={'image': '/camera/image_raw'})
    assert args == ['--ros-args', '-r', '__node:=sim', '-r', '__ns:=/robot_1',
                    '-r', 'image:=/camera/image_raw', '-p', 'rate_hz:=25.0',
                    '-p', 'enabled:=true', '-p', 'team:=ours', '-p', 'ids:=[1,2]',
                    '-p', "empty:=''"]
    assert launching.ros_args() == []


def test_ros_environment_is_localhost_only():
    env = launching.ros_environment(42, base={'PATH': '/bin'})
    assert env['ROS_DOMAIN_ID'] == '42'
    assert env['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert env['PATH'] == '/bin'


def test_stop_ends_the_whole_process_group(tmp_path):
    # a shell that ignores SIGINT and has a child: both must be gone after stop()
    script = 'trap "" INT; sleep 60 & echo $! > child.pid; wait'
    process = launching.NodeProcess(['/bin/sh', '-c', f'cd {tmp_path} && {script}'],
                                    dict(os.environ), tmp_path / 'log.txt', 'sh')
    for _ in range(100):
        if (tmp_path / 'child.pid').exists() and (tmp_path / 'child.pid').read_text():
            break
        time.sleep(0.05)
    child = int((tmp_path / 'child.pid').read_text())
    process.stop(timeout_s=0.5)
    assert not process.alive()
    assert not running(child)


def running(pid: int) -> bool:
    """True while pid exists and is not a zombie waiting for its new parent to reap it."""
    try:
        state = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()[0]
    except FileNotFoundError:
        return False
    return state != 'Z'


def test_a_restart_appends_to_the_log_after_a_separator(tmp_path):
    log = tmp_path / 'node.log'
    crash = ['/bin/sh', '-c', 'echo "Traceback: the first crash" >&2; exit 1']
    first = launching.NodeProcess(crash, dict(os.environ), log, 'node')
    assert first.popen.wait(5) == 1
    first.stop()
    second = launching.NodeProcess(['/bin/sh', '-c', 'echo second run'], dict(os.environ), log,
                                   'node', restart=1)
    second.popen.wait(5)
    second.stop()
    lines = log.read_text().splitlines()
    assert lines[0] == 'Traceback: the first crash'
    separator = lines.index(next(line for line in lines if 'restart #1' in line))
    assert separator > 0 and 'node' in lines[separator]
    assert time.strftime('%Y-%m-%d') in lines[separator]
    assert lines[separator + 1:] == ['second run']


def test_a_first_start_begins_a_new_log(tmp_path):
    log = tmp_path / 'node.log'
    log.write_text('an earlier run\n')
    process = launching.NodeProcess(['/bin/sh', '-c', 'echo this run'], dict(os.environ), log,
                                    'node')
    process.popen.wait(5)
    process.stop()
    assert log.read_text() == 'this run\n'


def test_stop_processes_stops_them_all_at_once(tmp_path):
    # three shells that ignore SIGINT: one after the other they would take 3 x 0.5 s of grace
    processes = [launching.NodeProcess(['/bin/sh', '-c', 'trap "" INT; sleep 60 & wait'],
                                       dict(os.environ), tmp_path / f'{i}.log', f'sh{i}')
                 for i in range(3)]
    time.sleep(0.2)
    started = time.monotonic()
    codes = launching.stop_processes(processes, timeout_s=0.5)
    assert time.monotonic() - started < 1.2
    assert all(not p.alive() for p in processes)
    assert codes == [p.popen.returncode for p in processes]
    assert all(code is not None for code in codes)
