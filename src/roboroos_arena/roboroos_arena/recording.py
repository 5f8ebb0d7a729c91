"""The arena's match folder: the messages it publishes recorded as the match's monitor does.

The engine hands every message of a recorded topic (monitor.recorded_topics: the same topics and
types as a match) to ArenaRecording.publish with its simulated time; it is serialised to CDR and
given to monitor.MatchRecording with the message itself (not decoded again), the match's own
per-message work (MCAP with ros2msg schemas, the
view for the video overlay, the camera frames encoded into the MP4). report.write_report then
writes the same summary, score, plots and highlight as scripts/match.py does, from the messages
kept here (`messages`, the same ones the MCAP holds; report.py checks its index counts them).
This module is the only part of the arena that uses rclpy (its CDR serialiser); the engine does
not.
"""
import logging
from pathlib import Path

from rclpy.serialization import serialize_message

from roboroos_bringup.live import SCENE_RATE_HZ, LiveServer, ScenePublisher
from roboroos_bringup.monitor import MatchRecording, recorded_topics
from roboroos_bringup.recorder import McapRecorder, message_type_name
from roboroos_bringup.video import Mp4Writer
from roboroos_common import topics

LOG = logging.getLogger('roboroos.arena')


class ArenaRecording:
    """publish(topic, msg, time_ns) for the engine; close() when the match is over. messages:
    {topic: [(time ns, message)]} of the recorded topics, for the report."""

    def __init__(self, path: Path, robot_count: int, record_images: bool,
                 video: Mp4Writer | None, record_scene: bool = True,
                 server: LiveServer | None = None):
        self.recorder = McapRecorder(path)
        scene = (ScenePublisher(self.recorder if record_scene else None, server, SCENE_RATE_HZ)
                 if record_scene or server is not None else None)
        self.recording = MatchRecording(self.recorder, video, self._log_error, scene)
        self._topics = recorded_topics(robot_count, record_images)
        self._last_serialised: tuple = (None, b'')
        self.messages: dict[str, list[tuple[int, object]]] = {}
        for topic, (msg_class, _) in self._topics.items():
            self.recorder.add_topic(topic, message_type_name(msg_class))

    def publish(self, topic: str, msg, time_ns: int) -> None:
        if topic == topics.CAMERA_IMAGE:
            self.recording.on_image(lambda: msg, time_ns, time_ns * 1e-9)
        entry = self._topics.get(topic)
        if entry is not None:
            self.recording.on_message(topic, entry[0], self._serialised(msg), time_ns,
                                      time_ns * 1e-9, msg)
            self.messages.setdefault(topic, []).append((time_ns, msg))

    def _serialised(self, msg) -> bytes:
        """msg's CDR; the same object published again straight after (an RF packet goes to
        each receiver's topic in turn) is serialised once."""
        if self._last_serialised[0] is not msg:
            self._last_serialised = (msg, serialize_message(msg))
        return self._last_serialised[1]

    def close(self) -> None:
        self.recorder.close()

    @staticmethod
    def _log_error(message: str) -> None:
        LOG.warning(message)
