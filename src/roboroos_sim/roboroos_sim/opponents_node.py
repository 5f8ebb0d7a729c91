"""Opponents node: drives the five 'theirs' robots through the simulator's motor model.

Reads /sim/ground_truth (their own poses, ours and the ball) and /referee/state, runs
roboroos_sim.opponents in a plain thread at control_rate_hz paced by the shared DeadlinePacer
(roboroos_common.deadline, as the robots' schema loops; measured time step), and writes PWM
through the robot hardware interface the simulator serves, like our robot nodes (hw_backend):
'shm', each robot's shared block (roboroos_common.hardware_interface.ReattachingBlock,
block_name(hw_run_id, 'theirs', id)), attached once sim_node has made it and again after sim_node
restarted, so the node may start before the simulator or outlive a restart of it; or 'topic',
/opponent_<id>/hw/wheel_cmd (roboroos_common.hardware_topics). The robots stop when ground truth
is older than ground_truth_timeout_s, in HALT/PLACEMENT/HALF_TIME/FULL_TIME, and, with
follow_referee, until the first /referee/state has arrived.
"""
import math
import sys
import threading
import time

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from roboroos_common import field, hardware_topics, topics
from roboroos_common.deadline import DeadlinePacer
from roboroos_common.hardware_interface import (
    Attachment,
    HardwareInterfaceError,
    ReattachingBlock,
    block_name,
)
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, watch_config
from roboroos_msgs.msg import RefereeState as RefereeStateMsg
from roboroos_msgs.msg import VisionFrame
from roboroos_sim import opponent_conversions as conversions
from roboroos_sim.opponents_core import STALE_GROUND_TRUTH, WAITING_FOR_REFEREE, OpponentsCore
from roboroos_sim.parameters import OpponentsNodeConfig

