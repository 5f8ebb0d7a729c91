"""sim_node: the simulated field stepped at 1 kHz, serving the robots' hardware and ground truth.

One plain thread (not an rclpy timer: docs/architecture.md, "Timing model") owns the World and is
the only one to touch its pymunk Space. It wakes at absolute deadlines of 1 / physics_rate_hz,
measures the time since its last wake-up and simulates it in fixed steps of max_substep_s (an
accumulator: the remainder below one step is carried to the next wake-up and the state is stamped
that much before the wall clock; after a stall at most max_catchup_s is simulated, the rest is
dropped and shows as a real-time factor below 1). Each iteration it
  1. applies queued /sim/place_objects requests (placements.PlacementQueue: the service callback
     only submits and waits, it never touches the Space),
  2. reads every robot's PWM from its hardware backend (a command older than pwm_timeout_s, or
     none at all, counts as 0: a dead robot node stops its robot),
  3. steps the world, takes the wall clock as the state's time,
  4. writes every robot's encoder counts with that sample time,
  5. publishes /sim/ground_truth (VisionFrame, stamp = state time, frame_id 'field') and the
     JointStates (/robot_<id>/joint_states, /opponent_<id>/joint_states) when due.
Hardware backends (hw_backend): 'shm' creates the SharedHardwareBlock of each of the ten robots
(block_name(hw_run_id, Team.label, id)); 'topic' serves <ns>/hw/wheel_cmd and <ns>/hw/encoders
through roboroos_common.hardware_topics. The real-time factor, loop rate, step cost and worst
stall are logged every status_period_s and published on /diagnostics.
"""
import sys
import threading
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from roboroos_common import hardware_interface, hardware_topics, node_main, params, topics
from roboroos_common.deadline import DeadlinePacer
from roboroos_common.stamps import time_msg
from roboroos_common.vocabulary import Team
from roboroos_msgs.msg import VisionFrame
from roboroos_msgs.srv import PlaceObjects
from roboroos_sim import conversions, hardware_server, placements, scenario, world
from roboroos_sim.parameters import SimConfig

param = params.param
FIXED_AT_START = ('scenario', 'seed', 'hw_backend', 'hw_run_id', 'physics_rate_hz',
                  'hw_topic_rate_hz')
PLACE_WAIT_S = 1.0
GROUND_TRUTH_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
JOINT_STATE_QOS = QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE)


class _LoopStats:
    """Counters of the physics loop over one status period."""

    def __init__(self, now_ns: int):
        self.start_ns = now_ns
        self.wakeups = 0
        self.steps = 0
        self.simulated_s = 0.0
        self.dropped_s = 0.0
        self.step_cost_ns = 0
        self.worst_gap_s = 0.0


