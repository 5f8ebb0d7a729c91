"""The match's own rclpy node: follows the referee and the robots, records topics and the video.

It subscribes to what a person watching the match wants to know (referee state, robot status),
records the main topics to MCAP as raw CDR, and encodes the camera frames with the latest vision
tracks and commands drawn over them into the match video (video.Mp4Writer). It never subscribes
to anything on behalf of the team's nodes. MatchRecording does the work on each message without
the node: a message it cannot handle (anyone can publish on the graph) is dropped and logged with
its topic, and recording goes on; a failing recorder, or a monitor thread that dies anyway, is
reported by MonitorThread.failure, and match.py ends the match on it with a non-zero exit.
"""
import logging
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import rclpy
from diagnostic_msgs.msg import DiagnosticArray
from nav_msgs.msg import OccupancyGrid
from rclpy.experimental import EventsExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import Image

from roboroos_bringup import live, scene, video
from roboroos_bringup.live import ScenePublisher
from roboroos_bringup.match_config import GRID_ROBOT_ID
from roboroos_bringup.recorder import McapRecorder, message_type_name
from roboroos_common import topics
from roboroos_common.camera_model import CameraModel
from roboroos_common.spin_thread import SpinThread
from roboroos_common.vocabulary import CommandKind, RobotPose, Stage, Team
from roboroos_msgs.msg import (
    CommandList,
    RefereeState,
    RfPacket,
    RobotStatus,
    VisionFrame,
)

_RELIABLE = QoSProfile(depth=50, reliability=ReliabilityPolicy.RELIABLE)
_LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)
_VIEWED = (RefereeState, RobotStatus, VisionFrame, CommandList, DiagnosticArray)
VISION_SILENCE_S = 1.0     # no frame for this long: vision is silent
_GRID_TOPIC = f'{topics.robot_namespace(GRID_ROBOT_ID)}/{topics.ROBOT_GRID}'   # the live grid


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
    grid: OccupancyGrid | None = None          # GRID_ROBOT_ID's, when the scene is published
    heard_s: dict[str, float] = field(default_factory=dict)   # topic -> last arrival, monotonic s


