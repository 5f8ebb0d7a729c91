"""The match video: camera frames with the monitor's overlay drawn on them, as an animated GIF.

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
from pathlib import Path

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


def write_video(frames: list, path: Path, rate_hz: float) -> bool:
    if not frames:
        return False
    # a full palette per frame keeps the marker and ball colours a person tells robots apart by
    images = [PilImage.fromarray(f).quantize(colors=256, method=PilImage.Quantize.FASTOCTREE)
              for f in frames]
    images[0].save(path, save_all=True, append_images=images[1:],
                   duration=int(1000 / rate_hz), loop=0, optimize=False)
    return True
