"""The match's own rclpy node: follows the referee and the robots, records topics, keeps frames.

It subscribes to what a person watching the match wants to know (referee state, robot status),
records the main topics to MCAP as raw CDR, and keeps decimated camera frames with the latest vision
tracks and commands drawn over them for the match video. It never subscribes to anything on behalf
of the team's nodes.
"""
import threading
import time
from dataclasses import dataclass, field

import cv2
import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import OccupancyGrid
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Image

from roboroos_bringup.match_config import GRID_ROBOT_ID
from roboroos_bringup.recorder import McapRecorder, message_type_name
from roboroos_common import field as geometry
from roboroos_common import topics
from roboroos_common.camera_model import CameraModel
from roboroos_msgs.msg import (
    CommandList,
    PlannerCommand,
    RefereeState,
    RfPacket,
    RobotStatus,
    VisionFrame,
)

_RELIABLE = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
_LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
_MAX_VIDEO_FRAMES = 900


def recorded_topics(robot_count: int, record_images: bool) -> dict[str, tuple[type, QoSProfile]]:
    """Topic -> (message class, QoS) of everything the match records (one robot's grid: five
    would cost the match process 100 more messages a second for one plot)."""
    table = {
        topics.REFEREE_STATE: (RefereeState, _LATCHED),
        topics.GROUND_TRUTH: (VisionFrame, _RELIABLE),
        topics.VISION_FRAME: (VisionFrame, _RELIABLE),
        topics.MAPS_COMMANDS: (CommandList, _RELIABLE),
        topics.MAPS_FIELD: (OccupancyGrid, _RELIABLE),
        topics.DIAGNOSTICS: (DiagnosticArray, _RELIABLE),
    }
    for robot_id in range(robot_count):
        namespace = topics.robot_namespace(robot_id)
        table[f'{namespace}/{topics.RF_PACKET}'] = (RfPacket, _RELIABLE)
        table[f'{namespace}/{topics.ROBOT_STATUS}'] = (RobotStatus, _RELIABLE)
        if robot_id == GRID_ROBOT_ID:
            table[f'{namespace}/{topics.ROBOT_GRID}'] = (OccupancyGrid, _RELIABLE)
    if record_images:
        table[topics.CAMERA_IMAGE] = (Image, _RELIABLE)
    return table


@dataclass
class MatchView:
    """What the match knows right now (updated from the executor thread)."""

    referee: RefereeState | None = None
    status: dict[int, RobotStatus] = field(default_factory=dict)
    status_time: dict[int, float] = field(default_factory=dict)
    vision: VisionFrame | None = None
    commands: CommandList | None = None
    vision_arrivals: list[float] = field(default_factory=list)   # monotonic s, last 2 s
    sim_real_time_factor: float | None = None


