"""The README's walk-through works as written: its `scripts/ros2 run ... referee_node` line, then
its `scripts/ros2 param get /referee half_length_s`, answer with the value the run line set."""
import os
import re
import shlex
import signal
import subprocess
from pathlib import Path

import pytest

from roboroos_common.launching import ros_environment

pytestmark = pytest.mark.graph
REPO = Path(__file__).resolve().parents[2]


def readme_line(pattern: str) -> list[str]:
    """The README command line that starts with pattern, split as the shell would."""
    for line in (REPO / 'README.md').read_text().splitlines():
        if line.startswith(pattern):
            return shlex.split(line)
    raise AssertionError(f'no line starting {pattern!r} in README.md')


def test_run_the_referee_then_get_its_parameter_as_the_readme_says(graph, tmp_path):
    run = readme_line('scripts/ros2 run roboroos_sim referee_node')
    half_length_s = float(re.search(r'half_length_s:=([\d.]+)', ' '.join(run)).group(1))
    param_get = readme_line('scripts/ros2 param get /referee ')
    env = ros_environment(graph.domain_id)
    with open(tmp_path / 'referee.log', 'wb') as log:
        node = subprocess.Popen(run, cwd=REPO, env=env, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)
    try:
        graph.wait_for_topic('/referee/state', timeout_s=20.0)
        result = subprocess.run(param_get, cwd=REPO, env=env, capture_output=True, text=True,
                                timeout=30)
        assert result.stdout.strip() == f'Double value is: {half_length_s}', (
            result.stdout + result.stderr)
    finally:
        os.killpg(node.pid, signal.SIGINT)
        try:
            node.wait(timeout=10)
        except subprocess.TimeoutExpired:
            os.killpg(node.pid, signal.SIGKILL)
            node.wait()
