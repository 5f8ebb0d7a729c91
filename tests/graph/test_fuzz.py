"""Hostile messages on every topic the team's nodes subscribe to, published into a playing match
(issue 19). hypothesis draws each message field by field from the message's own type (NaN, inf,
1e308 and the integer limits, odd strings, empty and overlong arrays, stamps far in the future
and past; derandomized, so every run sends the same messages), with the QoS the real subscribers
use. Afterwards: no node exited or was restarted, the robots still get packets, the nodes logged
what they refused, and the match still records and stops clean with its report.

Spoofing is not tried: a well-formed referee state or ground truth from another participant is
obeyed like the real one (DDS without SROS2 security has no way to tell them apart), so the
referee's stage values are drawn outside the valid ones.
"""
import contextlib
import importlib
import json
import math
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image, JointState

from roboroos_bringup.recording import read_recording
from roboroos_common import stamps, topics
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import Stage
from roboroos_maps import conversions as maps_conversions
from roboroos_maps.world import WorldTracker
from roboroos_msgs.msg import CommandList, RefereeState, RfPacket, VisionFrame
from roboroos_robot import conversions as robot_conversions
from roboroos_robot import packet_checks
from roboroos_sim import opponent_conversions
from roboroos_vision import conversions as vision_conversions
from roboroos_vision.parameters import VisionNodeConfig
from roboroos_vision.tracker import BadImage

pytestmark = pytest.mark.graph
EXAMPLES = 25
CAMERA = CameraModel()
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)
TARGETS = {   # topic: (type, QoS of its real subscribers)
    topics.CAMERA_IMAGE: (Image, QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE)),
    topics.GROUND_TRUTH: (VisionFrame, RELIABLE),
    topics.VISION_FRAME: (VisionFrame, RELIABLE),
    topics.MAPS_COMMANDS: (CommandList, RELIABLE),
    topics.REFEREE_STATE: (RefereeState, LATCHED),
    f'{topics.robot_namespace(2)}/{topics.RF_PACKET}': (RfPacket, RELIABLE),
    f'{topics.robot_namespace(3)}/{topics.JOINT_STATES}': (JointState, RELIABLE),
}
REFUSALS = ('rejected', 'ignored', 'ignoring', 'malformed', ' is not ', ' is outside ')
HOSTILE_FLOATS = [math.nan, math.inf, -math.inf, 1e308, -1e308, 3.4e38, -0.0, 0.0, 1e-300,
                  123456.0, -7.5]
INT_LIMITS = {'int8': (-128, 127), 'uint8': (0, 255), 'int16': (-2 ** 15, 2 ** 15 - 1),
              'uint16': (0, 2 ** 16 - 1), 'int32': (-2 ** 31, 2 ** 31 - 1),
              'uint32': (0, 2 ** 32 - 1), 'int64': (-2 ** 63, 2 ** 63 - 1),
              'uint64': (0, 2 ** 64 - 1), 'byte': (0, 255), 'char': (0, 255)}


def _integers(low: int, high: int):
    return st.one_of(st.sampled_from([low, high, 0, 1, low + 1, high - 1]),
                     st.integers(low, high))


def value_strategy(type_name: str):
    """Hostile values of one field type as rosidl names it ('double', 'sequence<...>', ...)."""
    if type_name.startswith('sequence<'):
        inner = type_name[len('sequence<'):-1].split(',')[0]
        if inner in ('uint8', 'byte', 'char'):
            return st.one_of(st.binary(max_size=64), st.just(b'\x80' * 244776))
        return st.lists(value_strategy(inner), max_size=14)
    if type_name.endswith(']'):
        inner, size = type_name[:-1].split('[')
        return st.lists(value_strategy(inner), min_size=int(size), max_size=int(size))
    if type_name in ('double', 'float'):
        return st.one_of(st.sampled_from(HOSTILE_FLOATS),
                         st.floats(allow_nan=True, allow_infinity=True,
                                   width=64 if type_name == 'double' else 32))
    if type_name in INT_LIMITS:
        return _integers(*INT_LIMITS[type_name])
    if type_name == 'boolean':
        return st.booleans()
    if type_name.startswith('string'):
        return st.one_of(st.text(max_size=40), st.just('x' * 5000))
    package, name = type_name.split('/')
    return message_strategy(getattr(importlib.import_module(f'{package}.msg'), name))


