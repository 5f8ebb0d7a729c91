"""Messages <-> the robot core's dataclasses: the one module that imports both.

RfPacket -> packet_checks.Packet; the cognitive decision -> RobotStatus and the flood fill ->
nav_msgs/OccupancyGrid (frame 'field', origin at the field's -x/-y corner, one cell per grid
cell at CELL_LENGTH_M resolution: cells are 91.3 mm along x but 101.7 mm along y, so the
published grid is drawn 10 % short in y; docs/robot.md).
"""
import math

import numpy as np
from geometry_msgs.msg import Pose2D
from nav_msgs.msg import OccupancyGrid

from roboroos_common import field
from roboroos_msgs.msg import RfPacket, RobotStatus

from .packet_checks import BallReport, CommandReport, Packet, RobotReport


def stamp_to_ns(stamp) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def duration_to_s(duration) -> float:
    return int(duration.sec) + int(duration.nanosec) * 1e-9


def packet_from_msg(msg: RfPacket) -> Packet:
    robots = tuple(RobotReport(int(r.team), int(r.id), float(r.x), float(r.y), float(r.heading),
                               bool(r.valid)) for r in msg.robots)
    ball = BallReport(float(msg.ball.x), float(msg.ball.y), bool(msg.ball.valid))
    commands = tuple(CommandReport(int(c.robot_id), int(c.command), float(c.x), float(c.y))
                     for c in msg.commands)
    return Packet(int(msg.sequence), stamp_to_ns(msg.header.stamp),
                  duration_to_s(msg.frame_age), robots, ball, commands, int(msg.frame_number))


def grid_to_msg(values: np.ndarray | None, obstacles: np.ndarray, stamp) -> OccupancyGrid:
    """Flood-fill values scaled to 0..99, obstacles 100, unreachable free cells -1.

    With no fill (halted, goalkeeper), free cells are 0 and obstacles 100.
    """
    msg = OccupancyGrid()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.info.map_load_time = stamp
    msg.info.resolution = float(field.CELL_LENGTH_M)
    msg.info.width = field.GRID_COLS
    msg.info.height = field.GRID_ROWS
    msg.info.origin.position.x = -field.FIELD_LENGTH_M / 2.0
    msg.info.origin.position.y = -field.FIELD_WIDTH_M / 2.0
    msg.info.origin.orientation.w = 1.0
    cells = np.zeros(obstacles.shape, dtype=np.int8)
    if values is not None:
        finite = np.isfinite(values)
        top = float(values[finite].max()) if finite.any() else 0.0
        scale = 99.0 / top if top > 0.0 else 0.0
        cells = np.where(finite, np.rint(np.where(finite, values, 0.0) * scale), -1)
        cells = cells.astype(np.int8)
    cells[obstacles] = 100
    msg.data = cells.ravel().tolist()
    return msg


def status_to_msg(robot_id: int, mode: int, schema: int, goal_cell, next_cell, kick_case: int,
                  pose, pose_time_ns: int, frame_age_s: float, packet_frame_age_s: float,
                  cognitive_rate_hz: float, schema_rate_hz: float, received: int, rejected: int,
                  aligns, stamp) -> RobotStatus:
    """aligns: a cognition.AlignTally (started, same_target)."""
    msg = RobotStatus()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.robot_id = robot_id
    msg.mode = mode
    msg.schema = schema
    msg.target_cell_x, msg.target_cell_y = (goal_cell.col, goal_cell.row) if goal_cell else (-1, -1)
    msg.next_cell_x, msg.next_cell_y = (next_cell.col, next_cell.row) if next_cell else (-1, -1)
    msg.kick_case = kick_case
    msg.compensated_pose = Pose2D(x=float(pose.x_m), y=float(pose.y_m),
                                  theta=float(pose.heading_rad))
    msg.pose_stamp.sec, msg.pose_stamp.nanosec = divmod(max(int(pose_time_ns), 0), 10**9)
    msg.frame_age = float(frame_age_s) if math.isfinite(frame_age_s) else 0.0
    msg.packet_frame_age = float(packet_frame_age_s) if math.isfinite(packet_frame_age_s) else 0.0
    msg.cognitive_rate_hz = float(cognitive_rate_hz)
    msg.schema_rate_hz = float(schema_rate_hz)
    msg.bare_loop_rate_hz = 0.0
    msg.packets_received = received
    msg.packets_rejected = rejected
    msg.aligns_started = aligns.started
    msg.aligns_same_target = aligns.same_target
    return msg
