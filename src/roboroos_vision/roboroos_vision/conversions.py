"""Messages <-> vision core types: sensor_msgs/Image in, roboroos_msgs/VisionFrame out.

The only module of roboroos_vision that imports both the core and the messages. Teams are
vocabulary.Team, whose values are the message team codes.
"""
import math

import numpy as np
from sensor_msgs.msg import Image

from roboroos_common import robot_hardware, stamps
from roboroos_msgs.msg import BallObservation, RobotObservation, TrackEvent, VisionFrame
from roboroos_vision import tracker

EVENT_CODE = {
    tracker.NEW_TRACK: TrackEvent.NEW_TRACK,
    tracker.LOST_TRACK: TrackEvent.LOST_TRACK,
    tracker.SUSPECTED_SWAP: TrackEvent.SUSPECTED_SWAP,
    tracker.SWAP_RECOVERED: TrackEvent.SWAP_RECOVERED,
}


def image_to_array(msg: Image, width_px: int, height_px: int) -> np.ndarray:
    """The (H, W, 3) uint8 RGB pixels of an rgb8 image of the expected size.

    Raises:
        tracker.BadImage: wrong encoding, size, step or data length (the message names it).
    """
    if msg.encoding != 'rgb8':
        raise tracker.BadImage(f"encoding {msg.encoding!r}, expected 'rgb8'")
    if msg.width != width_px or msg.height != height_px:
        raise tracker.BadImage(f'size {msg.width}x{msg.height} px, expected '
                               f'{width_px}x{height_px} px')
    if msg.step < width_px * 3:
        raise tracker.BadImage(f'step {msg.step} B, expected >= {width_px * 3} B')
    if len(msg.data) != msg.step * msg.height:
        raise tracker.BadImage(f'data {len(msg.data)} B, expected step*height = '
                               f'{msg.step * msg.height} B')
    rows = np.frombuffer(bytes(msg.data) if not isinstance(msg.data, (bytes, bytearray))
                         else msg.data, dtype=np.uint8).reshape(msg.height, msg.step)
    return np.ascontiguousarray(rows[:, :width_px * 3].reshape(height_px, width_px, 3))


def odometry_from_joint_state(msg) -> tracker.Odometry:
    """Forward speed and yaw rate of a differential-drive robot from its wheel speeds (rad/s).

    Wheels are found by name ('left_wheel', 'right_wheel', as roboroos_sim publishes them), else
    taken as velocity[0] (left) and velocity[1] (right).

    v = r (w_l + w_r) / 2,  omega = r (w_r - w_l) / track  (robot_hardware constants).

    Raises:
        ValueError: fewer than two finite wheel speeds.
    """
    names = list(msg.name)
    left_index, right_index = 0, 1
    if 'left_wheel' in names and 'right_wheel' in names:
        left_index, right_index = names.index('left_wheel'), names.index('right_wheel')
    if len(msg.velocity) <= max(left_index, right_index):
        raise ValueError(f'joint_states velocity {list(msg.velocity)}: need both wheels')
    left, right = float(msg.velocity[left_index]), float(msg.velocity[right_index])
    if not (math.isfinite(left) and math.isfinite(right)):
        raise ValueError(f'joint_states wheel speeds ({left}, {right}) rad/s are not finite')
    radius = robot_hardware.WHEEL_RADIUS_M
    return tracker.Odometry(radius * (left + right) / 2.0,
                            radius * (right - left) / robot_hardware.WHEEL_TRACK_M)


def frame_to_msg(result: tracker.FrameResult, stamp, processing_time_s: float) -> VisionFrame:
    """A VisionFrame carrying the capture stamp, the processing time and every track."""
    msg = VisionFrame()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.frame_number = result.frame_number & 0xFFFFFFFF
    msg.processing_time = stamps.duration_msg(processing_time_s)
    for robot in result.robots:
        msg.robots.append(RobotObservation(
            team=int(robot.team), id=robot.robot_id, x=robot.x_m, y=robot.y_m,
            heading=robot.heading_rad, confidence=float(robot.confidence), valid=robot.valid))
    ball = result.ball
    msg.ball = BallObservation(x=ball.x_m, y=ball.y_m, vx=ball.vx_mps, vy=ball.vy_mps,
                               confidence=float(ball.confidence), valid=ball.valid)
    for event in result.events:
        msg.events.append(TrackEvent(kind=EVENT_CODE[event.kind], team=int(event.team),
                                     ids=list(event.ids), detail=event.detail))
    return msg
