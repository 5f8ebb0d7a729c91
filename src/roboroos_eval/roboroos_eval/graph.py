"""The real graph an evaluation runs on, and this process's part in it (docs/results.md).

Nodes, each its own process with the match's parameters (config/match.yaml, so an evaluation
measures what a match plays): sim_node, camera_node, vision_node, rf_node, one robot node (robot
EVAL_ROBOT_ID) and, for moving obstacles, opponents_node. MAPS is replaced by this process: for
every /vision/frame it publishes the CommandList a planner would, with the evaluation's command
for the robot under test and HALT for the others, so the robot gets its commands through the
same RF channel (delay, jitter, losses) as in a match. It also plays referee (PLACEMENT while it
places objects with /sim/place_objects, which stops the opponents; PLAY for the trial) and
records the ground truth (the only subscriber besides the sim's own
consumers) and the robot's status, for metrics.py.
"""
import math
import os
import threading
import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from roboroos_bringup import match_config
from roboroos_bringup.match import default_config_path
from roboroos_common import field as geometry
from roboroos_common import kickoff, launching, stamps, topics
from roboroos_common.vocabulary import RobotPose, Stage, Team
from roboroos_msgs.msg import (
    BallObservation,
    CommandList,
    PlannerCommand,
    RefereeState,
    RfPacket,
    RobotObservation,
    RobotStatus,
    VisionFrame,
)
from roboroos_msgs.srv import PlaceObjects

from .metrics import BallSample, Sample
from .scenarios import EVAL_ROBOT_ID

_RELIABLE = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE)
_LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


class EvalError(RuntimeError):
    """The graph did not come up or a step did not happen in time; the message says which."""


@dataclass
class Recording:
    """What one trial saw: ground-truth trails, the robot's statuses, command packets."""

    robots: dict[tuple[Team, int], list[Sample]] = field(default_factory=dict)
    ball: list[BallSample] = field(default_factory=list)
    statuses: list[RobotStatus] = field(default_factory=list)
    packets: list[tuple[float, RfPacket]] = field(default_factory=list)  # (delivery s, msg)


class EvalNode(Node):
    """Plays MAPS for the robot under test; records ground truth, status and packets."""

    def __init__(self, context):
        super().__init__('evaluation', context=context)
        self._lock = threading.Lock()
        self.command = PlannerCommand(robot_id=EVAL_ROBOT_ID, command=PlannerCommand.HALT)
        self.recording: Recording | None = None
        self.latest_truth: VisionFrame | None = None
        self.latest_vision: VisionFrame | None = None
        self.latest_status: RobotStatus | None = None
        self.vision_frames = 0      # received so far: how fast the machine runs the graph
        namespace = topics.robot_namespace(EVAL_ROBOT_ID)
        self._commands = self.create_publisher(CommandList, topics.MAPS_COMMANDS, 10)
        self._referee = self.create_publisher(RefereeState, topics.REFEREE_STATE, _LATCHED)
        self.create_subscription(VisionFrame, topics.VISION_FRAME, self._on_vision, 10)
        self.create_subscription(VisionFrame, topics.GROUND_TRUTH, self._on_truth, _RELIABLE)
        self.create_subscription(RobotStatus, f'{namespace}/{topics.ROBOT_STATUS}',
                                 self._on_status, _RELIABLE)
        self.create_subscription(RfPacket, f'{namespace}/{topics.RF_PACKET}', self._on_packet,
                                 _RELIABLE)
        self.place_client = self.create_client(PlaceObjects, topics.PLACE_OBJECTS)

    def _on_vision(self, frame: VisionFrame) -> None:
        self.latest_vision = frame
        self.vision_frames += 1
        msg = CommandList()
        msg.header = frame.header
        msg.frame_number = frame.frame_number
        msg.commands = [self.command if robot_id == EVAL_ROBOT_ID else
                        PlannerCommand(robot_id=robot_id, command=PlannerCommand.HALT)
                        for robot_id in range(geometry.TEAM_SIZE)]
        self._commands.publish(msg)

    def _on_truth(self, frame: VisionFrame) -> None:
        self.latest_truth = frame
        with self._lock:
            recording = self.recording
            if recording is None:
                return
            t_s = stamps.to_s(frame.header.stamp)
            for robot in frame.robots:
                key = (Team(robot.team), int(robot.id))
                recording.robots.setdefault(key, []).append(
                    Sample(t_s, robot.x, robot.y, robot.heading))
            recording.ball.append(BallSample(t_s, frame.ball.x, frame.ball.y))

    def _on_status(self, status: RobotStatus) -> None:
        self.latest_status = status
        with self._lock:
            if self.recording is not None:
                self.recording.statuses.append(status)

    def _on_packet(self, packet: RfPacket) -> None:
        with self._lock:
            if self.recording is not None:
                self.recording.packets.append((stamps.to_s(packet.header.stamp), packet))

    def announce(self, stage: Stage) -> None:
        """Play referee: PLACEMENT stops the opponents while robots are moved by hand."""
        msg = RefereeState(stage=stage, half=1)
        msg.header.stamp = self.get_clock().now().to_msg()
        self._referee.publish(msg)

    def start_recording(self) -> None:
        with self._lock:
            self.recording = Recording()

    def stop_recording(self) -> Recording:
        with self._lock:
            recording, self.recording = self.recording, None
        return recording


