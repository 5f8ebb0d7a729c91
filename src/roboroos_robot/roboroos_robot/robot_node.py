"""robot_node: one of our robots' on-board software, one process per robot (paper section 3).

A shell around onboard.Onboard (robot_core.RobotCore: the packet pipeline, the frame age, the
kick timeout, the link watchdog and cognition; schema_loop.SchemaLoop; all ROS-free, and the
arena drives the same object) and two threads as on the real robot:
- cognitive, 25 Hz, driven by the RF packets (`rf/packet`, roboroos_msgs/RfPacket): the packet is
  converted and handed to Onboard.receive; the chosen schema goes to the schema thread
  through a locked slot. Runs in the rclpy callback.
- schema/servo, 1 kHz, a plain thread (schema_loop.py) on the hardware interface the simulator
  serves: shared memory (hw_backend 'shm') or topics ('topic'). Each tick first asks
  RobotCore.on_tick whether the link is lost: no packet for packet_timeout_s halts the robot
  (mode NO_LINK) within a tick, whatever status_rate_hz is.
Publishes `status` (RobotStatus) at status_rate_hz and `grid` (OccupancyGrid, for people to look
at) at grid_rate_hz. Namespace /robot_<id> from --ros-args.

Clock: the core gets time.time_ns(), the robot's clock: that of its encoder samples and of the
packet stamps (everything runs on the wall clock, docs/architecture.md). Parameter defaults are
the core config dataclasses' (one source), and their validate() checks them; the names are the
same from config/robot_node.yaml to the core.
"""
import os
import sys
import time

from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy

from roboroos_common import hardware_interface, topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, watch_config
from roboroos_msgs.msg import RfPacket, RobotStatus

from . import (
    conversions,
    robot_core,
)
from .onboard import Onboard
from .parameters import RobotConfig
from .schema_loop import LoopState

# Every packet the radio delivers is decided on, as in the arena and on the 1998 robot. The system
# default QoS keeps one sample under Fast DDS: two packets arriving together (the RF jitter makes
# that a few % of them) left only the newer, and the robots accepted 23.2-23.5 of the 24.0
# packets a second rf_node delivered (docs/results.md, CPU budget).
PACKET_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


