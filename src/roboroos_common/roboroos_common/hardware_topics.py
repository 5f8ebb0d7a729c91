"""The robot hardware interface over ROS topics, for robot nodes on another host than the simulator.

Same method names and data as the shared-memory SharedHardwareBlock (hardware_interface.py), so a
robot node can take either: the robot side calls read_encoders() / write_pwm(), the simulator
side write_encoders() / read_pwm().

    <ns>/hw/wheel_cmd  roboroos_msgs/WheelCommand  robot -> sim, header.stamp = write time
    <ns>/hw/encoders   roboroos_msgs/EncoderState  sim -> robot, header.stamp = sample time

<ns> is the robot's namespace (topics.robot_namespace: /robot_<id>, /opponent_<id>). QoS is
best effort, depth 1 (sensor style): only the newest value matters and a lost one is replaced by
the next. Both writers are rate-limited (a 1 kHz servo loop would otherwise cost ~35 % of a core
in DDS traffic): a write less than one interval after the last one sent is dropped, so with a
writer calling every millisecond the newest value goes out at least once per interval. A stop
(both duties 0) after a non-zero command is sent at once. Before anything arrives, reads return
zeros with time 0 ("never"), like a fresh shared block.
"""
import threading
import time

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from roboroos_common import hardware_interface, robot_hardware, topics
from roboroos_common.stamps import time_msg, to_ns
from roboroos_msgs.msg import EncoderState, WheelCommand

EncoderSample = hardware_interface.EncoderSample
PwmCommand = hardware_interface.PwmCommand
_clamp_pwm = hardware_interface._clamp_pwm

HARDWARE_QOS = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1,
                          reliability=ReliabilityPolicy.BEST_EFFORT,
                          durability=DurabilityPolicy.VOLATILE)


def _topic(namespace: str, name: str) -> str:
    return namespace.rstrip('/') + '/' + name


class _RateLimiter:
    """Lets a send through at most once per interval; remembers the newest one held back."""

    def __init__(self, rate_hz: float):
        if not rate_hz > 0.0:
            raise ValueError(f'rate {rate_hz} Hz must be > 0')
        self._interval_ns = int(1e9 / rate_hz)
        self._last_ns = -self._interval_ns
        self._lock = threading.Lock()

    def due(self) -> bool:
        now_ns = time.monotonic_ns()
        with self._lock:
            if now_ns - self._last_ns >= self._interval_ns:
                self._last_ns = now_ns
                return True
            return False


class TopicRobotSide:
    """What a robot node uses when its hardware is served over topics.

    Args:
        node: the robot's node (subscriptions are served by its executor).
        namespace: the robot's namespace, e.g. '/robot_2'.
        max_rate_hz: most WheelCommand messages per second.
    """

    def __init__(self, node: Node, namespace: str, max_rate_hz: float = 100.0):
        self._limiter = _RateLimiter(max_rate_hz)
        self._latest = EncoderSample(0, 0, 0)
        self._last_sent_stop = True
        self._publisher = node.create_publisher(
            WheelCommand, _topic(namespace, topics.HW_WHEEL_CMD), HARDWARE_QOS)
        self._subscription = node.create_subscription(
            EncoderState, _topic(namespace, topics.HW_ENCODERS), self._on_encoders, HARDWARE_QOS)

    def _on_encoders(self, msg: EncoderState) -> None:
        self._latest = EncoderSample(int(msg.left_counts), int(msg.right_counts),
                                     to_ns(msg.header.stamp))

    def read_encoders(self) -> EncoderSample:
        """The newest encoder counts and their sample time (zeros, time 0 before any)."""
        return self._latest

    def write_pwm(self, left_pwm: float, right_pwm: float, write_time_ns: int) -> None:
        """Set the PWM duties (clamped to -1..1, NaN -> 0); sent at most at max_rate_hz."""
        left, right = _clamp_pwm(left_pwm), _clamp_pwm(right_pwm)
        stop = left == 0.0 and right == 0.0
        if not self._limiter.due() and not (stop and not self._last_sent_stop):
            return
        self._last_sent_stop = stop
        msg = WheelCommand()
        msg.header.stamp = time_msg(write_time_ns)
        msg.left_pwm, msg.right_pwm = left, right
        self._publisher.publish(msg)

    def close(self) -> None:
        """Nothing to release (the node owns the publisher and subscription)."""


class TopicSimSide:
    """What the simulator uses to serve one robot's hardware over topics.

    Args:
        node: the simulator's node.
        namespace: the robot's namespace, e.g. '/opponent_3'.
        rate_hz: most EncoderState messages per second.
    """

    def __init__(self, node: Node, namespace: str, rate_hz: float = 100.0):
        self._limiter = _RateLimiter(rate_hz)
        self._latest = PwmCommand(0.0, 0.0, 0)
        self.last_receive_ns = 0   # time.monotonic_ns() of the newest command (0: none yet)
        self._publisher = node.create_publisher(
            EncoderState, _topic(namespace, topics.HW_ENCODERS), HARDWARE_QOS)
        self._subscription = node.create_subscription(
            WheelCommand, _topic(namespace, topics.HW_WHEEL_CMD), self._on_command, HARDWARE_QOS)

    def _on_command(self, msg: WheelCommand) -> None:
        self.last_receive_ns = time.monotonic_ns()
        self._latest = PwmCommand(_clamp_pwm(msg.left_pwm),
                                  _clamp_pwm(msg.right_pwm),
                                  to_ns(msg.header.stamp))

    def read_pwm(self) -> PwmCommand:
        """The newest PWM command and its write time (zeros, time 0 before any)."""
        return self._latest

    def write_encoders(self, sample: EncoderSample) -> None:
        """Publish the counts with their sample time, at most at rate_hz (others are dropped)."""
        if not self._limiter.due():
            return
        msg = EncoderState()
        msg.header.stamp = time_msg(sample.sample_time_ns)
        msg.left_counts = int(sample.left_counts)
        msg.right_counts = int(sample.right_counts)
        msg.counts_per_rev = robot_hardware.COUNTS_PER_WHEEL_REV
        self._publisher.publish(msg)

    def close(self) -> None:
        """Nothing to release (the node owns the publisher and subscription)."""