class MatchMonitor(Node):
    def __init__(self, recorder: McapRecorder, robot_count: int, record_images: bool,
                 video_rate_hz: float, context=None):
        super().__init__('match_monitor', context=context)
        self.view = MatchView()
        self.video_frames: list[np.ndarray] = []
        self.camera_images_seen = 0
        self._video_period_s = 1.0 / video_rate_hz
        self._next_video_s = 0.0
        self._recorder = recorder
        self._camera = CameraModel()
        self._lock = threading.Lock()
        for topic, (msg_class, qos) in recorded_topics(robot_count, record_images).items():
            recorder.add_topic(topic, message_type_name(msg_class))
            self.create_subscription(msg_class, topic, self._recording_callback(topic, msg_class),
                                     qos, raw=True)
        # raw: only the frames kept for the video are worth turning into Python objects
        self.create_subscription(Image, topics.CAMERA_IMAGE, self._on_image,
                                 QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE),
                                 raw=True)

    def _recording_callback(self, topic: str, msg_class: type):
        def on_raw(data: bytes) -> None:
            now_ns = time.time_ns()
            self._recorder.write(topic, data, now_ns, now_ns)
            if msg_class in (RefereeState, RobotStatus, VisionFrame, CommandList,
                             DiagnosticArray) and topic != topics.GROUND_TRUTH:
                self._update_view(topic, deserialize_message(data, msg_class))
        return on_raw

    def _update_view(self, topic: str, msg) -> None:
        with self._lock:
            if isinstance(msg, RefereeState):
                self.view.referee = msg
            elif isinstance(msg, RobotStatus):
                self.view.status[msg.robot_id] = msg
                self.view.status_time[msg.robot_id] = time.monotonic()
            elif isinstance(msg, VisionFrame):
                self.view.vision = msg
                now = time.monotonic()
                arrivals = self.view.vision_arrivals
                arrivals.append(now)
                while arrivals and now - arrivals[0] > 2.0:
                    arrivals.pop(0)
            elif isinstance(msg, DiagnosticArray):
                for status in msg.status:
                    for entry in status.values:
                        if entry.key == 'real_time_factor':
                            self.view.sim_real_time_factor = float(entry.value)
            elif isinstance(msg, CommandList):
                self.view.commands = msg

    def snapshot(self) -> MatchView:
        with self._lock:
            return MatchView(self.view.referee, dict(self.view.status),
                             dict(self.view.status_time), self.view.vision, self.view.commands,
                             list(self.view.vision_arrivals), self.view.sim_real_time_factor)

    def _on_image(self, data: bytes) -> None:
        self.camera_images_seen += 1
        now = time.monotonic()
        if now < self._next_video_s or len(self.video_frames) >= _MAX_VIDEO_FRAMES:
            return
        self._next_video_s = now + self._video_period_s
        image = deserialize_message(data, Image)
        if image.encoding != 'rgb8' or len(image.data) != image.height * image.width * 3:
            return
        frame = np.frombuffer(image.data, np.uint8).reshape(image.height, image.width, 3).copy()
        view = self.snapshot()
        self.video_frames.append(self._draw_overlay(frame, view))

    def _draw_overlay(self, frame: np.ndarray, view: MatchView) -> np.ndarray:
        scale = 2
        frame = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)

        def pixel(x_m: float, y_m: float) -> tuple[int, int]:
            u, v = self._camera.field_to_pixel(x_m, y_m)
            return int(u * scale), int(v * scale)

        if view.vision is not None:
            for robot in view.vision.robots:
                if not robot.valid:
                    continue
                colour = (255, 255, 255) if robot.team == robot.TEAM_OURS else (255, 255, 0)
                centre = pixel(robot.x, robot.y)
                cv2.circle(frame, centre, 16, colour, 1, cv2.LINE_AA)
                tip = pixel(robot.x + 0.09 * np.cos(robot.heading),
                            robot.y + 0.09 * np.sin(robot.heading))
                cv2.line(frame, centre, tip, colour, 1, cv2.LINE_AA)
                label = f'{robot.id}' if robot.team == robot.TEAM_OURS else f't{robot.id}'
                cv2.putText(frame, label, (centre[0] + 12, centre[1] - 12),
                            cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv2.LINE_AA)
            if view.vision.ball.valid:
                cv2.circle(frame, pixel(view.vision.ball.x, view.vision.ball.y), 8,
                           (255, 60, 0), 1, cv2.LINE_AA)
        if view.commands is not None and view.vision is not None:
            ours = {r.id: r for r in view.vision.robots if r.team == r.TEAM_OURS and r.valid}
            for command in view.commands.commands:
                robot = ours.get(command.robot_id)
                if robot is None:
                    continue
                if command.command == PlannerCommand.GOTO:
                    try:
                        target = geometry.cell_centre(geometry.Cell(int(command.x),
                                                                    int(command.y)))
                    except geometry.OutsideField:
                        continue
                    cv2.line(frame, pixel(robot.x, robot.y), pixel(*target), (200, 200, 200),
                             1, cv2.LINE_AA)
                elif command.command == PlannerCommand.KICK:
                    cv2.arrowedLine(frame, pixel(robot.x, robot.y), pixel(command.x, command.y),
                                    (255, 0, 255), 1, cv2.LINE_AA, tipLength=0.05)
        referee = view.referee
        if referee is not None:
            text = (f'half {referee.half}  {referee.time_left.sec:3d} s  '
                    f'ours {referee.score_ours} : {referee.score_theirs} theirs')
            cv2.putText(frame, text, (8, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255),
                        1, cv2.LINE_AA)
        return frame


class MonitorThread:
    """Spins a MatchMonitor on its own context and thread.

    The monitor takes ~400 messages a second; rclpy's EventsExecutor handles them for about a
    third of the CPU of the SingleThreadedExecutor (docs/results.md, CPU budget). It ignores
    signals, which is fine here: it is spun with timeouts in a daemon thread and the main thread
    handles Ctrl-C and SIGTERM.
    """

    def __init__(self, domain_id: int, recorder: McapRecorder, robot_count: int,
                 record_images: bool, video_rate_hz: float):
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.executor = EventsExecutor(context=self.context)
        self.node = MatchMonitor(recorder, robot_count, record_images, video_rate_hz,
                                 context=self.context)
        self.executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while self.context.ok():
            try:
                self.executor.spin_once(timeout_sec=0.1)
            except Exception:
                if self.context.ok():
                    raise

    def node_names(self) -> set[str]:
        return {ns.rstrip('/') + '/' + name
                for name, ns in self.node.get_node_names_and_namespaces()}

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
        self._thread.join(timeout=2.0)
