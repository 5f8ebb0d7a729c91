"""The YAML layout of `ros2 topic echo` and the CLI's argument syntax (no graph needed)."""
import math

from geometry_msgs.msg import Pose2D
from sensor_msgs.msg import Image

from roboroos_common.ros2cli import build_parser, message_to_yaml
from roboroos_msgs.msg import RfPacket, RobotObservation


def test_nested_messages_and_sequences_follow_the_real_layout():
    packet = RfPacket(sequence=7)
    packet.header.frame_id = 'field'
    packet.robots = [RobotObservation(id=1, x=0.5, heading=-math.pi / 2, valid=True)]
    text = message_to_yaml(packet)
    assert text.startswith('header:\n  stamp:\n    sec: 0\n    nanosec: 0\n  frame_id: field\n')
    assert 'sequence: 7\n' in text
    assert 'robots:\n- team: 0\n  id: 1\n  x: 0.5\n' in text
    assert '  valid: true\n' in text
    assert 'commands: []\n' in text


def test_long_arrays_are_truncated_like_the_real_cli():
    image = Image(height=2, width=100, encoding='rgb8', step=300)
    image.data = bytes(600)
    text = message_to_yaml(image, truncate_length=5)
    assert text.count('\n- 0') == 5
    assert "- '...'\n" in text
    full = message_to_yaml(image, truncate_length=None)
    assert full.count('\n- 0') == 600


def test_special_floats_and_empty_strings():
    text = message_to_yaml(Pose2D(x=math.nan, y=math.inf, theta=-math.inf))
    assert text == 'x: .nan\ny: .inf\ntheta: -.inf\n'
    assert "frame_id: ''" in message_to_yaml(Image())


def test_cli_syntax():
    parser = build_parser()
    run = parser.parse_args(['run', 'roboroos_sim', 'sim_node', '--ros-args', '-p', 'seed:=3'])
    assert (run.package, run.executable, run.argv) == (
        'roboroos_sim', 'sim_node', ['--ros-args', '-p', 'seed:=3'])
    echo = parser.parse_args(['topic', 'echo', '/vision/frame', '--once'])
    assert echo.once and echo.topic == '/vision/frame' and echo.message_type is None
    assert parser.parse_args(['topic', 'list', '-t']).show_types
    get = parser.parse_args(['param', 'get', '/robot_1/robot', 'robot_id'])
    assert (get.node_name, get.parameter_name) == ('/robot_1/robot', 'robot_id')