class MatchRecording:
    """What the monitor does with each message, without the node (tests drive it directly):
    record it, keep the view up to date, encode camera frames with the overlay into the video
    (None: no video), publish the Foxglove scene at its pace on vision frames (scene.py through
    a live.ScenePublisher: the MCAP's scene channels and the live view; None: none), and note
    when the first goal was scored (first_goal_s, on now_s's clock, for the video's highlight).

    A message whose handling raises is dropped and reported through on_error with its topic
    (anyone can publish on the graph); recording goes on with the next one. Only a failing
    recorder is fatal: failure says why, and the match ends (match.py).
    """

    def __init__(self, recorder: McapRecorder, video: video.Mp4Writer | None,
                 on_error: Callable[[str], None], scene: ScenePublisher | None = None):
        self.view = MatchView()
        self.video = video
        self.scene = scene
        self.camera_images_seen = 0
        self.dropped_messages = 0
        self.first_goal_s: float | None = None
        self.failure: str | None = None
        self._recorder = recorder
        self._on_error = on_error
        self._camera = CameraModel()
        self._lock = threading.Lock()

    def on_message(self, topic: str, msg_class: type, data: bytes, now_ns: int,
                   now_s: float, msg=None) -> None:
        """Record one raw (CDR) message at wall time now_ns; update the view (monotonic now_s).
        msg: the message data holds, when the caller has it (the arena), so it is not decoded
        again (22 us a message, 0.65 s of a 2 x 60 s arena match)."""
        if self.failure is not None:
            return
        self.view.heard_s[topic] = now_s      # one dict store (atomic): no lock (hang_watch.py)
        try:
            self._recorder.write(topic, data, now_ns, now_ns)
        except Exception as error:  # noqa: BLE001 - no recording: the match must end, say why
            self.failure = f'recorder failed on {topic}: {type(error).__name__}: {error}'
            self._on_error(self.failure)
            return
        def decoded():
            return deserialize_message(data, msg_class) if msg is None else msg
        if msg_class in _VIEWED and topic != topics.GROUND_TRUTH:
            self._guarded(topic, lambda: self._update_view(decoded(), now_s))
        elif topic == _GRID_TOPIC and self.scene is not None:
            self._guarded(topic, lambda: self._keep_grid(decoded()))
        if (msg_class is VisionFrame and topic == topics.VISION_FRAME and self.scene is not None
                and self.scene.wants(now_s)):
            self._guarded(live.SCENE_TOPIC, lambda: self._publish_scene(now_ns, now_s))

    def _keep_grid(self, grid: OccupancyGrid) -> None:
        with self._lock:
            self.view.grid = grid

    def _publish_scene(self, now_ns: int, now_s: float) -> None:
        """The scene, the grid, the referee and the rates of the view now (scene.py)."""
        view = self.snapshot()
        self.scene.publish(live.SCENE_TOPIC, scene.build_scene(scene_state(view), now_ns),
                           now_ns)
        if view.grid is not None:
            grid = scene.grid_message(view.grid.data, now_ns)
            if grid is not None:
                self.scene.publish(live.GRID_TOPIC, grid, now_ns)
        if view.referee is not None:
            referee = view.referee
            self.scene.publish(live.REFEREE_TOPIC, scene.referee_series(
                stage_name(referee.stage), int(referee.half),
                referee.time_left.sec + referee.time_left.nanosec * 1e-9,
                int(referee.score_ours), int(referee.score_theirs), referee.last_event), now_ns)
        self.scene.publish(live.RATES_TOPIC, scene.rates_series(
            {robot_id: (float(s.cognitive_rate_hz), float(s.schema_rate_hz), float(s.frame_age))
             for robot_id, s in view.status.items()},
            vision_rate_hz(view.vision_arrivals, now_s), view.sim_real_time_factor), now_ns)

    def on_image(self, read: Callable[[], Image], now_ns: int, now_s: float) -> None:
        """One camera Image (at wall time now_ns, monotonic now_s), counted; the frames the
        video wants are encoded with the overlay drawn. read() gives the Image, asked only for
        a frame that is kept (the monitor decodes its raw CDR only then)."""
        self.camera_images_seen += 1
        self.view.heard_s[topics.CAMERA_IMAGE] = now_s
        if self.video is None or not self.video.wants(now_s):
            return
        self._guarded(topics.CAMERA_IMAGE, lambda: self._keep_frame(read(), now_s, now_ns))

    def close_video(self) -> tuple[Path | None, float | None]:
        """Close the video: (its file, None when it has no frame; the first goal in seconds
        from the video's start, None without a goal)."""
        if self.video is None or not self.video.close():
            return None, None
        if self.first_goal_s is None:
            return self.video.path, None
        return self.video.path, max(0.0, self.first_goal_s - self.video.start_s)

    def _guarded(self, topic: str, handle: Callable[[], None]) -> None:
        try:
            handle()
        except Exception as error:  # noqa: BLE001 - one bad message must not stop the match
            self.dropped_messages += 1
            self._on_error(f'{topic}: message dropped ({self.dropped_messages} so far): '
                           f'{type(error).__name__}: {error}')

    def _keep_frame(self, image: Image, now_s: float, now_ns: int) -> None:
        if (image.encoding != 'rgb8' or (image.width, image.height) != (
                self._camera.width_px, self._camera.height_px)
                or len(image.data) != image.height * image.width * 3):
            return                          # the video's frames all have the camera's size
        # read-only over the message's bytes: draw_overlay draws on its scaled copy
        frame = np.frombuffer(image.data, np.uint8).reshape(image.height, image.width, 3)
        robots, ball_xy_m, commands, text = overlay_inputs(self.snapshot())
        frame = video.draw_overlay(frame, self._camera, robots, ball_xy_m, commands, text)
        self.video.add(frame, now_s)
        if self.scene is not None and self.scene.camera_wanted(now_s):
            self.scene.publish_camera(frame, now_ns)

    def _update_view(self, msg, now_s: float) -> None:
        with self._lock:
            if isinstance(msg, RefereeState):
                self.view.referee = msg
                if self.first_goal_s is None and msg.score_ours + msg.score_theirs > 0:
                    self.first_goal_s = now_s
            elif isinstance(msg, RobotStatus):
                self.view.status[msg.robot_id] = msg
                self.view.status_time[msg.robot_id] = now_s
            elif isinstance(msg, VisionFrame):
                self.view.vision = msg
                arrivals = self.view.vision_arrivals
                arrivals.append(now_s)
                while arrivals and now_s - arrivals[0] > 2.0:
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
                             list(self.view.vision_arrivals), self.view.sim_real_time_factor,
                             self.view.grid, dict(self.view.heard_s))


class MatchMonitor(Node):
    """The node around a MatchRecording: one raw subscription per recorded topic, the camera."""

    def __init__(self, recorder: McapRecorder, robot_count: int, record_images: bool,
                 video: video.Mp4Writer | None, scene: ScenePublisher | None = None,
                 context=None):
        super().__init__('match_monitor', context=context)
        self.recording = MatchRecording(recorder, video, self._log_error, scene)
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
            self.recording.on_message(topic, msg_class, data, time.time_ns(), time.monotonic())
        return on_raw

    def _on_image(self, data: bytes) -> None:
        self.recording.on_image(lambda: deserialize_message(data, Image), time.time_ns(),
                                time.monotonic())

    def _log_error(self, message: str) -> None:
        self.get_logger().warning(message, throttle_duration_sec=1.0)

    def snapshot(self) -> MatchView:
        return self.recording.snapshot()


