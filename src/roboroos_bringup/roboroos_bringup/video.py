"""The match video: camera frames with the monitor's overlay drawn on them, as an H.264 MP4
(PyAV, whose wheel carries ffmpeg), and a short GIF highlight around the first goal cut from it.

The overlay (monitor.py draws it on each kept frame) marks the latest vision tracks (a circle and
a heading tick per robot, the ball), each of our robots' MAPS command (a line to a GOTO cell's
centre, an arrow to a KICK target) and the referee's clock and score. Field frame in metres,
turned into image pixels by roboroos_common.camera_model.CameraModel, scaled up by scale.

Every value comes from a message on the graph, which anyone can publish: a point that is not
finite or lies absurdly far off the image (inf, nan, 1e308 in a /vision/frame or a
/maps/commands) is skipped, never drawn, so no message can raise here and stop the video.
"""
import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import av
import cv2
import numpy as np
from PIL import Image as PilImage

from roboroos_common import field as geometry
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import CommandKind, RobotPose, Team

HEADING_TICK_M = 0.09
# points up to one image size beyond each edge are still drawn (a line leaving the image is
# clipped by OpenCV); farther is no place on or near the table
OFF_IMAGE_RATIO = 1.0
# H.264 quality (lower is better, 23 is libx264's default) and speed: the camera view is flat
# colour, so crf 30 keeps markers and text sharp. The preset is the encoder's fastest: on the
# match's 752x434 frames 1.2 ms a frame (28 kB/s) against veryfast's 3.8 ms (15 kB/s), which
# cost the match process 10 % of a core (docs/results.md, CPU budget). No tune: 'animation'
# adds two B-frames to ultrafast's none, 1.25 against 1.08 ms a frame for 27 against 35 kB/s
# (500 frames of a match, 2026-12-24)
VIDEO_NAME = 'camera.mp4'
MP4_CRF = 30
MP4_PRESET = 'ultrafast'
_MILLISECOND = Fraction(1, 1000)
# the highlight GIF: this long before and after the first goal (s), at this rate (Hz)
HIGHLIGHT_BEFORE_S = 6.0
HIGHLIGHT_AFTER_S = 3.0
HIGHLIGHT_RATE_HZ = 10.0
_OURS_RGB = (255, 255, 255)
_THEIRS_RGB = (255, 255, 0)


@dataclass(frozen=True)
class OverlayCommand:
    """One MAPS command as the message carries it: x, y are a GOTO's cell column and row, a
    KICK's target (m)."""

    robot_id: int
    kind: CommandKind
    x: float
    y: float


def overlay_pixel(camera: CameraModel, x_m: float, y_m: float,
                  scale: int) -> tuple[int, int] | None:
    """Integer pixel (u, v) of a field point in the scaled frame, or None when the point is not
    finite or more than OFF_IMAGE_RATIO image sizes off the image."""
    if not (math.isfinite(x_m) and math.isfinite(y_m)):
        return None
    u_px, v_px = camera.field_to_pixel(x_m, y_m)
    width, height = camera.width_px, camera.height_px
    if not (-OFF_IMAGE_RATIO * width <= u_px <= (1 + OFF_IMAGE_RATIO) * width
            and -OFF_IMAGE_RATIO * height <= v_px <= (1 + OFF_IMAGE_RATIO) * height):
        return None                         # also catches an overflow to inf in the division
    return int(u_px * scale), int(v_px * scale)


def command_target_m(command: OverlayCommand) -> tuple[float, float] | None:
    """Where a command sends its robot (m): a GOTO's cell centre, a KICK's target; None for
    other commands and for a cell that is not on the grid."""
    if command.kind == CommandKind.KICK:
        return command.x, command.y
    if command.kind != CommandKind.GOTO:
        return None
    if not (math.isfinite(command.x) and math.isfinite(command.y)):
        return None
    try:
        return geometry.cell_centre(geometry.Cell(int(command.x), int(command.y)))
    except geometry.OutsideField:
        return None