def message_strategy(msg_class):
    """Messages of msg_class with every field hostile (a value its type refuses is skipped)."""
    fields = msg_class.get_fields_and_field_types()

    @st.composite
    def build(draw):
        msg = msg_class()
        for name, type_name in fields.items():
            value = draw(value_strategy(type_name))
            with contextlib.suppress(AssertionError, TypeError, ValueError, OverflowError):
                setattr(msg, name, value)
        return msg
    return build()


def referee_strategy():
    """Referee states with a stage that is no Stage (see the module doc)."""
    invalid = sorted(set(range(256)) - {int(stage) for stage in Stage})
    return st.builds(lambda msg, stage: (setattr(msg, 'stage', stage), msg)[1],
                     message_strategy(RefereeState), st.sampled_from(invalid))


def _refused_image(msg) -> bool:
    try:
        vision_conversions.image_to_array(msg, CAMERA.width_px, CAMERA.height_px)
    except BadImage:
        return True
    return stamps.to_s(msg.header.stamp) - time.time() > VisionNodeConfig().max_future_stamp_s


def _refused_ground_truth(msg) -> bool:
    try:
        opponent_conversions.world_from_frame(msg)
    except opponent_conversions.BadGroundTruthError:
        return True
    return False


def _refused_vision_frame(msg) -> bool:
    try:
        frame = maps_conversions.frame_from_msg(msg)
    except (TypeError, ValueError):
        return True
    result = WorldTracker().update(frame, time.time())
    return result.world is None or bool(result.problems)


def _refused_packet(msg) -> bool:
    try:
        packet = robot_conversions.packet_from_msg(msg)
    except (TypeError, ValueError):
        return True
    return bool(packet_checks.packet_problems(packet, packet_checks.CheckConfig()))


def _refused_joint_state(msg) -> bool:
    try:
        vision_conversions.odometry_from_joint_state(msg)
    except ValueError:
        return True
    return False


# What each topic's subscribers refuse, by the checks they run (the same functions): counted as
# the fuzz publishes, so the table says how much of the hostile input was refused, not only
# that nothing crashed.
REFUSED = {
    topics.CAMERA_IMAGE: _refused_image,
    topics.GROUND_TRUTH: _refused_ground_truth,
    topics.VISION_FRAME: _refused_vision_frame,
    topics.MAPS_COMMANDS: lambda msg: bool(maps_conversions.command_list_from_msg(msg, 0.0)[1]),
    topics.REFEREE_STATE: lambda msg: maps_conversions.referee_from_msg(msg)[0] is None,
    f'{topics.robot_namespace(2)}/{topics.RF_PACKET}': _refused_packet,
    f'{topics.robot_namespace(3)}/{topics.JOINT_STATES}': _refused_joint_state,
}


# The robots still get packets after the fuzz: a robot the fuzz cut off would get none. The
# link sends 25 Hz with its seeded losses; a CI run on a loaded machine counted 34 in 3 s in
# the probe's own process (11 Hz), so the bound is a flow, not the nominal rate.
PACKET_WINDOW_S = 5.0
MIN_PACKET_RATE_HZ = 5.0


class Fuzzer:
    """The probe node of a Graph on the match's domain with one publisher per target topic, and
    a counter of robot 1's packets."""

    def __init__(self, graph):
        self.graph = graph
        self.publishers = {topic: graph.publisher(topic, msg_type, qos)
                           for topic, (msg_type, qos) in TARGETS.items()}
        self.sent = dict.fromkeys(TARGETS, 0)
        self.refused = dict.fromkeys(TARGETS, 0)
        self.packets = 0
        graph.node.create_subscription(RfPacket, f'{topics.robot_namespace(1)}/{topics.RF_PACKET}',
                                       self._on_packet, RELIABLE)

    def _on_packet(self, _msg) -> None:
        self.packets += 1

    def publish(self, topic: str, msg) -> None:
        self.publishers[topic].publish(msg)
        self.sent[topic] += 1
        self.refused[topic] += REFUSED[topic](msg)
        time.sleep(0.01)


