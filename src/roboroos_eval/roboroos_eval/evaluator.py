"""The evaluation process's own part, whichever engine runs the team (no rclpy).

It plays MAPS: for every vision frame the CommandList a planner would send, with the
evaluation's command for robot EVAL_ROBOT_ID and HALT for the others, so the robot gets its
commands through the same RF channel as in a match. It records what metrics.py measures: the
ground-truth trails, the robot's statuses and the packets delivered to it. graph.EvalNode feeds
it from its subscriptions (callbacks on the spinner thread, hence the lock); arena_graph.EvalArena
from the arena's publish and command_source (one thread).
"""
import threading
from dataclasses import dataclass, field

from roboroos_common import field as geometry
from roboroos_common import stamps
from roboroos_common.vocabulary import Team
from roboroos_msgs.msg import CommandList, PlannerCommand, RfPacket, RobotStatus, VisionFrame

from .metrics import BallSample, Sample
from .scenarios import EVAL_ROBOT_ID


class EvalError(RuntimeError):
    """The engine did not come up or a step did not happen in time; the message says which."""


@dataclass
class Recording:
    """What one trial saw: ground-truth trails, the robot's statuses, command packets."""

    robots: dict[tuple[Team, int], list[Sample]] = field(default_factory=dict)
    ball: list[BallSample] = field(default_factory=list)
    statuses: list[RobotStatus] = field(default_factory=list)
    packets: list[tuple[float, RfPacket]] = field(default_factory=list)  # (delivery s, msg)


class Evaluator:
    """Plays MAPS for the robot under test; records ground truth, status and packets."""

    def __init__(self):
        self._lock = threading.Lock()
        self.command = PlannerCommand(robot_id=EVAL_ROBOT_ID, command=PlannerCommand.HALT)
        self.recording: Recording | None = None
        self.latest_truth: VisionFrame | None = None
        self.latest_vision: VisionFrame | None = None
        self.latest_status: RobotStatus | None = None
        self.vision_frames = 0      # received so far: how fast the engine runs vision

    def on_vision(self, frame: VisionFrame) -> CommandList:
        """A vision frame arrived: the command list MAPS would answer it with."""
        self.latest_vision = frame
        self.vision_frames += 1
        msg = CommandList()
        msg.header = frame.header
        msg.frame_number = frame.frame_number
        msg.commands = [self.command if robot_id == EVAL_ROBOT_ID else
                        PlannerCommand(robot_id=robot_id, command=PlannerCommand.HALT)
                        for robot_id in range(geometry.TEAM_SIZE)]
        return msg

    def on_truth(self, frame: VisionFrame) -> None:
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

    def on_status(self, status: RobotStatus) -> None:
        self.latest_status = status
        with self._lock:
            if self.recording is not None:
                self.recording.statuses.append(status)

    def on_packet(self, packet: RfPacket) -> None:
        with self._lock:
            if self.recording is not None:
                self.recording.packets.append((stamps.to_s(packet.header.stamp), packet))

    def start_recording(self) -> None:
        with self._lock:
            self.recording = Recording()

    def stop_recording(self) -> Recording:
        with self._lock:
            recording, self.recording = self.recording, None
        return recording
