"""robot_node: one of our robots' on-board software, one process per robot (paper section 3).

A shell around robot_core.RobotCore (the packet pipeline, the frame age, the kick timeout, the
link watchdog and cognition, all ROS-free) and two threads as on the real robot:
- cognitive, 25 Hz, driven by the RF packets (`rf/packet`, roboroos_msgs/RfPacket): the packet is
  converted and handed to RobotCore.on_packet; the chosen schema goes to the schema thread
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
import dataclasses
import os
import sys
import time
from dataclasses import dataclass

from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node
from rclpy.qos import qos_profile_system_default

from roboroos_common import hardware_interface, robot_hardware, topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, param, watch_config
from roboroos_common.validation import field_errors
from roboroos_msgs.msg import RfPacket, RobotStatus

from . import (
    cognition,
    conversions,
    kicking,
    navigation,
    occupancy_grid,
    packet_checks,
    robot_core,
    schemas,
    servo,
)
from .robot_core import RobotCore, RobotCoreConfig
from .schema_loop import LoopState, SchemaLoop

_CORE = RobotCoreConfig()
_COGNITION = _CORE.cognition
_NAV = _COGNITION.nav
_GRID = _COGNITION.grid
_KICK = _COGNITION.kick
_CHECKS = _CORE.checks
_SERVO = servo.ServoConfig()


@dataclass(frozen=True)
class RobotConfig:
    robot_id: int = param(_COGNITION.robot_id, 'Our robot id 0-4 (0 is the goalkeeper)')
    role: str = param(_COGNITION.role, "Role: 'field' or 'goalkeeper'")
    hw_backend: str = param('shm', "Hardware interface: 'shm' (shared memory) or 'topic'")
    hw_run_id: str = param('', 'Run id of the shared hardware blocks (empty: ROS_DOMAIN_ID or 0)')
    path_integration: bool = param(_CORE.path_integration,
                                   'Compensate vision latency with encoder motion')
    history_s: float = param(_CORE.history_s, 'Path-integration history kept (s)')
    align_threshold_rad: float = param(_NAV.align_threshold_rad,
                                       'Align when off by more than (rad)')
    packet_timeout_s: float = param(_CORE.packet_timeout_s,
                                    'Halt (NO_LINK) after no packet for (s)')
    schema_rate_hz: float = param(1000.0, 'Schema/servo loop rate (Hz)')
    status_rate_hz: float = param(25.0, 'Status publishing rate (Hz)')
    grid_rate_hz: float = param(5.0, 'Occupancy-grid publishing rate, at most status_rate_hz (Hz)')
    traverse_speed_mps: float = param(_NAV.traverse_speed_mps, 'Navigation Traverse speed (m/s)')
    traverse_accel_mps2: float = param(_NAV.traverse_accel_mps2,
                                       'Navigation Traverse acceleration (m/s^2)')
    halt_decel_mps2: float = param(_NAV.halt_decel_mps2, 'Halt deceleration (m/s^2)')
    align_speed_radps: float = param(_NAV.align_speed_radps, 'Align rotational speed (rad/s)')
    align_accel_radps2: float = param(_NAV.align_accel_radps2,
                                      'Align rotational acceleration (rad/s^2)')
    robot_clearance_m: float = param(_GRID.robot_clearance_m,
                                     'Cells within this of another robot are blocked (m)')
    ball_clearance_m: float = param(_GRID.ball_clearance_m,
                                    'Cells within this of the ball are blocked (m)')
    kick_standoff_m: float = param(_KICK.kick_standoff_m, 'Kick point distance behind the ball (m)')
    kick_timeout_s: float = param(_CORE.kick_timeout_s,
                                  'A kick Traverse is left running at most (s)')
    pose_margin_m: float = param(_CHECKS.pose_margin_m,
                                 'Poses this far off the table are still accepted (m)')
    kp_gain: float = param(_SERVO.kp_gain, 'Wheel PI proportional gain (PWM per m/s)')
    ki_gain: float = param(_SERVO.ki_gain, 'Wheel PI integral gain (PWM per m)')
    accel_ff_gain: float = param(_SERVO.accel_ff_gain,
                                 'Acceleration feed-forward gain (1: datasheet)')
    encoder_timeout_s: float = param(_SERVO.encoder_timeout_s,
                                     'Zero duty while the newest encoder sample is older '
                                     'than (s)')
    motion_mode: str = param(_NAV.motion_mode, "Turns: 'paper' (Align, then Traverse) or 'curve'")
    frame_age_mode: str = param(_CORE.frame_age_mode,
                                "Frame age applied: 'packet' (the packet's, as in the "
                                "paper) or 'estimated' (estimated on board from packet "
                                'timing and encoder heading, once ready)')
    look_ahead_cells: int = param(_NAV.look_ahead_cells,
                                  'Steer at the farthest clear of this many descent cells '
                                  '(0: the next cell, as in the paper)')
    curve_lateral_accel_mps2: float = param(_NAV.curve_lateral_accel_mps2,
                                            'Curve: bound on speed times turn rate (m/s^2)')
    curve_max_turn_rad: float = param(_NAV.curve_max_turn_rad,
                                      'Curve: larger turns still Align (rad)')
    curve_turn_distance_m: float = param(_NAV.curve_turn_distance_m,
                                         'Curve: travel the rest of a turn must fit in (m)')
    obstacle_prediction_s: float = param(_COGNITION.obstacle_prediction_s,
                                         'Block the cells a moving robot will cross in the '
                                         'next (s), from its age-compensated position '
                                         '(0: the paper)')
    kick_aim_for_ball_motion: bool = param(_KICK.kick_aim_for_ball_motion,
                                           'Turn the kick line so a ball rolling across '
                                           'it still goes to the target (False: paper)')
    kick_aligned_tolerance_rad: float = param(_KICK.kick_aligned_tolerance_rad,
                                              'Kick when aimed within this (rad)')

    def validate(self) -> list[str]:
        """The shell's own settings here; every other value by its core config's validate()."""
        errors = []
        if self.hw_backend not in hardware_interface.BACKENDS:
            errors.append(f"hw_backend {self.hw_backend!r} is not 'shm' or 'topic'")
        errors += field_errors(self, positive=('schema_rate_hz', 'status_rate_hz',
                                               'grid_rate_hz'))
        return errors + core_config(self).validate() + servo_config(self).validate()


def _pick(config_type, config: RobotConfig, **nested):
    """config_type built from the parameters of the same names (and the nested configs)."""
    names = {f.name for f in dataclasses.fields(RobotConfig)}
    values = {f.name: getattr(config, f.name) for f in dataclasses.fields(config_type)
              if f.name in names}
    return config_type(**values, **nested)


def core_config(config: RobotConfig) -> RobotCoreConfig:
    """The robot core's configuration: every field from the parameter of its name."""
    cognition_config = _pick(cognition.CognitionConfig, config,
                             grid=_pick(occupancy_grid.GridConfig, config),
                             nav=_pick(navigation.NavConfig, config),
                             kick=_pick(kicking.KickConfig, config))
    return _pick(RobotCoreConfig, config, cognition=cognition_config,
                 checks=_pick(packet_checks.CheckConfig, config))


