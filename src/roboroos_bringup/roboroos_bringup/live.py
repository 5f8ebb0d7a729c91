"""Where the scene goes: the Foxglove WebSocket live view and the match's MCAP (no ROS).

LiveServer serves Foxglove's WebSocket protocol (subprotocol foxglove.sdk.v1, foxglove-sdk) on
127.0.0.1; Foxglove connects to ws://127.0.0.1:<port> (README, "Watching a match").
ScenePublisher takes what scene.py builds, encodes each message once, and writes it to the MCAP
recorder beside the ROS topics and to the live view's channels. Both are cheap when unused: a
live channel with no subscriber costs nothing, and the camera image is JPEG-encoded only while a
client subscribes to it.

Channels (the same topics in the live view and the MCAP; docs/foxglove_layout.json shows them):
    /live/scene    foxglove.SceneUpdate   field, robots, compensated poses, ball, commands
    /live/grid     foxglove.Grid          GRID_ROBOT_ID's flood fill (0..99, obstacle 100)
    /live/referee  JSON                   stage, half, time left, score, last event
    /live/rates    JSON                   loop rates and frame ages per robot, vision rate
    /live/camera   foxglove.CompressedImage  the camera view with the overlay (live view only)
"""
import json
import logging

import cv2
import foxglove
import numpy as np
from foxglove import messages as fm

from roboroos_bringup.recorder import McapRecorder
from roboroos_bringup.scene import timestamp

LOG = logging.getLogger('roboroos.live')
DEFAULT_PORT = 8765
HOST = '127.0.0.1'
SCENE_TOPIC = '/live/scene'
GRID_TOPIC = '/live/grid'
REFEREE_TOPIC = '/live/referee'
RATES_TOPIC = '/live/rates'
CAMERA_TOPIC = '/live/camera'
SCENE_RATE_HZ = 10.0       # scene, grid, referee and rates messages a second
CAMERA_RATE_HZ = 5.0       # JPEG frames a second to a subscribed live view
JPEG_QUALITY = 80
_JSON_SCHEMA = json.dumps({'type': 'object'}).encode()


class LivePortBusy(RuntimeError):
    """The live view's port is taken (another match?); the message names it."""


class LiveServer:
    """A Foxglove WebSocket server on HOST:port (0: any free port), with its own context so
    two in one process (tests) do not share channels. stop() frees the port."""

    def __init__(self, port: int = DEFAULT_PORT, name: str = 'roboroos match'):
        self.context = foxglove.Context()
        try:
            self._server = foxglove.start_server(name=name, host=HOST, port=port,
                                                 context=self.context)
        except RuntimeError as error:
            raise LivePortBusy(f'{HOST}:{port}: {error}') from error
        self.port = self._server.port

    @property
    def url(self) -> str:
        return f'ws://{HOST}:{self.port}'

    def stop(self) -> None:
        self._server.stop()


def start_live_server(port: int | None) -> LiveServer:
    """The live view on port, or on DEFAULT_PORT when port is None; a busy default port falls
    back to a free one (two matches on one machine), a busy chosen one raises LivePortBusy."""
    if port is not None:
        return LiveServer(port)
    try:
        return LiveServer(DEFAULT_PORT)
    except LivePortBusy as error:
        LOG.warning('live view: %s; serving on a free port instead', error)
        return LiveServer(0)


def _protobuf_schema(message_class) -> foxglove.Schema:
    schema = message_class.get_schema()
    return foxglove.Schema(name=schema.name, encoding=schema.encoding, data=schema.data)


class ScenePublisher:
    """Each scene message to the MCAP (recorder, None: not recorded) and the live view (server,
    None: none), encoded once. wants() paces the scene at rate_hz on the caller's clock."""

    def __init__(self, recorder: McapRecorder | None, server: LiveServer | None,
                 rate_hz: float):
        self._recorder = recorder
        self._period_s = 1.0 / rate_hz
        self._next_s: float | None = None
        self._next_camera_s: float | None = None
        self.scenes_published = 0
        protobuf = {SCENE_TOPIC: _protobuf_schema(fm.SceneUpdate),
                    GRID_TOPIC: _protobuf_schema(fm.Grid)}
        if recorder is not None:
            for topic, schema in protobuf.items():
                recorder.add_channel(topic, schema.name, 'protobuf', schema.data, 'protobuf')
            for topic in (REFEREE_TOPIC, RATES_TOPIC):
                recorder.add_channel(topic, topic.rsplit('/', 1)[1], 'jsonschema', _JSON_SCHEMA,
                                     'json')
        self._live = {}
        if server is not None:
            protobuf[CAMERA_TOPIC] = _protobuf_schema(fm.CompressedImage)
            for topic, schema in protobuf.items():
                self._live[topic] = foxglove.Channel(topic, schema=schema,
                                                     message_encoding='protobuf',
                                                     context=server.context)
            for topic in (REFEREE_TOPIC, RATES_TOPIC):
                self._live[topic] = foxglove.Channel(topic, schema={'type': 'object'},
                                                     context=server.context)

    def wants(self, now_s: float) -> bool:
        """Whether a scene is due at now_s (s)."""
        if self._next_s is not None and now_s < self._next_s:
            return False
        self._next_s = now_s + self._period_s
        return True

    def publish(self, topic: str, message, time_ns: int) -> None:
        """One message (a foxglove.messages object, or a dict on a JSON topic) at time_ns."""
        data = (json.dumps(message).encode() if isinstance(message, dict)
                else message.encode())
        if self._recorder is not None:
            self._recorder.write(topic, data, time_ns, time_ns)
        channel = self._live.get(topic)
        if channel is not None and channel.has_sinks():
            channel.log(data, log_time=time_ns)
        if topic == SCENE_TOPIC:
            self.scenes_published += 1

    def camera_wanted(self, now_s: float) -> bool:
        """Whether a live client subscribes to the camera and a frame is due at now_s (s)."""
        channel = self._live.get(CAMERA_TOPIC)
        if channel is None or not channel.has_sinks():
            return False
        if self._next_camera_s is not None and now_s < self._next_camera_s:
            return False
        self._next_camera_s = now_s + 1.0 / CAMERA_RATE_HZ
        return True

    def publish_camera(self, frame_rgb: np.ndarray, time_ns: int) -> None:
        """The overlay frame as a JPEG to the live view."""
        ok, jpeg = cv2.imencode('.jpg', cv2.cvtColor(frame_rgb, cv2.COLOR_RGB2BGR),
                                [cv2.IMWRITE_JPEG_QUALITY, JPEG_QUALITY])
        if ok:
            image = fm.CompressedImage(timestamp=timestamp(time_ns), frame_id='camera',
                                       data=jpeg.tobytes(), format='jpeg')
            self._live[CAMERA_TOPIC].log(image.encode(), log_time=time_ns)
