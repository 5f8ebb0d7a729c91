"""robot_node: one of our robots' on-board software, one process per robot (paper section 3).

Two threads as on the real robot:
- cognitive, 25 Hz, driven by the RF packets (`rf/packet`, roboroos_msgs/RfPacket): check,
  path integration, occupancy grid and flood fill, kicking or the goalkeeper's rule; the chosen
  schema goes to the schema thread through a locked slot. Runs in the rclpy callback.
- schema/servo, 1 kHz, a plain thread (schema_loop.py) on the hardware interface the simulator
  serves: shared memory (hw_backend 'shm') or topics ('topic').
Publishes `status` (RobotStatus) at status_rate_hz and `grid` (OccupancyGrid, for people to look
at) at grid_rate_hz; no packet for packet_timeout_s halts the robot (mode NO_LINK). Namespace
/robot_<id> from --ros-args.

Frame age (frame_age_mode): 'packet' counts the vision data back from the packet's stamp by the
packet's frame_age (the paper); 'estimated' feeds each packet's camera frame number, arrival time
(robot wall clock, the encoders' clock), frame_age and our vision heading, and the 1 kHz thread's
encoder heading, to frame_age.FrameAgeEstimator, and once it is ready counts back from the arrival
by its per-packet age. status.frame_age is the age applied, status.packet_frame_age the packet's.
"""
import collections
import dataclasses
import math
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
from roboroos_msgs.msg import RfPacket, RobotStatus

from . import (
    cognition,
    conversions,
    frame_age,
    goalkeeper,
    kicking,
    navigation,
    occupancy_grid,
    packet_checks,
    schemas,
    servo,
)
from .path_integration import PathIntegrator, Pose
from .schema_loop import SchemaLoop