REFEREE_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
FIXED_AT_START = ('hw_backend', 'hw_run_id')
class OpponentsNode(Node):
    def __init__(self):
        super().__init__('opponents_node')
        self.config = declare_config(self, OpponentsNodeConfig)
        config = self.config
        self._lock = threading.Lock()
        self._core = OpponentsCore(config)
        self._stop = threading.Event()
        self._ticks = 0
        self._stalls = 0
        self._worst_step_s = 0.0
        self._status_since = (time.monotonic(), 0, 0)
        self._hw_node = None        # the topic sides' node, polled by the control loop
        self._blocks, self._hardware = self._open_hardware(config)
        self.create_timer(config.status_period_s, self._log_status)
        self.create_subscription(VisionFrame, topics.GROUND_TRUTH, self._on_ground_truth,
                                 qos_profile_sensor_data)
        self.create_subscription(RefereeStateMsg, topics.REFEREE_STATE, self._on_referee,
                                 REFEREE_QOS)
        watch_config(self, lambda: self.config, self._apply_config, FIXED_AT_START)
        self.get_logger().info(
            f'hardware backend {config.hw_backend}'
            + (f" (run id '{config.run_id()}')" if config.hw_backend == 'shm' else ''))
        self._thread = threading.Thread(target=self._control_loop, name='opponents_control',
                                        daemon=True)
        self._thread.start()

    def _open_hardware(self, config: OpponentsNodeConfig) -> tuple[dict, dict]:
        """({id: ReattachingBlock} for shm, else {}), and {id: the hardware of each robot}."""
        ids = range(field.TEAM_SIZE)
        if config.hw_backend == 'shm':
            blocks = {i: ReattachingBlock(block_name(config.run_id(), 'theirs', i)) for i in ids}
            return blocks, dict(blocks)
        # twice the loop rate: a tick that comes a little early is sent, not dropped
        self._hw_node = hardware_topics.hardware_node(self, 'opponents_hardware')
        return {}, {i: hardware_topics.TopicRobotSide(
            self._hw_node, topics.robot_namespace(i, ours=False), 2.0 * config.control_rate_hz)
            for i in ids}

    def _apply_config(self, config: OpponentsNodeConfig) -> None:
        with self._lock:
            self.config = config
            self._core.configure(config)
        self.get_logger().info(f'strategy {config.strategy}, seed {config.seed}')

    def _on_ground_truth(self, msg: VisionFrame) -> None:
        try:
            world = conversions.world_from_frame(msg)
        except conversions.BadGroundTruthError as error:
            self.get_logger().warning(f'ignoring ground truth: {error}',
                                      throttle_duration_sec=2.0)
            return
        with self._lock:
            self._core.on_world(world, time.monotonic())

    def _on_referee(self, msg: RefereeStateMsg) -> None:
        state = conversions.referee_from_msg(msg)
        with self._lock:
            changed = self._core.on_referee(state)
        if changed:
            self.get_logger().info(f'referee: {state.stage.name}, kickoff '
                                   f'{state.kickoff_side.name}', throttle_duration_sec=0.5)

    def _refresh_blocks(self, now_ns: int) -> None:
        """Attach the shm blocks sim_node has made; re-attach after it restarted."""
        for robot_id, block in self._blocks.items():
            try:
                change = block.refresh(now_ns)
            except HardwareInterfaceError as error:
                self.get_logger().warning(f'{error}', throttle_duration_sec=5.0)
                continue
            if change == Attachment.DETACHED:
                self.get_logger().warning(
                    f'hardware block of opponent {robot_id} was removed or recreated: '
                    f'attaching again')
            elif change == Attachment.ATTACHED:
                self.get_logger().info(f'attached hardware block of opponent {robot_id}')

    def _control_loop(self) -> None:
        rate_hz, pacer, stalls_before = None, None, 0
        last_tick_ns = time.monotonic_ns()
        while not self._stop.is_set():
            if self.config.control_rate_hz != rate_hz:      # at start and after an update
                if pacer is not None:
                    stalls_before += pacer.resyncs
                rate_hz = self.config.control_rate_hz
                pacer = DeadlinePacer(1.0 / rate_hz, sleep=self._stop.wait)
            now_ns = time.monotonic_ns()
            self._refresh_blocks(now_ns)
            dt_s, last_tick_ns = (now_ns - last_tick_ns) * 1e-9, now_ns
            self._worst_step_s = max(self._worst_step_s, dt_s)
            self._tick(now_ns * 1e-9, dt_s)
            self._ticks += 1
            self._stalls = stalls_before + pacer.resyncs
            pacer.wait()

    def _log_status(self) -> None:
        now = time.monotonic()
        since, ticks, stalls = self._status_since
        self._status_since = (now, self._ticks, self._stalls)
        worst, self._worst_step_s = self._worst_step_s, 0.0
        rate_hz = (self._ticks - ticks) / max(1e-9, now - since)
        attached = (f'{sum(b.attached for b in self._blocks.values())}/{field.TEAM_SIZE} blocks '
                    f'attached' if self._blocks else 'topic backend')
        self.get_logger().info(
            f'control loop {rate_hz:.1f} Hz (budget {self.config.control_rate_hz:.0f} Hz), '
            f'{self._stalls - stalls} stalls given up, worst step {worst * 1e3:.1f} ms, '
            f'{attached}')

    def _tick(self, now: float, dt_s: float) -> None:
        with self._lock:
            output = self._core.tick(now, dt_s)
        if output.stopped_because == WAITING_FOR_REFEREE:
            self.get_logger().info('waiting for /referee/state (follow_referee): opponents stopped',
                                   throttle_duration_sec=5.0)
        elif output.stopped_because == STALE_GROUND_TRUTH and output.ground_truth_age_s < math.inf:
            self.get_logger().warning(
                f'ground truth {output.ground_truth_age_s:.2f} s old (limit '
                f'{self.config.ground_truth_timeout_s} s): opponents stopped',
                throttle_duration_sec=5.0)
        stamp_ns = time.time_ns()
        for robot_id, pwm in output.commands.items():
            self._hardware[robot_id].write_pwm(pwm.left, pwm.right, stamp_ns)

    def _write_all_zero(self) -> None:
        stamp_ns = time.time_ns()
        for hardware in self._hardware.values():
            hardware.write_pwm(0.0, 0.0, stamp_ns)

    def close(self) -> None:
        """Stop the loop, leave the motors at zero and detach (run_node calls this)."""
        self._stop.set()
        self._thread.join(timeout=2.0)
        if self._thread.is_alive():
            return                    # never two writers on one seqlocked block
        try:
            self._write_all_zero()
        except Exception:  # noqa: BLE001 - shutting down: a signal may have ended the context
            pass
        for hardware in self._hardware.values():
            hardware.close()
        if self._hw_node is not None:
            self._hw_node.destroy_node()
            self._hw_node = None


def main(args=None):
    sys.exit(run_node(OpponentsNode, args))


if __name__ == '__main__':
    main()