def servo_config(config: RobotConfig) -> servo.ServoConfig:
    """The wheel PI's gains from the parameters, its limits from the role's hardware."""
    keeper = config.role == 'goalkeeper'
    return _pick(servo.ServoConfig, config,
                 top_speed_mps=(robot_hardware.GOALKEEPER_TOP_SPEED_MPS if keeper
                                else robot_hardware.FIELD_TOP_SPEED_MPS),
                 max_accel_mps2=(robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2 if keeper
                                 else robot_hardware.FIELD_MAX_ACCEL_MPS2))


class RobotNode(Node):
    """Thin shell: parameters, topics and the two loops around robot_core.RobotCore."""

    def __init__(self):
        super().__init__('robot_node')
        self._config = declare_config(self, RobotConfig)
        config = self._config
        run_id = config.hw_run_id or os.environ.get('ROS_DOMAIN_ID', '0')
        self._core = RobotCore(core_config(config))
        namespace = self.get_namespace()

        if config.hw_backend == 'shm':
            name = hardware_interface.block_name(run_id, 'ours', config.robot_id)

            def connect():
                return hardware_interface.SharedHardwareBlock(name, create=False)
        else:
            from roboroos_common.hardware_topics import TopicRobotSide
            side = TopicRobotSide(self, namespace)

            def connect():
                return side
        runner = schemas.SchemaRunner(schemas.RunnerLimits(
            forward_decel_mps2=config.halt_decel_mps2,
            rotation_decel_radps2=config.align_accel_radps2))
        self._loop = SchemaLoop(connect, runner, servo_config(config), self._core.integrator,
                                rate_hz=config.schema_rate_hz, on_error=self._loop_error,
                                on_motion=self._core.observe_motion, on_tick=self._on_tick)

        self._next_grid_s = 0.0
        self._encoders_stale = False
        self._status_pub = self.create_publisher(RobotStatus, topics.ROBOT_STATUS, 10)
        self._grid_pub = self.create_publisher(OccupancyGrid, topics.ROBOT_GRID, 1)
        self.create_subscription(RfPacket, topics.RF_PACKET, self._on_packet,
                                 qos_profile_system_default)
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
        self._core.configure(core_config(config))
        if config.frame_age_mode != previous.frame_age_mode:
            self._loop.on_motion = self._core.observe_motion
            self.get_logger().info(f'frame age mode {config.frame_age_mode}')

    def _loop_error(self, message: str) -> None:
        self.get_logger().warning(message, throttle_duration_sec=2.0)

    def _on_tick(self) -> None:
        """In the 1 kHz thread, first in every tick: the core's link watchdog."""
        halt = self._core.on_tick(time.time_ns())
        if halt is not None:
            self._loop.slot.put(halt)
            self.get_logger().warning(
                f'no packet for {self._core.config.packet_timeout_s:.2f} s: halting (NO_LINK)')

    def _on_packet(self, msg: RfPacket) -> None:
        now_ns = time.time_ns()           # the robot's clock: that of its encoder samples
        try:
            packet = conversions.packet_from_msg(msg)
        except (TypeError, ValueError) as error:
            self._log_refused(self._core.on_malformed(f'malformed packet: {error}'))
            return
        state = self._loop.state
        outcome = self._core.on_packet(
            packet, now_ns, kick_unfinished=state.schema.tag == 'kick' and not state.finished)
        if not outcome.accepted:
            self._log_refused(outcome)
            return
        if outcome.age_problem:
            self.get_logger().warning(outcome.age_problem, throttle_duration_sec=5.0)
        if outcome.decision.problem:
            self.get_logger().warning(f'no path: {outcome.decision.problem}',
                                      throttle_duration_sec=1.0)
        if outcome.schema is not None:
            self._loop.slot.put(outcome.schema)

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


# The 1 kHz thread shares the GIL with the executor thread; with the default 5 ms switch interval
# a busy callback could hold it for five ticks. 0.5 ms keeps the wait below one tick.
GIL_SWITCH_INTERVAL_S = 0.0005


def main(args=None):
    sys.setswitchinterval(GIL_SWITCH_INTERVAL_S)
    sys.exit(run_node(RobotNode, args))



