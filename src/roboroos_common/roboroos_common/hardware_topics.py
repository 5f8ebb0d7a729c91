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

Reads take what has arrived themselves (rcl take, about 1 us when nothing has): the loop that
uses the hardware polls it, as a driver reads its device, so the node given to a side should be
one no executor spins (hardware_node()). Served by the node's executor instead, each message
waited behind the process's other callbacks, and in the simulator every callback took the GIL
from the physics thread: across hosts on this 2-core machine its loop fell from ~900 to 23-105
wake-ups a second, and the robots' newest encoder sample was 38-78 ms old (median) when
cognition used it, 17-20 ms polled (docs/architecture.md, "Robots on their own hosts"). An
encoder sample older than the newest one read is ignored (the odometry must not run backwards),
whichever way it came.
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


def hardware_node(owner: Node, name: str) -> Node:
    """A node in owner's context and namespace for a process's hardware sides, which no
    executor spins (the sides' reads take their messages; see the module docstring). No
    parameter services: nothing would answer them. Without the command line's arguments: its
    `-r __node:=` would give it owner's name. Destroy it when the hardware is closed."""
    import rclpy
    return rclpy.create_node(name, namespace=owner.get_namespace(), context=owner.context,
                             use_global_arguments=False, start_parameter_services=False)


def _take_all(subscription, msg_type, on_message) -> None:
    """Hand every message waiting on subscription to on_message, oldest first."""
    handle = subscription.handle
    with handle:
        while True:
            taken = handle.take_message(msg_type, False)
            if taken is None:
                return
            on_message(taken[0])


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
        node: a node no executor spins (hardware_node(); read_encoders() takes the messages).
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
        sample_time_ns, counter_id = to_ns(msg.header.stamp), int(msg.counter_id)
        # a restarted simulator's first sample is taken whatever its stamp (another clock)
        if (sample_time_ns > self._latest.sample_time_ns
                or counter_id != self._latest.counter_id):
            self._latest = EncoderSample(int(msg.left_counts), int(msg.right_counts),
                                         sample_time_ns, counter_id)

    def read_encoders(self) -> EncoderSample:
        """The newest encoder counts and their sample time (zeros, time 0 before any)."""
        _take_all(self._subscription, EncoderState, self._on_encoders)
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
        node: a node no executor spins (hardware_node(); read_pwm() takes the messages).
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
        _take_all(self._subscription, WheelCommand, self._on_command)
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
        msg.counter_id = int(sample.counter_id)
        self._publisher.publish(msg)

    def close(self) -> None:
        """Nothing to release (the node owns the publisher and subscription)."""
