"""Messages <-> the robot core's dataclasses: the one module that imports both.

RfPacket -> packet_checks.Packet; the core's snapshot (robot_core.RobotSnapshot) -> RobotStatus;
the flood fill -> nav_msgs/OccupancyGrid (frame 'field', origin at the field's -x/-y corner, one
cell per grid cell at CELL_LENGTH_M resolution: cells are 91.3 mm along x but 101.7 mm along y,
so the published grid is drawn 10 % short in y; docs/robot.md). Stamps: roboroos_common.stamps.
"""
import math

import numpy as np
from geometry_msgs.msg import Pose2D
from nav_msgs.msg import OccupancyGrid

from roboroos_common import field, stamps
from roboroos_msgs.msg import RfPacket, RobotStatus

from .packet_checks import BallReport, CommandReport, Packet, RobotReport
from .robot_core import RobotSnapshot


def packet_from_msg(msg: RfPacket) -> Packet:
    robots = tuple(RobotReport(int(r.team), int(r.id), float(r.x), float(r.y), float(r.heading),
                               bool(r.valid)) for r in msg.robots)
    ball = BallReport(float(msg.ball.x), float(msg.ball.y), bool(msg.ball.valid))
    commands = tuple(CommandReport(int(c.robot_id), int(c.command), float(c.x), float(c.y))
                     for c in msg.commands)
    return Packet(int(msg.sequence), stamps.to_ns(msg.header.stamp),
                  stamps.to_s(msg.frame_age), robots, ball, commands, int(msg.frame_number))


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
    msg.info.origin.position.x = -field.HALF_LENGTH_M
    msg.info.origin.position.y = -field.HALF_WIDTH_M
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


def status_to_msg(robot_id: int, snapshot: RobotSnapshot, schema: int, schema_rate_hz: float,
                  stamp) -> RobotStatus:
    """The core's snapshot, the running schema's kind and the schema loop's rate."""
    decision = snapshot.decision
    goal_cell, next_cell, pose = decision.goal_cell, decision.next_cell, decision.pose
    msg = RobotStatus()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.robot_id = robot_id
    msg.mode = decision.mode
    msg.schema = schema
    msg.target_cell_x, msg.target_cell_y = (goal_cell.col, goal_cell.row) if goal_cell else (-1, -1)
    msg.next_cell_x, msg.next_cell_y = (next_cell.col, next_cell.row) if next_cell else (-1, -1)
    msg.kick_case = decision.kick_case
    msg.compensated_pose = Pose2D(x=float(pose.x_m), y=float(pose.y_m),
                                  theta=float(pose.heading_rad))
    msg.pose_stamp = stamps.time_msg(snapshot.pose_time_ns)
    msg.frame_age = _finite_or_zero(snapshot.frame_age_s)
    msg.packet_frame_age = _finite_or_zero(snapshot.packet_frame_age_s)
    msg.cognitive_rate_hz = float(snapshot.cognitive_rate_hz)
    msg.schema_rate_hz = float(schema_rate_hz)
    msg.packets_received = snapshot.received
    msg.packets_rejected = snapshot.rejected
    msg.aligns_started = snapshot.aligns_started
    msg.aligns_same_target = snapshot.aligns_same_target
    return msg


def _finite_or_zero(value_s: float) -> float:
    return float(value_s) if math.isfinite(value_s) else 0.0