def log_text(out: Path, name: str = 'match.log') -> str:
    path = out / name
    return path.read_text(errors='replace') if path.exists() else ''


@pytest.fixture(scope='module')
def playing_match(tmp_path_factory, new_match, new_graph):
    """A match in PLAY and a Fuzzer on its domain; stopped with SIGINT after the module."""
    root = tmp_path_factory.mktemp('fuzz')
    match = new_match(root / 'match',
                      ['--halves', '1', '--half-length-s', '600', '--opponents', 'wander',
                       '--seed', '6', '--wall-limit-s', '900'])
    fuzzer = None
    try:
        match.wait_playing()
        fuzzer = Fuzzer(new_graph(match.domain_id, root / 'fuzzer_logs'))
        time.sleep(2.0)                 # discovery: every subscriber matched
        yield match.process, match.out, fuzzer
    finally:
        if fuzzer is not None:
            fuzzer.graph.close()
        if match.process.poll() is None:
            match.signal(signal.SIGINT)
            with contextlib.suppress(subprocess.TimeoutExpired):
                match.process.wait(timeout=60)
        match.cleanup()


FUZZ_SETTINGS = settings(max_examples=EXAMPLES, derandomize=True, deadline=None,
                         suppress_health_check=[HealthCheck.function_scoped_fixture,
                                                HealthCheck.too_slow,
                                                HealthCheck.data_too_large,
                                                HealthCheck.large_base_example])


@pytest.mark.parametrize('topic', [t for t in TARGETS if t != topics.REFEREE_STATE])
def test_hostile_messages_on_each_topic(playing_match, topic):
    _, _, fuzzer = playing_match

    @FUZZ_SETTINGS
    @given(message_strategy(TARGETS[topic][0]))
    def send(msg):
        fuzzer.publish(topic, msg)
    send()
    assert fuzzer.sent[topic] >= EXAMPLES


def test_hostile_referee_states(playing_match):
    _, _, fuzzer = playing_match

    @FUZZ_SETTINGS
    @given(referee_strategy())
    def send(msg):
        fuzzer.publish(topics.REFEREE_STATE, msg)
    send()
    assert fuzzer.sent[topics.REFEREE_STATE] >= EXAMPLES


def test_after_the_fuzz_every_node_is_up_and_the_robots_still_get_packets(playing_match):
    process, out, fuzzer = playing_match
    table = ['| topic | hostile messages | refused by the subscribers\' checks |', '|---|---|---|']
    table += [f'| `{topic}` | {fuzzer.sent[topic]} | {fuzzer.refused[topic]} |'
              for topic in TARGETS]
    print('\n' + '\n'.join(table))
    time.sleep(1.0)
    before = fuzzer.packets
    time.sleep(PACKET_WINDOW_S)
    rate_hz = (fuzzer.packets - before) / PACKET_WINDOW_S
    assert rate_hz >= MIN_PACKET_RATE_HZ, \
        f'robot 1 gets {rate_hz:.1f} packets/s after the fuzz (25 Hz sent, lossy)'
    table = json.loads((out / 'processes.json').read_text())
    restarted = {key: entry['restarts'] for key, entry in table.items() if entry['restarts']}
    assert not restarted, f'nodes restarted during the fuzz: {restarted}'
    assert all(entry['alive'] for entry in table.values()), table
    assert process.poll() is None, 'the match ended during the fuzz'
    logs = out / 'logs'
    refused = {name: sum(1 for line in log_text(logs, f'{name}.log').splitlines()
                         if '[WARN]' in line and any(word in line for word in REFUSALS))
               for name in ('vision', 'maps', 'rf', 'robot_2_robot', 'referee')}
    assert all(refused.values()), f'a node logged no refusal: {refused}'


def test_the_match_stops_clean_with_its_report_after_the_fuzz(playing_match):
    process, out, _ = playing_match
    os.killpg(process.pid, signal.SIGINT)
    code = process.wait(timeout=60)
    text = (out / 'console.txt').read_text()
    assert code == 130, text[-3000:]
    assert 'Traceback' not in text, text[-3000:]
    recording = read_recording(out / 'match.mcap')
    assert len(recording[topics.REFEREE_STATE]) > 20
    assert 'stopped by SIGINT' in (out / 'summary.md').read_text()