@dataclass(frozen=True)
class RobotConfig:
    robot_id: int = param(1, 'Our robot id 0-4 (0 is the goalkeeper)')
    role: str = param('field', "Role: 'field' or 'goalkeeper'")
    hw_backend: str = param('shm', "Hardware interface: 'shm' (shared memory) or 'topic'")
    hw_run_id: str = param('', 'Run id of the shared hardware blocks (empty: ROS_DOMAIN_ID or 0)')
    path_integration: bool = param(True, 'Compensate vision latency with encoder motion')
    history_s: float = param(0.5, 'Path-integration history kept (s)')
    align_threshold_rad: float = param(math.radians(10.0), 'Align when off by more than (rad)')
    packet_timeout_s: float = param(0.5, 'Halt (NO_LINK) after no packet for (s)')
    schema_rate_hz: float = param(1000.0, 'Schema/servo loop rate (Hz)')
    status_rate_hz: float = param(25.0, 'Status publishing rate (Hz)')
    grid_rate_hz: float = param(5.0, 'Occupancy-grid publishing rate, at most status_rate_hz (Hz)')
    traverse_speed_mps: float = param(robot_hardware.PLAYING_SPEED_MPS,
                                      'Navigation Traverse speed (m/s)')
    traverse_accel_mps2: float = param(2.0, 'Navigation Traverse acceleration (m/s^2)')
    halt_decel_mps2: float = param(3.0, 'Halt deceleration (m/s^2)')
    align_speed_radps: float = param(8.0, 'Align rotational speed (rad/s)')
    align_accel_radps2: float = param(40.0, 'Align rotational acceleration (rad/s^2)')
    robot_clearance_m: float = param(0.15, 'Cells within this of another robot are blocked (m)')
    ball_clearance_m: float = param(0.09, 'Cells within this of the ball are blocked (m)')
    kick_standoff_m: float = param(0.17, 'Kick point distance behind the ball (m)')
    kick_timeout_s: float = param(1.5, 'A kick Traverse is left running at most (s)')
    pose_margin_m: float = param(0.05, 'Poses this far off the table are still accepted (m)')
    kp_gain: float = param(8.0, 'Wheel PI proportional gain (PWM per m/s)')
    ki_gain: float = param(20.0, 'Wheel PI integral gain (PWM per m)')
    accel_ff_gain: float = param(1.0, 'Acceleration feed-forward gain (1: datasheet)')
    motion_mode: str = param('paper', "Turns: 'paper' (Align, then Traverse) or 'curve'")
    frame_age_mode: str = param('packet', "Frame age applied: 'packet' (the packet's, as in the "
                                          "paper) or 'estimated' (estimated on board from packet "
                                          'timing and encoder heading, once ready)')
    look_ahead_cells: int = param(0, 'Steer at the farthest clear of this many descent cells '
                                     '(0: the next cell, as in the paper)')
    curve_lateral_accel_mps2: float = param(3.0, 'Curve: bound on speed times turn rate (m/s^2)')
    curve_max_turn_rad: float = param(math.radians(100.0),
                                      'Curve: larger turns still Align (rad)')
    curve_turn_distance_m: float = param(0.15, 'Curve: travel the rest of a turn must fit in (m)')
    obstacle_prediction_s: float = param(0.0, 'Block the cells a moving robot will cross in the '
                                              'next (s), from its age-compensated position '
                                              '(0: the paper)')
    kick_aim_for_ball_motion: bool = param(False, 'Turn the kick line so a ball rolling across '
                                                  'it still goes to the target (False: paper)')
    kick_aligned_tolerance_rad: float = param(math.radians(8.0),
                                              'Kick when aimed within this (rad)')

    def validate(self) -> list[str]:
        errors = []
        if not 0 <= self.robot_id < 5:
            errors.append(f'robot_id {self.robot_id} is not 0..4')
        if self.role not in ('field', 'goalkeeper'):
            errors.append(f"role {self.role!r} is not 'field' or 'goalkeeper'")
        if self.hw_backend not in ('shm', 'topic'):
            errors.append(f"hw_backend {self.hw_backend!r} is not 'shm' or 'topic'")
        for name in ('history_s', 'packet_timeout_s', 'schema_rate_hz', 'status_rate_hz',
                     'grid_rate_hz',
                     'traverse_speed_mps', 'traverse_accel_mps2', 'halt_decel_mps2',
                     'align_speed_radps', 'align_accel_radps2', 'robot_clearance_m',
                     'ball_clearance_m', 'kick_standoff_m', 'kick_timeout_s',
                     'curve_lateral_accel_mps2', 'curve_max_turn_rad', 'curve_turn_distance_m'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0.0):
                errors.append(f'{name} {value} must be > 0')
        for name in ('align_threshold_rad', 'pose_margin_m', 'kp_gain', 'ki_gain',
                     'accel_ff_gain', 'obstacle_prediction_s', 'kick_aligned_tolerance_rad'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                errors.append(f'{name} {value} must be >= 0')
        if self.motion_mode not in navigation.MOTION_MODES:
            errors.append(f"motion_mode {self.motion_mode!r} is not 'paper' or 'curve'")
        if self.frame_age_mode not in frame_age.FRAME_AGE_MODES:
            errors.append(f"frame_age_mode {self.frame_age_mode!r} is not 'packet' or "
                          "'estimated'")
        if not 0 <= self.look_ahead_cells <= 10:
            errors.append(f'look_ahead_cells {self.look_ahead_cells} is not 0..10')
        return errors


def _cognition_config(config: RobotConfig) -> cognition.CognitionConfig:
    return cognition.CognitionConfig(
        robot_id=config.robot_id, role=config.role,
        grid=occupancy_grid.GridConfig(config.robot_clearance_m, config.ball_clearance_m),
        nav=navigation.NavConfig(config.align_threshold_rad, config.traverse_speed_mps,
                                 config.traverse_accel_mps2, config.halt_decel_mps2,
                                 config.align_speed_radps, config.align_accel_radps2,
                                 config.motion_mode, config.look_ahead_cells,
                                 config.curve_lateral_accel_mps2, config.curve_max_turn_rad,
                                 config.curve_turn_distance_m),
        kick=kicking.KickConfig(standoff_m=config.kick_standoff_m,
                                aligned_tolerance_rad=config.kick_aligned_tolerance_rad,
                                aim_for_ball_motion=config.kick_aim_for_ball_motion),
        keeper=goalkeeper.KeeperConfig(),
        obstacle_prediction_s=config.obstacle_prediction_s)


class RobotNode(Node):
    """Thin shell: parameters, topics and the two loops around the plain-Python cores."""

    def __init__(self):
        super().__init__('robot_node')
        self._config = declare_config(self, RobotConfig)
        config = self._config
        run_id = config.hw_run_id or os.environ.get('ROS_DOMAIN_ID', '0')
        keeper = config.role == 'goalkeeper'
        self._servo_config = servo.ServoConfig(
            kp_gain=config.kp_gain, ki_gain=config.ki_gain, accel_ff_gain=config.accel_ff_gain,
            top_speed_mps=(robot_hardware.GOALKEEPER_TOP_SPEED_MPS if keeper
                           else robot_hardware.FIELD_TOP_SPEED_MPS),
            max_accel_mps2=(robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2 if keeper
                            else robot_hardware.FIELD_MAX_ACCEL_MPS2))
        self._integrator = PathIntegrator(config.history_s, config.path_integration)
        self._cognition = cognition.Cognition(_cognition_config(config), self._integrator)
        self._checks = packet_checks.CheckConfig(pose_margin_m=config.pose_margin_m)
        self._gate = packet_checks.SequenceGate(self._checks.restart_after_rejects)
        # the four-wheel goalkeeper is skid-steered: its wheels overstate its turns (1.21x in the
        # simulator), so its estimator fits the encoder heading's scale too (docs/robot.md)
        self._ages = frame_age.FrameAgeSource(
            config.frame_age_mode, frame_age.FrameAgeConfig(fit_scale=keeper),
            max_applied_age_s=self._checks.max_frame_age_s)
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
        self._loop = SchemaLoop(connect, runner, self._servo_config, self._integrator,
                                rate_hz=config.schema_rate_hz, on_error=self._loop_error,
                                on_motion=self._ages.observe_motion)

        self._received = 0
        self._rejected = 0
        self._accepted_times: collections.deque[float] = collections.deque()
        self._watchdog = packet_checks.LinkWatchdog(config.packet_timeout_s)
        self._kick_started_s = -math.inf
        self._decision = self._cognition.no_link()
        self._frame_age_s = 0.0
        self._packet_frame_age_s = 0.0
        self._pose_time_ns = 0
        self._aligns = cognition.AlignTally()
        self._next_grid_s = 0.0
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
        """Runtime updates: cognition parameters only (loops and hardware stay as started)."""
        self._config = config
        self._integrator.enabled = config.path_integration
        self._cognition.config = _cognition_config(config)
        if config.frame_age_mode != self._ages.mode:
            self._ages.set_mode(config.frame_age_mode)
            self._loop.on_motion = self._ages.observe_motion
            self.get_logger().info(f'frame age mode {config.frame_age_mode}')

    def _loop_error(self, message: str) -> None:
        self.get_logger().warning(message, throttle_duration_sec=2.0)

    def _on_packet(self, msg: RfPacket) -> None:
        now_s = time.monotonic()
        arrival_ns = time.time_ns()           # the robot's clock: that of its encoder samples
        self._received += 1
        try:
            packet = conversions.packet_from_msg(msg)
        except (TypeError, ValueError) as error:
            self._reject(f'malformed packet: {error}')
            return
        problem = self._gate.check(packet.sequence)
        if problem:
            self._gate.reject()
            self._reject(problem)
            return
        problems = packet_checks.packet_problems(packet, self._checks)
        if problems:
            self._reject('; '.join(problems))
            return
        self._gate.accept(packet.sequence)
        self._watchdog.feed(now_s)
        self._accepted_times.append(now_s)
        own = packet.robot(packet_checks.TEAM_OURS, self._config.robot_id)
        applied = self._ages.apply(packet.frame_number, arrival_ns,
                                   packet.stamp_ns, packet.frame_age_s,
                                   own.heading_rad if own is not None and own.valid else None)
        if applied.problem:
            self.get_logger().warning(applied.problem, throttle_duration_sec=5.0)
        self._frame_age_s = applied.age_s
        self._packet_frame_age_s = packet.frame_age_s
        if applied.source != 'packet':
            # cognition counts the capture back from stamp_ns: from the arrival, on our clock
            packet = dataclasses.replace(packet, stamp_ns=applied.stamp_ns,
                                         frame_age_s=applied.age_s)
        state = self._loop.state
        kick_running = (state.schema.tag == 'kick' and not state.finished
                        and now_s - self._kick_started_s < self._config.kick_timeout_s)
        self._pose_time_ns = time.time_ns()
        decision = self._cognition.step(packet, self._pose_time_ns, kick_running)
        self._aligns.observe(decision)
        if decision.problem:
            self.get_logger().warning(f'no path: {decision.problem}', throttle_duration_sec=1.0)
        if decision.schema is not None:
            if decision.schema.tag == 'kick':
                self._kick_started_s = now_s
            self._loop.slot.put(decision.schema)
        self._decision = decision

    def _reject(self, reason: str) -> None:
        self._rejected += 1
        self.get_logger().warning(f'packet rejected: {reason}', throttle_duration_sec=1.0)

    def _on_status_timer(self) -> None:
        now_s = time.monotonic()
        self._watchdog.timeout_s = self._config.packet_timeout_s
        if self._watchdog.expired(now_s):
            if self._decision.mode != cognition.MODE_NO_LINK:
                self.get_logger().warning(
                    f'no packet for {self._config.packet_timeout_s:.2f} s: halting (NO_LINK)')
                self._decision = dataclasses.replace(self._cognition.no_link(),
                                                     pose=self._decision.pose)
                self._loop.slot.put(self._decision.schema)
        while self._accepted_times and now_s - self._accepted_times[0] > 1.0:
            self._accepted_times.popleft()
        state = self._loop.state
        decision = self._decision
        stamp = self.get_clock().now().to_msg()
        pose = decision.pose if isinstance(decision.pose, Pose) else Pose(0.0, 0.0, 0.0)
        self._status_pub.publish(conversions.status_to_msg(
            self._config.robot_id, decision.mode, int(state.schema.kind), decision.goal_cell,
            decision.next_cell, decision.kick_case, pose, self._pose_time_ns, self._frame_age_s,
            self._packet_frame_age_s, float(len(self._accepted_times)), state.tick_rate_hz,
            self._received, self._rejected, self._aligns, stamp))
        if decision.obstacles is not None and now_s >= self._next_grid_s:
            self._next_grid_s = now_s + 1.0 / self._config.grid_rate_hz
            self._grid_pub.publish(conversions.grid_to_msg(decision.values, decision.obstacles,
                                                           stamp))

    def close(self) -> None:
        """Stop the 1 kHz thread and leave the wheels at zero duty (run_node calls this)."""
        self._loop.stop()


# The 1 kHz thread shares the GIL with the executor thread; with the default 5 ms switch interval
# a busy callback could hold it for five ticks. 0.5 ms keeps the wait below one tick.
GIL_SWITCH_INTERVAL_S = 0.0005


def main(args=None):
    sys.setswitchinterval(GIL_SWITCH_INTERVAL_S)
    sys.exit(run_node(RobotNode, args))