def stage_name(stage: int) -> str:
    """The Stage's name, or the number itself for a value that is no Stage (a referee we do not
    know must not stop the match)."""
    try:
        return Stage(stage).name
    except ValueError:
        return str(stage)


def vision_rate_hz(arrivals: list[float], now_s: float) -> float | None:
    """Vision frames a second over the arrivals (monotonic s) of the last 2 s; 0 when silent
    for a second, None before two frames."""
    if len(arrivals) < 2:
        return None
    if now_s - arrivals[-1] > VISION_SILENCE_S:
        return 0.0
    span_s = arrivals[-1] - arrivals[0]
    return (len(arrivals) - 1) / span_s if span_s > 0 else None


def scene_state(view: MatchView) -> scene.SceneState:
    """What scene.build_scene draws, from the messages in the view: every vision track (the
    last prediction of one not seen), our robots' compensated poses, the ball, the commands."""
    tracks, ball_xy_m, compensated = [], None, {}
    if view.vision is not None:
        tracks = [scene.Track(Team.OURS if r.team == r.TEAM_OURS else Team.THEIRS, int(r.id),
                              float(r.x), float(r.y), float(r.heading), bool(r.valid))
                  for r in view.vision.robots]
        if view.vision.ball.valid:
            ball_xy_m = (float(view.vision.ball.x), float(view.vision.ball.y))
    for robot_id, status in view.status.items():
        pose = status.compensated_pose
        compensated[robot_id] = (float(pose.x), float(pose.y), float(pose.theta))
    _, _, commands, _ = overlay_inputs(view)
    return scene.SceneState(tracks, ball_xy_m, commands, compensated)


def overlay_inputs(view: MatchView) -> tuple[list[RobotPose], tuple[float, float] | None,
                                             list[video.OverlayCommand], str | None]:
    """What video.draw_overlay draws, from the messages in the view (valid tracks only)."""
    robots, ball_xy_m, commands, text = [], None, [], None
    if view.vision is not None:
        robots = [RobotPose(Team.OURS if r.team == r.TEAM_OURS else Team.THEIRS, int(r.id),
                            float(r.x), float(r.y), float(r.heading))
                  for r in view.vision.robots if r.valid]
        if view.vision.ball.valid:
            ball_xy_m = (float(view.vision.ball.x), float(view.vision.ball.y))
    if view.commands is not None:
        for command in view.commands.commands:
            try:
                kind = CommandKind(command.command)
            except ValueError:
                continue                      # no command we draw
            commands.append(video.OverlayCommand(int(command.robot_id), kind,
                                                 float(command.x), float(command.y)))
    referee = view.referee
    if referee is not None:
        text = (f'half {referee.half}  {referee.time_left.sec:3d} s  '
                f'ours {referee.score_ours} : {referee.score_theirs} theirs')
    return robots, ball_xy_m, commands, text


class MonitorThread:
    """Spins a MatchMonitor on its own context and thread.

    The monitor takes ~400 messages a second; rclpy's EventsExecutor handles them for about a
    third of the CPU of the SingleThreadedExecutor (docs/results.md, CPU budget). It ignores
    signals, which is fine here: it is spun with timeouts in a daemon thread and the main thread
    handles Ctrl-C and SIGTERM.
    """

    def __init__(self, domain_id: int, recorder: McapRecorder, robot_count: int,
                 record_images: bool, video: video.Mp4Writer | None,
                 scene: ScenePublisher | None = None):
        self.context = rclpy.context.Context()
        rclpy.init(context=self.context, domain_id=domain_id)
        self.executor = EventsExecutor(context=self.context)
        self.node = MatchMonitor(recorder, robot_count, record_images, video, scene,
                                 context=self.context)
        self.executor.add_node(self.node)
        self._died: str | None = None
        self._spinner = SpinThread(self.context, self.executor, self.node, timeout_s=0.1,
                                   on_error=self._record_death, name='match_monitor')

    def _record_death(self, error: Exception) -> bool:
        """Say why the recording stopped, and stop."""
        self._died = f'monitor thread died: {type(error).__name__}: {error}'
        logging.getLogger('roboroos.match').error(self._died, exc_info=error)
        return False

    @property
    def failure(self) -> str | None:
        """Why recording stopped before close() (the thread died, the recorder failed), or None."""
        if self._died is not None:
            return self._died
        if self.node.recording.failure is not None:
            return self.node.recording.failure
        if self._spinner.ended:
            return 'monitor thread ended'
        return None

    def node_names(self) -> set[str]:
        return {ns.rstrip('/') + '/' + name
                for name, ns in self.node.get_node_names_and_namespaces()}

    def close(self) -> None:
        self._spinner.close()