@dataclass(frozen=True)
class GraphOptions:
    """Which nodes and parameters: the match config's, with these changes."""

    # node key of config/match.yaml ('robot' is the robot under test) -> parameters under the
    # node's names, e.g. {'robot': {'look_ahead_cells': 3}, 'rf': {'delay_mean_s': 0.07}}
    params: dict[str, dict] = field(default_factory=dict)
    opponents: str | None = None                        # None: no opponents node (they stand)
    seed: int = 1
    config_path: Path | None = None


class EvalGraph:
    """Start the nodes, wait for them, offer place/command/record; always stop them."""

    def __init__(self, options: GraphOptions, log_dir: Path, domain_id: int | None = None):
        self.options = options
        self.log_dir = Path(log_dir)
        self.domain_id = domain_id if domain_id is not None else 1 + os.getpid() % 100
        os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'   # this process's rclpy
        self.processes: list[launching.NodeProcess] = []
        self.context = None
        self.node: EvalNode | None = None
        self._executor = None
        self._spinner = None

    # --- life cycle ---------------------------------------------------------------------------

    def _specs(self, scenario: Path) -> list[match_config.NodeSpec]:
        path = self.options.config_path or default_config_path()
        config = match_config.with_overrides(match_config.load_config(path),
                                             {'seed': self.options.seed,
                                              'opponents': self.options.opponents})
        wanted = {'sim', 'camera', 'vision', 'rf', 'robot'}
        if self.options.opponents:
            wanted.add('opponents')
        config = replace(config, nodes={key: entry for key, entry in config.nodes.items()
                                        if key in wanted})
        run_id = f'eval{self.domain_id}_{os.getpid()}'
        specs = []
        for spec in match_config.build_node_specs(config, run_id):
            if spec.key.startswith('robot_') and spec.key != f'robot_{EVAL_ROBOT_ID}':
                continue
            node = 'robot' if spec.key == f'robot_{EVAL_ROBOT_ID}' else spec.key
            extra = dict(self.options.params.get(node, {}))
            if node == 'sim':
                extra['scenario'] = str(scenario)
            specs.append(replace(spec, params=dict(spec.params, **extra)))
        return match_config.validate_nodes(specs)

    def __enter__(self) -> 'EvalGraph':
        try:
            self.start()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _write_start_scenario(self) -> Path:
        """The sim starts with everyone where vision expects them before any kickoff (the
        kickoff formation with nobody kicking), so vision names our identical robots right."""
        lines = ['name: evaluation_start', 'description: kickoff formation, nobody kicking',
                 'ball: {x_m: 0.0, y_m: 0.0}', 'robots:']
        lines += [f'  - {{team: {Team(p.team).name.lower()}, id: {p.robot_id}, x_m: {p.x_m}, '
                  f'y_m: {p.y_m}, heading_rad: {p.heading_rad}}}'
                  for p in kickoff.kickoff_formation(None)]
        self.log_dir.mkdir(parents=True, exist_ok=True)
        path = self.log_dir / 'start_scenario.yaml'
        path.write_text('\n'.join(lines) + '\n')
        return path

    def start(self, timeout_s: float = 60.0) -> None:
        for spec in self._specs(self._write_start_scenario()):
            self.processes.append(launching.start_node(
                spec.package, spec.executable, self.domain_id, self.log_dir, name=spec.name,
                namespace=spec.namespace, params=spec.params))
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=self.domain_id)
        self.node = EvalNode(self.context)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._spinner = threading.Thread(target=self._spin, daemon=True)
        self._spinner.start()
        self.wait_for(lambda: self.node.latest_truth is not None
                      and self.node.latest_vision is not None
                      and self.node.latest_status is not None
                      and self.node.place_client.service_is_ready(),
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

    # --- helpers ------------------------------------------------------------------------------

    def check_alive(self) -> None:
        dead = [p.label for p in self.processes if not p.alive()]
        if dead:
            tails = '\n'.join(f'--- {p.label}\n{p.log_tail(15)}' for p in self.processes
                              if not p.alive())
            raise EvalError(f'node process(es) died: {", ".join(dead)}\n{tails}')

    def wait_for(self, condition, timeout_s: float, what: str, period_s: float = 0.02) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition():
            self.check_alive()
            if time.monotonic() > deadline:
                raise EvalError(f'no {what} within {timeout_s:.0f} s (logs in {self.log_dir})')
            time.sleep(period_s)

    def command(self, command: int, x: float = 0.0, y: float = 0.0) -> None:
        self.node.command = PlannerCommand(robot_id=EVAL_ROBOT_ID, command=command,
                                           x=float(x), y=float(y))

    def place(self, robots: list[RobotPose], ball: tuple[float, ...] | None = None,
              timeout_s: float = 5.0) -> None:
        """Move robots and the ball (x, y[, vx, vy]) by hand."""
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

    def truth_pose(self, team: Team, robot_id: int) -> Sample | None:
        frame = self.node.latest_truth
        return _find(frame, team, robot_id) if frame is not None else None

    def wait_seen_at(self, team: Team, robot_id: int, x_m: float, y_m: float,
                     tolerance_m: float = 0.03, timeout_s: float = 5.0) -> None:
        """Until vision reports the robot within tolerance_m of (x, y)."""
        def seen():
            frame = self.node.latest_vision
            pose = _find(frame, team, robot_id) if frame is not None else None
            return pose is not None and math.hypot(pose.x_m - x_m, pose.y_m - y_m) < tolerance_m
        self.wait_for(seen, timeout_s,
                      f'vision of {team.name.lower()} {robot_id} at ({x_m:.2f}, {y_m:.2f})')

    def wait_ball_seen_at(self, x_m: float, y_m: float, tolerance_m: float = 0.03,
                          timeout_s: float = 5.0) -> None:
        """Until vision reports the ball within tolerance_m of (x, y)."""
        def seen():
            frame = self.node.latest_vision
            return frame is not None and frame.ball.valid and math.hypot(
                frame.ball.x - x_m, frame.ball.y - y_m) < tolerance_m
        self.wait_for(seen, timeout_s, f'vision of the ball at ({x_m:.2f}, {y_m:.2f})')

    def wait_stopped(self, timeout_s: float = 3.0, speed_mps: float = 0.02) -> None:
        """Until the robot under test stands still in the ground truth."""
        last = [None]

        def still():
            pose = self.truth_pose(Team.OURS, EVAL_ROBOT_ID)
            previous, last[0] = last[0], (time.monotonic(), pose)
            if previous is None or pose is None or previous[1] is None:
                return False
            dt = max(pose.t_s - previous[1].t_s, 1e-3)
            moved = math.hypot(pose.x_m - previous[1].x_m, pose.y_m - previous[1].y_m)
            return pose.t_s > previous[1].t_s and moved / dt < speed_mps
        self.wait_for(still, timeout_s, 'robot at rest', period_s=0.1)


def _find(frame: VisionFrame, team: Team, robot_id: int) -> Sample | None:
    for robot in frame.robots:
        if robot.team == team and robot.id == robot_id and robot.valid \
                and math.isfinite(robot.x):
            return Sample(stamps.to_s(frame.header.stamp), robot.x, robot.y, robot.heading)
    return None