def draw_overlay(frame: np.ndarray, camera: CameraModel, robots: Sequence[RobotPose],
                 ball_xy_m: tuple[float, float] | None, commands: Sequence[OverlayCommand],
                 text: str | None, scale: int = 2) -> np.ndarray:
    """The frame (rgb8, the camera's size) scaled up by scale with the overlay drawn on it.

    Args:
        robots: the valid vision tracks.
        ball_xy_m: the ball's position (m), None when vision has no ball.
        commands: the latest MAPS commands; drawn only for robots in robots of our team.
        text: the top line (referee clock and score), None for none.
    """
    frame = cv2.resize(frame, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)

    def pixel(x_m: float, y_m: float) -> tuple[int, int] | None:
        return overlay_pixel(camera, x_m, y_m, scale)

    ours = {}
    for robot in robots:
        centre = pixel(robot.x_m, robot.y_m)
        if centre is None:
            continue
        colour = _OURS_RGB if robot.team == Team.OURS else _THEIRS_RGB
        if robot.team == Team.OURS:
            ours[robot.robot_id] = centre
        cv2.circle(frame, centre, 16, colour, 1, cv2.LINE_AA)
        if math.isfinite(robot.heading_rad):
            tip = pixel(robot.x_m + HEADING_TICK_M * math.cos(robot.heading_rad),
                        robot.y_m + HEADING_TICK_M * math.sin(robot.heading_rad))
            if tip is not None:
                cv2.line(frame, centre, tip, colour, 1, cv2.LINE_AA)
        label = f'{robot.robot_id}' if robot.team == Team.OURS else f't{robot.robot_id}'
        cv2.putText(frame, label, (centre[0] + 12, centre[1] - 12),
                    cv2.FONT_HERSHEY_SIMPLEX, 0.4, colour, 1, cv2.LINE_AA)
    if ball_xy_m is not None:
        ball = pixel(*ball_xy_m)
        if ball is not None:
            cv2.circle(frame, ball, 8, (255, 60, 0), 1, cv2.LINE_AA)
    for command in commands:
        start = ours.get(command.robot_id)
        target = command_target_m(command)
        end = None if target is None else pixel(*target)
        if start is None or end is None:
            continue
        if command.kind == CommandKind.GOTO:
            cv2.line(frame, start, end, (200, 200, 200), 1, cv2.LINE_AA)
        else:
            cv2.arrowedLine(frame, start, end, (255, 0, 255), 1, cv2.LINE_AA, tipLength=0.05)
    if text is not None:
        cv2.putText(frame, text, (8, 16), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (255, 255, 255),
                    1, cv2.LINE_AA)
    return frame


