"""Messages <-> core dataclasses for the referee and opponents nodes (the one module with both).

Ground truth (roboroos_msgs/VisionFrame) -> referee.WorldState, after checks that name the bad
field; referee.RefereeState <-> roboroos_msgs/RefereeState; placements.Placement ->
PlaceObjects.Request. Field frame, metres, radians, seconds throughout.
"""
import math
from math import isfinite

from roboroos_common import field, stamps
from roboroos_common.vocabulary import BallState, RobotPose, Side, Stage, team_of
from roboroos_msgs.msg import BallObservation, RobotObservation
from roboroos_msgs.msg import RefereeState as RefereeStateMsg
from roboroos_msgs.srv import PlaceObjects
from roboroos_sim.placements import Placement
from roboroos_sim.referee import RefereeState, WorldState

# Ground truth may put the ball in a goal box and a robot partly in one: allow that much.
_X_LIMIT_M = field.HALF_LENGTH_M + field.GOAL_DEPTH_M + 0.05
_Y_LIMIT_M = field.HALF_WIDTH_M + 0.05


class BadGroundTruthError(ValueError):
    """A ground-truth frame with a non-finite or off-field value; the message names it."""


def _check_xy(name: str, x_m: float, y_m: float) -> None:
    if not (math.isfinite(x_m) and math.isfinite(y_m)):
        raise BadGroundTruthError(f'{name} position ({x_m}, {y_m}) m is not finite')
    if abs(x_m) > _X_LIMIT_M or abs(y_m) > _Y_LIMIT_M:
        raise BadGroundTruthError(f'{name} position ({x_m:.3f}, {y_m:.3f}) m is off the field')


def _name(robot) -> str:
    return f'robots[team={robot.team}, id={robot.id}]'


def world_from_frame(msg, time_s: float | None = None) -> WorldState:
    """The ground truth as a WorldState (time_s defaults to header.stamp, frame_number copied);
    invalid robots left out.

    Raises:
        BadGroundTruthError: the ball or a valid robot has a non-finite or off-field value, or
            the ball is not valid.
    """
    robots = []
    for robot in msg.robots:
        if not robot.valid:
            continue
        team, x_m, y_m, heading_rad = team_of(robot.team), robot.x, robot.y, robot.heading
        # the robot's name made only for a problem (ten robots fifty times a second)
        if team is None:
            raise BadGroundTruthError(f'{_name(robot)}.team {robot.team} is not 0 or 1')
        if not (isfinite(x_m) and isfinite(y_m)
                and abs(x_m) <= _X_LIMIT_M and abs(y_m) <= _Y_LIMIT_M):
            _check_xy(_name(robot), x_m, y_m)
        if not isfinite(heading_rad):
            raise BadGroundTruthError(f'{_name(robot)}.heading {heading_rad} rad is not finite')
        robots.append(RobotPose(team, int(robot.id), x_m, y_m, field.wrap_angle(heading_rad)))
    ball = msg.ball
    if not ball.valid:
        raise BadGroundTruthError('ball.valid is false in ground truth')
    _check_xy('ball', ball.x, ball.y)
    if not (math.isfinite(ball.vx) and math.isfinite(ball.vy)):
        raise BadGroundTruthError(f'ball velocity ({ball.vx}, {ball.vy}) m/s is not finite')
    return WorldState(stamps.to_s(msg.header.stamp) if time_s is None else time_s,
                      tuple(robots), BallState(ball.x, ball.y, ball.vx, ball.vy),
                      int(msg.frame_number))


def referee_to_msg(state: RefereeState, stamp) -> RefereeStateMsg:
    """The referee's state as a message stamped with stamp (builtin_interfaces/Time)."""
    msg = RefereeStateMsg()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.stage = int(state.stage)
    msg.half = state.half
    msg.score_ours = state.score_ours
    msg.score_theirs = state.score_theirs
    msg.time_left = stamps.duration_msg(state.time_left_s)
    msg.kickoff_side = int(state.kickoff_side)
    msg.last_event = state.last_event
    return msg


def referee_from_msg(msg) -> RefereeState:
    """A RefereeState message as the core dataclass (unknown stage values become HALT)."""
    try:
        stage = Stage(msg.stage)
    except ValueError:
        stage = Stage.HALT
    try:
        side = Side(msg.kickoff_side)
    except ValueError:
        side = Side.NONE
    return RefereeState(stage=stage, half=msg.half, score_ours=msg.score_ours,
                        score_theirs=msg.score_theirs,
                        time_left_s=stamps.to_s(msg.time_left),
                        kickoff_side=side, last_event=msg.last_event)


def placement_to_request(placement: Placement) -> PlaceObjects.Request:
    """A placement as a PlaceObjects request."""
    request = PlaceObjects.Request()
    for pose in placement.robots:
        robot = RobotObservation()
        robot.team = int(pose.team)
        robot.id = pose.robot_id
        robot.x, robot.y, robot.heading = pose.x_m, pose.y_m, pose.heading_rad
        robot.confidence = 1.0
        robot.valid = True
        request.robots.append(robot)
    request.place_ball = placement.ball_xy_m is not None
    if placement.ball_xy_m is not None:
        vx_mps, vy_mps = placement.ball_velocity_mps
        request.ball = BallObservation(x=placement.ball_xy_m[0], y=placement.ball_xy_m[1],
                                       vx=vx_mps, vy=vy_mps, confidence=1.0, valid=True)
    return request