class RobotNode(Node):
    """Thin shell: parameters, topics and the two loops around robot_core.RobotCore."""

    def __init__(self):
        super().__init__('robot_node')
        self._config = declare_config(self, RobotConfig)
        config = self._config
        run_id = config.hw_run_id or os.environ.get('ROS_DOMAIN_ID', '0')
        namespace = self.get_namespace()

        self._hw_node = None        # the topic side's node, polled by the 1 kHz thread
        if config.hw_backend == 'shm':
            name = hardware_interface.block_name(run_id, 'ours', config.robot_id)

            def connect():
                # attached now or raising (the loop retries); re-attached after a restart of
                # the simulator that made a new file (schema_loop.py)
                block = hardware_interface.ReattachingBlock(name)
                block.refresh(time.monotonic_ns())
                return block
        else:
            from roboroos_common import hardware_topics
            self._hw_node = hardware_topics.hardware_node(self, 'robot_hardware')
            side = hardware_topics.TopicRobotSide(self._hw_node, namespace)

            def connect():
                return side
        self._onboard = Onboard(config, connect, time.time_ns, on_error=self._loop_error,
                                on_link_lost=self._on_link_lost)
        self._core = self._onboard.core
        self._loop = self._onboard.loop

        self._next_grid_s = 0.0
        self._encoders_stale = False
        self._status_pub = self.create_publisher(RobotStatus, topics.ROBOT_STATUS, 10)
        self._grid_pub = self.create_publisher(OccupancyGrid, topics.ROBOT_GRID, 1)
        self.create_subscription(RfPacket, topics.RF_PACKET, self._on_packet,
                                 PACKET_QOS)
        self.create_timer(1.0 / config.status_rate_hz, self._on_status_timer)
        watch_config(self, lambda: self._config, self._on_config)
        self._loop.start()
        self.get_logger().info(
            f'robot {config.robot_id} ({config.role}) in {namespace}, hardware '
            f'{config.hw_backend} run id {run_id!r}, schema loop {config.schema_rate_hz:.0f} Hz, '
            f'frame age {config.frame_age_mode}')

    def _on_config(self, config: RobotConfig) -> None:
        """Runtime updates: the core's parameters (loops and hardware stay as started)."""
        previous, self._config = self._config, config
        self._onboard.configure(config)
        if config.frame_age_mode != previous.frame_age_mode:
            self.get_logger().info(f'frame age mode {config.frame_age_mode}')

    def _loop_error(self, message: str) -> None:
        self.get_logger().warning(message, throttle_duration_sec=2.0)

    def _on_link_lost(self) -> None:
        """In the 1 kHz thread: the core's link watchdog halted the robot."""
        self.get_logger().warning(
            f'no packet for {self._core.config.packet_timeout_s:.2f} s: halting (NO_LINK)')

    def _on_packet(self, msg: RfPacket) -> None:
        now_ns = time.time_ns()           # the robot's clock: that of its encoder samples
        try:
            packet = conversions.packet_from_msg(msg)
        except (TypeError, ValueError) as error:
            self._log_refused(self._core.on_malformed(f'malformed packet: {error}'))
            return
        outcome = self._onboard.receive(packet, now_ns)
        if not outcome.accepted:
            self._log_refused(outcome)
            return
        if outcome.age_problem:
            self.get_logger().warning(outcome.age_problem, throttle_duration_sec=5.0)
        if outcome.decision.problem:
            self.get_logger().warning(f'no path: {outcome.decision.problem}',
                                      throttle_duration_sec=1.0)
        if outcome.decision.recovery:
            self.get_logger().info(outcome.decision.recovery, throttle_duration_sec=1.0)

    def _log_refused(self, outcome: robot_core.PacketOutcome) -> None:
        self.get_logger().warning(f'packet rejected: {outcome.problem}', throttle_duration_sec=1.0)

    def _on_status_timer(self) -> None:
        now_s = time.monotonic()
        snapshot = self._core.status(time.time_ns())
        state = self._loop.state
        self._log_stale_encoders(state)
        stamp = self.get_clock().now().to_msg()
        self._status_pub.publish(conversions.status_to_msg(
            self._config.robot_id, snapshot, int(state.schema.kind), state.tick_rate_hz, stamp))
        decision = snapshot.decision
        if decision.obstacles is not None and now_s >= self._next_grid_s:
            self._next_grid_s = now_s + 1.0 / self._config.grid_rate_hz
            self._grid_pub.publish(conversions.grid_to_msg(decision.values, decision.obstacles,
                                                           stamp))

    def _log_stale_encoders(self, state: LoopState) -> None:
        """What the 1 kHz loop reports about stale encoders (schema_loop.py stops driving)."""
        if state.encoders_stale:
            self.get_logger().warning(
                f'encoders stale: newest sample {state.encoder_age_s:.2f} s old, timeout '
                f'{self._config.encoder_timeout_s:.3f} s: zero duty '
                f'({state.stale_ticks} ticks so far)', throttle_duration_sec=2.0)
        elif self._encoders_stale:
            self.get_logger().info('encoders fresh again: driving')
        self._encoders_stale = state.encoders_stale

    def close(self) -> None:
        """Stop the 1 kHz thread and leave the wheels at zero duty (run_node calls this)."""
        self._loop.stop()
        if self._hw_node is not None:
            self._hw_node.destroy_node()
            self._hw_node = None


# The 1 kHz thread shares the GIL with the executor thread; with the default 5 ms switch interval
# a busy callback could hold it for five ticks. 0.5 ms keeps the wait below one tick.
GIL_SWITCH_INTERVAL_S = 0.0005


def main(args=None):
    sys.setswitchinterval(GIL_SWITCH_INTERVAL_S)
    sys.exit(run_node(RobotNode, args))