class Mp4Writer:
    """Overlay frames encoded to H.264 in an MP4 file as they come, none kept in memory.

    Frames are timed by when they were kept (now_s: the monitor's monotonic clock, the arena's
    simulated one), in milliseconds from the first, so the video plays at the pace the camera
    delivered; wants() keeps at most rate_hz of them (a frame up to JITTER_S early still counts,
    so a 25 Hz camera delivering with jitter loses none at rate_hz 25). The file is opened at the
    first frame (its size sets the video's) and is playable once close() returned.
    """

    JITTER_S = 0.015

    def __init__(self, path: Path, rate_hz: float, crf: int = MP4_CRF):
        self.path = Path(path)
        self.frame_count = 0
        self.start_s: float | None = None      # now_s of the first frame
        self._period_s = 1.0 / rate_hz
        self._rate_hz = rate_hz
        self._crf = crf
        self._next_s: float | None = None     # when the next frame is due
        self._last_pts_ms = -1
        self._container = None
        self._stream = None
        self._closed = False

    def wants(self, now_s: float) -> bool:
        """Whether a frame at now_s (s) is kept: at most rate_hz of them a second."""
        return not self._closed and (self._next_s is None
                                     or now_s >= self._next_s - self.JITTER_S)

    def add(self, frame: np.ndarray, now_s: float) -> None:
        """Encode one rgb8 frame (even width and height, every frame the first's size)."""
        if self._container is None:
            self._open(frame.shape[1], frame.shape[0])
            self.start_s = now_s
        # on the rate's grid, or a period after this frame if it came late by a period or more
        behind = self._next_s is None or now_s - self._next_s >= self._period_s
        self._next_s = (now_s if behind else self._next_s) + self._period_s
        pts_ms = max(int(round((now_s - self.start_s) * 1000.0)), self._last_pts_ms + 1)
        self._last_pts_ms = pts_ms
        # RGB to the encoder's yuv420p by OpenCV (BT.601, 0.16 ms a 752x434 frame) rather than
        # by PyAV's swscale inside encode (0.5 ms): the decoded colours are as close to the
        # frame's either way (mean error 2.1-2.5 of 255 per channel, measured). The frame
        # wraps that array without a copy (from_ndarray copies it: 0.15 ms of 752x434);
        # libx264 copies the picture into its own buffers in encode()
        video_frame = av.VideoFrame.from_numpy_buffer(
            cv2.cvtColor(frame, cv2.COLOR_RGB2YUV_I420), format='yuv420p')
        video_frame.pts = pts_ms
        video_frame.time_base = _MILLISECOND
        self._container.mux(self._stream.encode(video_frame))
        self.frame_count += 1

    def _open(self, width_px: int, height_px: int) -> None:
        self._container = av.open(str(self.path), mode='w')
        self._stream = self._container.add_stream(
            'libx264', rate=round(self._rate_hz),
            options={'crf': str(self._crf), 'preset': MP4_PRESET,
                     'threads': '1'})   # one thread: the cost stays on the monitor's core
        self._stream.width, self._stream.height = width_px, height_px
        self._stream.pix_fmt = 'yuv420p'
        self._stream.time_base = _MILLISECOND
        self._stream.codec_context.time_base = _MILLISECOND

    def close(self) -> bool:
        """Flush the encoder and close the file; False when no frame came (no file)."""
        if self._closed:
            return self.frame_count > 0
        self._closed = True
        if self._container is None:
            return False
        self._container.mux(self._stream.encode(None))
        self._container.close()
        return True


def read_frames(path: Path, from_s: float = 0.0, to_s: float = math.inf):
    """(time s from the video's start, rgb8 frame) of an MP4 between from_s and to_s."""
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        for frame in container.decode(stream):
            at_s = float(frame.pts * stream.time_base)
            if at_s > to_s:
                break
            if at_s >= from_s:
                yield at_s, frame.to_ndarray(format='rgb24')


def write_highlight_gif(mp4_path: Path, gif_path: Path, centre_s: float,
                        before_s: float = HIGHLIGHT_BEFORE_S, after_s: float = HIGHLIGHT_AFTER_S,
                        rate_hz: float = HIGHLIGHT_RATE_HZ) -> int:
    """A short animated GIF of the MP4 around centre_s (s from its start, the first goal),
    at rate_hz and half the video's size; returns the frames written (0: none, no file)."""
    images, next_s = [], centre_s - before_s
    for at_s, frame in read_frames(mp4_path, centre_s - before_s, centre_s + after_s):
        if at_s < next_s - 1e-3:
            continue
        next_s += 1.0 / rate_hz
        small = cv2.resize(frame, (frame.shape[1] // 2, frame.shape[0] // 2),
                           interpolation=cv2.INTER_AREA)
        # a full palette per frame keeps the marker and ball colours apart
        images.append(PilImage.fromarray(small).quantize(
            colors=256, method=PilImage.Quantize.FASTOCTREE))
    if images:
        images[0].save(gif_path, save_all=True, append_images=images[1:],
                       duration=int(1000 / rate_hz), loop=0, optimize=False)
    return len(images)
