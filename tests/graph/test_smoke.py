"""Foundation smoke tests: a real node process, DDS between processes, the ros2 CLI subset."""
import os
import signal
import subprocess
import threading
import time
from pathlib import Path

import pytest

from roboroos_common.launching import ros_environment
from roboroos_msgs.msg import RefereeState

pytestmark = pytest.mark.graph
REPO = Path(__file__).resolve().parents[2]
ROS2 = str(REPO / 'scripts' / 'ros2')


def test_messages_from_a_node_process_arrive_over_dds(graph):
    process = graph.start('roboroos_sim', 'referee_node', params={'half_length_s': 42.0})
    messages = graph.collect('/referee/state', RefereeState, count=3, timeout_s=20.0)
    assert len(messages) == 3
    assert all(m.half in (0, 1) for m in messages)
    assert messages[0].time_left.sec <= 42
    stamps = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in messages]
    assert stamps == sorted(stamps) and abs(stamps[-1] - time.time()) < 5.0
    assert process.alive()


def cli(graph, *args, timeout_s=20.0):
    env = ros_environment(graph.domain_id)
    return subprocess.run([ROS2, *args], env=env, capture_output=True, text=True,
                          timeout=timeout_s)


def test_ros2_run_then_introspect_with_the_cli(graph, tmp_path):
    env = ros_environment(graph.domain_id)
    log = open(tmp_path / 'run.log', 'wb')
    node = subprocess.Popen([ROS2, 'run', 'roboroos_sim', 'referee_node', '--ros-args',
                             '-r', '__node:=ref', '-p', 'half_length_s:=77.0'],
                            env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)
    try:
        graph.wait_for_topic('/referee/state', timeout_s=20.0)

        echo = cli(graph, 'topic', 'echo', '/referee/state', '--once')
        assert echo.returncode == 0, echo.stderr
        assert echo.stdout.startswith('header:\n  stamp:\n')
        assert '\nscore_ours: 0\n' in echo.stdout and echo.stdout.endswith('---\n')

        listing = cli(graph, 'topic', 'list', '-t')
        assert '/referee/state [roboroos_msgs/msg/RefereeState]' in listing.stdout.splitlines()

        info = cli(graph, 'topic', 'info', '/referee/state')
        assert 'Type: roboroos_msgs/msg/RefereeState\nPublisher count: 1\n' in info.stdout

        nodes = cli(graph, 'node', 'list')
        assert '/ref' in nodes.stdout.splitlines()

        param = cli(graph, 'param', 'get', '/ref', 'half_length_s')
        assert param.stdout.strip() == 'Double value is: 77.0', param.stderr

        # hz prints a rate once it has a few messages; its start-up and discovery alone took
        # over 6 s alongside a match, so wait for its second report (30 s at most)
        hz = subprocess.Popen([ROS2, 'topic', 'hz', '/referee/state'], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        lines: list[str] = []
        reader = threading.Thread(target=lambda: lines.extend(hz.stdout), daemon=True)
        reader.start()
        deadline = time.monotonic() + 30.0
        while (sum(line.startswith('average rate:') for line in list(lines)) < 2
               and time.monotonic() < deadline and hz.poll() is None):
            time.sleep(0.2)
        hz.send_signal(signal.SIGINT)
        hz.wait(timeout=10)
        reader.join(timeout=5)
        hz.stdout.close()
        rates = [float(line.split(':')[1]) for line in lines if line.startswith('average rate:')]
        assert rates and 5.0 < rates[-1] < 50.0, ''.join(lines)
    finally:
        os.killpg(node.pid, signal.SIGINT)
        try:
            node.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(node.pid, signal.SIGKILL)
            node.wait()
        log.close()
    assert node.returncode == 0, (tmp_path / 'run.log').read_text()


def test_unknown_executable_is_a_clear_error(graph):
    result = cli(graph, 'run', 'roboroos_sim', 'no_such_node')
    assert result.returncode == 1
    assert "No executable 'no_such_node'" in result.stderr
