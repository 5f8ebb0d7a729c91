"""The real graph an evaluation runs on, and this process's part in it (docs/results.md).

Nodes, each its own process with the match's parameters (engines.node_specs): sim_node,
camera_node, vision_node, rf_node, one robot node (robot EVAL_ROBOT_ID) and, for moving
obstacles, opponents_node. MAPS is replaced by this process: for every /vision/frame it publishes
the evaluator's CommandList (evaluator.py), so the robot gets its commands through the same RF
channel (delay, jitter, losses) as in a match. It also plays referee (PLACEMENT while it places
objects with /sim/place_objects, which stops the opponents; PLAY for the trial) and records the
ground truth (the only subscriber besides the sim's own consumers), the robot's status and its
packets. Every wait is on the wall clock.
"""
import os
import threading
import time
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from roboroos_common import launching, topics
from roboroos_common.vocabulary import RobotPose, Stage
from roboroos_msgs.msg import (
    BallObservation,
    CommandList,
    RefereeState,
    RfPacket,
    RobotObservation,
    RobotStatus,
    VisionFrame,
)
from roboroos_msgs.srv import PlaceObjects

from .engines import EvalEngine, GraphOptions, eval_config, node_specs, write_start_scenario
from .evaluator import EvalError, Evaluator
from .scenarios import EVAL_ROBOT_ID

_RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
_LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


class EvalNode(Node):
    """The evaluator on ROS: its subscriptions feed it, its command lists and referee go out."""

    def __init__(self, context, evaluator: Evaluator):
        super().__init__('evaluation', context=context)
        self.evaluator = evaluator
        namespace = topics.robot_namespace(EVAL_ROBOT_ID)
        self._commands = self.create_publisher(CommandList, topics.MAPS_COMMANDS, 10)
        self._referee = self.create_publisher(RefereeState, topics.REFEREE_STATE, _LATCHED)
        self.create_subscription(VisionFrame, topics.VISION_FRAME, self._on_vision, 10)
        self.create_subscription(VisionFrame, topics.GROUND_TRUTH, evaluator.on_truth, _RELIABLE)
        self.create_subscription(RobotStatus, f'{namespace}/{topics.ROBOT_STATUS}',
                                 evaluator.on_status, _RELIABLE)
        self.create_subscription(RfPacket, f'{namespace}/{topics.RF_PACKET}',
                                 evaluator.on_packet, _RELIABLE)
        self.place_client = self.create_client(PlaceObjects, topics.PLACE_OBJECTS)

    def _on_vision(self, frame: VisionFrame) -> None:
        self._commands.publish(self.evaluator.on_vision(frame))

    def announce(self, stage: Stage) -> None:
        msg = RefereeState(stage=stage, half=1)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._referee.publish(msg)


class EvalGraph(EvalEngine):
    """Start the nodes, wait for them, offer place/command/record; always stop them."""

    def __init__(self, options: GraphOptions, log_dir: Path, domain_id: int | None = None):
        super().__init__(options, log_dir)
        self.domain_id = domain_id if domain_id is not None else 1 + os.getpid() % 100
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'   # this process's rclpy
        self.processes: list[launching.NodeProcess] = []
        self.context = None
        self.node: EvalNode | None = None
        self._executor = None
        self._spinner = None

    # --- life cycle ---------------------------------------------------------------------------

    def start(self, timeout_s: float = 60.0) -> None:
        specs = node_specs(self.options, eval_config(self.options),
                           write_start_scenario(self.log_dir),
                           run_id=f'eval{self.domain_id}_{os.getpid()}')
        for spec in specs:
            self.processes.append(launching.start_node(
                spec.package, spec.executable, self.domain_id, self.log_dir, name=spec.name,
                namespace=spec.namespace, params=spec.params))
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.node = EvalNode(self.context, self.evaluator)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._spinner = threading.Thread(target=self._spin, daemon=True)
        self._spinner.start()
        self.wait_for(lambda: self.started() and self.node.place_client.service_is_ready(),
                      timeout_s, 'ground truth, vision frames, robot status and place service')

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:   # shutdown of the context ends spinning
            pass

    def close(self) -> None:
        for process in self.processes:
            process.stop()
        if self.context is not None:
            if self._executor is not None:
                self._executor.shutdown(timeout_sec=1.0)
            if self.node is not None:
                self.node.destroy_node()
            rclpy.shutdown(context=self.context)
            self.context = None
        if self._spinner is not None:
            self._spinner.join(timeout=2.0)

    # --- the engine's clock and hands ---------------------------------------------------------

    def check_alive(self) -> None:
        dead = [p.label for p in self.processes if not p.alive()]
        if dead:
            tails = '\n'.join(f'--- {p.label}\n{p.log_tail(15)}' for p in self.processes
                              if not p.alive())
            raise EvalError(f'node process(es) died: {", ".join(dead)}\n{tails}')

    def wait_until(self, condition, timeout_s: float, period_s: float = 0.02) -> bool:
        deadline = time.monotonic() + timeout_s
        while not condition():
            self.check_alive()
            if time.monotonic() > deadline:
                return False
            time.sleep(period_s)
        return True

    def sleep(self, duration_s: float) -> None:
        time.sleep(duration_s)

    def announce(self, stage: Stage) -> None:
        self.node.announce(stage)

    def place(self, robots: list[RobotPose], ball: tuple[float, ...] | None = None,
              timeout_s: float = 5.0) -> None:
        request = PlaceObjects.Request()
        request.robots = [RobotObservation(team=pose.team, id=pose.robot_id, x=pose.x_m,
                                           y=pose.y_m, heading=pose.heading_rad)
                          for pose in robots]
        if ball is not None:
            request.place_ball = True
            vx, vy = ball[2:] or (0.0, 0.0)
            request.ball = BallObservation(x=ball[0], y=ball[1], vx=vx, vy=vy)
        future = self.node.place_client.call_async(request)
        self.wait_for(future.done, timeout_s, 'answer from /sim/place_objects')
        response = future.result()
        if not response.success:
            raise EvalError(f'place_objects refused: {response.message}')