class SimNode(Node):
    """Owns the World (in its physics thread), the hardware backends and the sim's topics."""

    def __init__(self):
        super().__init__('sim_node')
        self._config: SimConfig = params.declare_config(self, SimConfig)
        params.watch_config(self, lambda: self._config, self._apply_config, FIXED_AT_START)
        config = self._config
        try:
            start = scenario.load_scenario(config.scenario, config.seed)
        except scenario.ScenarioError as error:
            raise node_main.StartupError(str(error)) from error
        self._world = world.World(start)
        self._keys = self._world.robot_keys()
        self._shm_blocks: dict = {}
        self._topic_sides: dict = {}
        self._hw_node = None        # the topic sides' node, polled by the physics thread
        # this start's encoder counter: its counts begin at 0, so a robot that outlives us
        # must not read them as travel from our predecessor's (EncoderSample.counter_id)
        self._counter_id = time.time_ns()
        self._open_backend(config)
        self._hardware = hardware_server.HardwareServer(
            self._world, self._shm_blocks or self._topic_sides, config.pwm_timeout_s,
            counter_id=self._counter_id)
        self._ground_truth_pub = self.create_publisher(VisionFrame, topics.GROUND_TRUTH,
                                                       GROUND_TRUTH_QOS)
        self._joint_pubs = {
            key: self.create_publisher(
                JointState,
                topics.robot_namespace(key[1], key[0] == Team.OURS) + '/' + topics.JOINT_STATES,
                JOINT_STATE_QOS)
            for key in self._keys}
        self._diagnostics_pub = self.create_publisher(DiagnosticArray, topics.DIAGNOSTICS, 10)
        self._placements = placements.PlacementQueue()
        self.create_service(PlaceObjects, topics.PLACE_OBJECTS, self._on_place_objects)
        self.real_time_factor = 0.0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._physics_loop, name='physics', daemon=True)
        self.get_logger().info(
            f"scenario '{start.name}', hardware backend {config.hw_backend}"
            + (f" (run id '{config.run_id()}')" if config.hw_backend == 'shm' else ''))
        self._thread.start()

    # --- set-up and tear-down -----------------------------------------------------------------
    def _open_backend(self, config: SimConfig) -> None:
        for team, robot_id in self._keys:
            if config.hw_backend == 'shm':
                name = hardware_interface.block_name(config.run_id(), team.label, robot_id)
                try:
                    block = hardware_interface.SharedHardwareBlock(name, create=True)
                except (OSError, hardware_interface.HardwareInterfaceError) as error:
                    self._close_backend()
                    raise node_main.StartupError(f'cannot create hardware block {name}: '
                                                 f'{error}') from error
                block.write_encoders(hardware_interface.EncoderSample(0, 0, time.time_ns(),
                                                                     self._counter_id))
                self._shm_blocks[(team, robot_id)] = block
            else:
                if self._hw_node is None:
                    self._hw_node = hardware_topics.hardware_node(self, 'sim_hardware')
                self._topic_sides[(team, robot_id)] = hardware_topics.TopicSimSide(
                    self._hw_node, topics.robot_namespace(robot_id, team == Team.OURS),
                    config.hw_topic_rate_hz)

    def _close_backend(self) -> None:
        for block in self._shm_blocks.values():
            block.close()
        self._shm_blocks.clear()
        if self._hw_node is not None:
            self._topic_sides.clear()
            self._hw_node.destroy_node()
            self._hw_node = None

    def close(self) -> None:
        """Stop the physics thread and remove the hardware blocks (called by run_node)."""
        self._stop.set()
        if self._thread.is_alive():
            self._thread.join(timeout=2.0)
        self._close_backend()

    def _apply_config(self, config: SimConfig) -> None:
        self._config = config   # read by the physics thread at its next wake-up

    # --- the service (executor thread) --------------------------------------------------------
    def _on_place_objects(self, request, response):
        try:
            placement = conversions.placement_from_request(request)
        except conversions.BadPlacement as error:
            self.get_logger().warning(f'place_objects rejected: {error}',
                                      throttle_duration_sec=1.0)
            response.success, response.message = False, str(error)
            return response
        pending = self._placements.submit(placement)
        if not pending.wait(PLACE_WAIT_S):
            response.success = False
            response.message = f'physics thread did not answer in {PLACE_WAIT_S} s'
            return response
        response.success, response.message = pending.succeeded(), pending.message()
        return response

    # --- the physics thread -------------------------------------------------------------------
    def _physics_loop(self) -> None:
        try:
            self._run_physics()
        except Exception as error:
            if not self.context.ok() or self._stop.is_set():
                return   # shutting down: a publish raced the context's shutdown
            self.get_logger().fatal(f'physics thread died: {error!r}')
            raise

    def _run_physics(self) -> None:
        config = self._config
        period_s = 1.0 / config.physics_rate_hz
        # far behind (a stall of more than ten steps): re-anchor instead of bursting; the lost
        # time is still simulated, by sub-steps below
        pacer = DeadlinePacer(period_s, max_catch_up_s=10 * period_s)
        last_ns = time.monotonic_ns()
        next_truth_ns = next_joints_ns = last_ns
        next_status_ns = last_ns + int(config.status_period_s * 1e9)
        stats = _LoopStats(last_ns)
        frame_number = 0
        pending_s = 0.0
        while not self._stop.is_set():
            pacer.wait()
            now_ns = time.monotonic_ns()
            config = self._config
            elapsed_s = (now_ns - last_ns) / 1e9
            last_ns = now_ns
            self._placements.apply_pending(self._world)
            wall_ns = time.time_ns()
            self._hardware.timeout_s = config.pwm_timeout_s
            self._hardware.read_commands(wall_ns, now_ns)
            max_substeps = max(1, int(config.max_catchup_s / config.max_substep_s))
            step_s = config.max_substep_s
            count, pending_s, dropped_s = world.plan_substeps(pending_s + elapsed_s, step_s,
                                                              max_substeps)
            started_ns = time.perf_counter_ns()
            for _ in range(count):
                self._world.step(step_s)
            stats.step_cost_ns += time.perf_counter_ns() - started_ns
            state_ns = wall_ns - int(pending_s * 1e9)
            self._hardware.write_encoders(state_ns)
            stats.wakeups += 1
            stats.steps += count
            stats.simulated_s += count * step_s
            stats.dropped_s += dropped_s
            stats.worst_gap_s = max(stats.worst_gap_s, elapsed_s)
            if now_ns >= next_truth_ns:
                next_truth_ns = max(next_truth_ns + int(1e9 / config.ground_truth_rate_hz),
                                    now_ns)
                snapshot = self._world.snapshot()
                self._ground_truth_pub.publish(
                    conversions.ground_truth_frame(snapshot, state_ns, frame_number))
                frame_number += 1
                if now_ns >= next_joints_ns:
                    next_joints_ns = max(next_joints_ns + int(1e9 / config.joint_state_rate_hz),
                                         now_ns)
                    for state in snapshot.robots:
                        self._joint_pubs[(state.team, state.robot_id)].publish(
                            conversions.joint_state(state, state_ns))
            if now_ns >= next_status_ns:
                next_status_ns = now_ns + int(config.status_period_s * 1e9)
                self._report(stats, now_ns)
                stats = _LoopStats(now_ns)

    def _report(self, stats: _LoopStats, now_ns: int) -> None:
        wall_s = (now_ns - stats.start_ns) / 1e9
        rtf = stats.simulated_s / wall_s if wall_s > 0 else 0.0
        self.real_time_factor = rtf
        step_us = stats.step_cost_ns / 1e3 / max(stats.steps, 1)
        loop_hz = stats.wakeups / wall_s if wall_s > 0 else 0.0
        text = (f'real-time factor {rtf:.3f} over {wall_s:.1f} s: {loop_hz:.0f} wake-ups/s '
                f'(budget {self._config.physics_rate_hz:.0f}), {stats.steps} steps, '
                f'{step_us:.0f} us/step, worst gap {stats.worst_gap_s * 1e3:.0f} ms, '
                f'dropped {stats.dropped_s:.3f} s; robots without a fresh PWM command: '
                + (', '.join(f'{team.label} {rid}' for team, rid in self._hardware.stale_robots)
                   or 'none'))
        if rtf < 0.95:
            self.get_logger().warning(text)
        else:
            self.get_logger().info(text)
        status = DiagnosticStatus(
            level=DiagnosticStatus.OK if rtf >= 0.95 else DiagnosticStatus.WARN,
            name='sim_node: physics', hardware_id='roboroos_sim', message=text,
            values=[KeyValue(key='real_time_factor', value=f'{rtf:.4f}'),
                    KeyValue(key='wakeups_per_s', value=f'{loop_hz:.1f}'),
                    KeyValue(key='step_cost_us', value=f'{step_us:.1f}'),
                    KeyValue(key='worst_gap_ms', value=f'{stats.worst_gap_s * 1e3:.1f}'),
                    KeyValue(key='dropped_s', value=f'{stats.dropped_s:.4f}')])
        array = DiagnosticArray(status=[status])
        array.header.stamp = time_msg(time.time_ns())
        self._diagnostics_pub.publish(array)


def main(args=None):
    sys.exit(node_main.run_node(SimNode, args))


if __name__ == '__main__':
    main()
