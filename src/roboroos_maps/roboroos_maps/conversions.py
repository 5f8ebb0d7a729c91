"""roboroos_msgs <-> roboroos_maps core types; the one module of the package that imports both.

Stamps become float seconds through roboroos_common.stamps; the field frame and its units pass
through unchanged.
"""
import math

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Pose
from nav_msgs.msg import OccupancyGrid

from roboroos_common import field, stamps
from roboroos_common.vocabulary import CommandKind, Side, Stage
from roboroos_maps.frame_matcher import CommandListIn
from roboroos_maps.planner import Command, Plan, RefereeView
from roboroos_maps.rf_link import Packet
from roboroos_maps.world import BallObs, FrameObs, RobotObs
from roboroos_msgs.msg import (
    BallObservation,
    CommandList,
    PlannerCommand,
    RfPacket,
    RobotObservation,
)


def frame_from_msg(msg) -> FrameObs:
    """roboroos_msgs/VisionFrame -> FrameObs (no checking: WorldTracker does that)."""
    robots = tuple(RobotObs(int(r.team), int(r.id), float(r.x), float(r.y), float(r.heading),
                            bool(r.valid), float(r.confidence)) for r in msg.robots)
    ball = msg.ball
    return FrameObs(stamps.to_s(msg.header.stamp), int(msg.frame_number), robots,
                    BallObs(float(ball.x), float(ball.y), float(ball.vx), float(ball.vy),
                            bool(ball.valid), float(ball.confidence)))


def referee_from_msg(msg) -> tuple[RefereeView | None, str]:
    """roboroos_msgs/RefereeState -> (RefereeView, '') or (None, the problem naming the field)."""
    if msg.stage not in {int(s) for s in Stage}:
        return None, f'stage={msg.stage} is not a RefereeState.STAGE_* value'
    if msg.kickoff_side not in {int(s) for s in Side}:
        return None, f'kickoff_side={msg.kickoff_side} is not a RefereeState.SIDE_* value'
    return RefereeView(Stage(msg.stage), Side(msg.kickoff_side)), ''


def command_to_msg(command: Command) -> PlannerCommand:
    return PlannerCommand(robot_id=int(command.robot_id), command=int(command.kind),
                          x=float(command.x), y=float(command.y))


def command_list_msg(plan: Plan, stamp: Time, frame_number: int) -> CommandList:
    """The plan as a CommandList stamped with the vision frame's capture stamp."""
    msg = CommandList()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.frame_number = int(frame_number)
    msg.commands = [command_to_msg(c) for c in plan.commands]
    return msg


def commands_from_msg(msg) -> tuple[tuple[Command, ...], list[str]]:
    """CommandList -> Commands, plus problems (each naming the field); bad entries are dropped.

    A GOTO outside the grid, a KICK off the table or a non-finite argument is replaced by HALT.
    """
    commands: dict[int, Command] = {}
    problems = []
    for index, entry in enumerate(msg.commands):
        label = f'commands[{index}]'
        if not 0 <= entry.robot_id < field.TEAM_SIZE:
            problems.append(f'{label}.robot_id={entry.robot_id} is outside '
                            f'0..{field.TEAM_SIZE - 1}')
            continue
        if entry.command not in {int(k) for k in CommandKind}:
            problems.append(f'{label}.command={entry.command} is not a PlannerCommand value')
            continue
        kind = CommandKind(entry.command)
        command = Command(int(entry.robot_id), kind, float(entry.x), float(entry.y))
        problem = _command_problem(command)
        if problem:
            problems.append(f'{label}.{problem}: sent as HALT')
            command = Command(command.robot_id, CommandKind.HALT)
        commands[command.robot_id] = command
    return tuple(commands.values()), problems


def command_list_from_msg(msg, received_s: float) -> tuple[CommandListIn, list[str]]:
    """CommandList -> CommandListIn (commands as commands_from_msg), plus its problems.

    Args:
        received_s: arrival time on the receiver's clock (s).
    """
    commands, problems = commands_from_msg(msg)
    return CommandListIn(int(msg.frame_number), stamps.to_s(msg.header.stamp), commands,
                         received_s), problems


def _command_problem(command: Command) -> str:
    if command.kind == CommandKind.HALT:
        return ''
    if not (math.isfinite(command.x) and math.isfinite(command.y)):
        return f'(x, y)=({command.x}, {command.y}) is not finite'
    if command.kind == CommandKind.GOTO:
        if not (0 <= command.x < field.GRID_COLS and 0 <= command.y < field.GRID_ROWS):
            return f'GOTO cell ({command.x}, {command.y}) is outside the grid'
    if command.kind == CommandKind.KICK and not field.in_field(command.x, command.y,
                                                               margin_m=-0.2):
        return f'KICK target ({command.x:.3f}, {command.y:.3f}) m is off the table'
    return ''


def occupancy_grid_msg(values: np.ndarray, resolution_m: float, stamp: Time) -> OccupancyGrid:
    """An OccupancyGrid (frame 'field', origin at the field's -x,-y corner) from (rows, cols) int8.

    Row r is along +y, column c along +x, as OccupancyGrid's row-major data expects.
    """
    msg = OccupancyGrid()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.info.map_load_time = stamp
    msg.info.resolution = float(resolution_m)
    msg.info.height, msg.info.width = int(values.shape[0]), int(values.shape[1])
    origin = Pose()
    origin.position.x = -field.HALF_LENGTH_M
    origin.position.y = -field.HALF_WIDTH_M
    origin.orientation.w = 1.0
    msg.info.origin = origin
    msg.data = np.asarray(values, dtype=np.int8).ravel().tolist()
    return msg


def rf_packet_msg(packet: Packet, stamp: Time) -> RfPacket:
    """The stamped core Packet as roboroos_msgs/RfPacket (header.stamp = transmission time)."""
    msg = RfPacket()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.sequence = int(packet.sequence)
    msg.frame_number = int(packet.frame_number)
    msg.frame_age = stamps.duration_msg(packet.frame_age_s or 0.0)
    msg.robots = [RobotObservation(team=int(r.team), id=int(r.robot_id), x=float(r.x_m),
                                   y=float(r.y_m), heading=float(r.heading_rad),
                                   confidence=float(r.confidence), valid=bool(r.valid))
                  for r in packet.robots]
    ball = packet.ball
    msg.ball = BallObservation(x=float(ball.x_m), y=float(ball.y_m), vx=float(ball.vx_mps),
                               vy=float(ball.vy_mps), confidence=float(ball.confidence),
                               valid=bool(ball.valid))
    msg.commands = [command_to_msg(c) for c in packet.commands]
    return msg
