"""Messages <-> simulator core types, for sim_node and camera_node (the only ROS-aware modules).

World snapshots become /sim/ground_truth VisionFrames (field frame, stamp = the state's wall-clock
time) and per-robot JointStates; PlaceObjects requests become validated placements; ground-truth
VisionFrames become what the camera renderer draws. Teams are vocabulary.Team, whose values are
the RobotObservation.TEAM_* codes.
"""
import math
from math import isfinite

from sensor_msgs.msg import Image, JointState

from roboroos_common import field
from roboroos_common.stamps import time_msg
from roboroos_common.vocabulary import RobotPose, team_of
from roboroos_msgs.msg import BallObservation, RobotObservation, VisionFrame
from roboroos_sim import world
from roboroos_sim.placements import Placement

WHEEL_JOINTS = ['left_wheel', 'right_wheel']
PLACE_MARGIN_M = field.BALL_RADIUS_M   # placements must be this far inside the table edges
MAX_BALL_SPEED_MPS = 5.0               # a ball placed rolling (a kick is about 3 m/s)


class BadPlacement(ValueError):
    """A PlaceObjects request that names an unknown robot or puts something off the table."""


def ground_truth_frame(snapshot: world.WorldSnapshot, state_time_ns: int,
                       frame_number: int) -> VisionFrame:
    """The whole world as a VisionFrame: every robot and the ball valid, confidence 1."""
    msg = VisionFrame()
    msg.header.stamp = time_msg(state_time_ns)
    msg.header.frame_id = 'field'
    msg.frame_number = frame_number & 0xFFFFFFFF
    for state in snapshot.robots:
        robot = RobotObservation()
        robot.team = int(state.team)
        robot.id = state.robot_id
        robot.x, robot.y, robot.heading = state.x_m, state.y_m, state.heading_rad
        robot.confidence = 1.0
        robot.valid = True
        msg.robots.append(robot)
    ball = snapshot.ball
    msg.ball = BallObservation(x=ball.x_m, y=ball.y_m, vx=ball.vx_mps, vy=ball.vy_mps,
                               confidence=1.0, valid=True)
    return msg


def image_msg(pixels, stamp) -> Image:
    """A rendered camera frame (H x W x 3 uint8 RGB) as sensor_msgs/Image rgb8, frame 'camera'."""
    image = Image()
    image.header.stamp = stamp
    image.header.frame_id = 'camera'
    image.height, image.width = pixels.shape[0], pixels.shape[1]
    image.encoding = 'rgb8'
    image.is_bigendian = 0
    image.step = pixels.shape[1] * 3
    image.data = pixels.tobytes()
    return image


def joint_state(state: world.RobotState, state_time_ns: int) -> JointState:
    """Wheel angles (rad), speeds (rad/s) and PWM (as effort) of one robot."""
    msg = JointState()
    msg.header.stamp = time_msg(state_time_ns)
    msg.name = list(WHEEL_JOINTS)
    msg.position = [state.left_wheel_rad, state.right_wheel_rad]
    msg.velocity = [state.left_wheel_radps, state.right_wheel_radps]
    msg.effort = [state.left_pwm, state.right_pwm]
    return msg


def placement_from_request(request) -> Placement:
    """Validate a PlaceObjects request.

    Raises:
        BadPlacement: unknown team or id, a robot placed twice, a non-finite or off-table pose.
    """
    robots, seen = [], set()
    for index, robot in enumerate(request.robots):
        where = f'robots[{index}]'
        team = team_of(robot.team)
        if team is None:
            raise BadPlacement(f'{where}.team={robot.team} is neither TEAM_OURS nor TEAM_THEIRS')
        if not 0 <= robot.id < field.TEAM_SIZE:
            raise BadPlacement(f'{where}.id={robot.id} must be 0..{field.TEAM_SIZE - 1}')
        if (team, robot.id) in seen:
            raise BadPlacement(f'{where}: {team.label} {robot.id} placed twice')
        seen.add((team, robot.id))
        if not all(math.isfinite(v) for v in (robot.x, robot.y, robot.heading)):
            raise BadPlacement(f'{where}: non-finite pose ({robot.x}, {robot.y}, {robot.heading})')
        if not field.in_field(robot.x, robot.y, PLACE_MARGIN_M):
            raise BadPlacement(f'{where}: ({robot.x:.3f} m, {robot.y:.3f} m) is off the table')
        robots.append(RobotPose(team, int(robot.id), float(robot.x), float(robot.y),
                                float(robot.heading)))
    ball_xy = None
    velocity = (0.0, 0.0)
    if request.place_ball:
        x, y = request.ball.x, request.ball.y
        if not field.in_field(x, y, PLACE_MARGIN_M):
            raise BadPlacement(f'ball: ({x} m, {y} m) is not finite and on the table')
        ball_xy = (float(x), float(y))
        vx, vy = request.ball.vx, request.ball.vy
        if not (math.isfinite(vx) and math.isfinite(vy)
                and math.hypot(vx, vy) <= MAX_BALL_SPEED_MPS):
            raise BadPlacement(f'ball: velocity ({vx}, {vy}) m/s is not finite and at most '
                               f'{MAX_BALL_SPEED_MPS} m/s')
        velocity = (float(vx), float(vy))
    return Placement(tuple(robots), ball_xy, velocity if ball_xy else (0.0, 0.0))


def render_inputs(frame: VisionFrame) -> tuple[list[RobotPose], tuple[float, float] | None]:
    """What the camera draws from a ground-truth frame (invalid or non-finite entries skipped)."""
    robots = []
    for robot in frame.robots:
        team = team_of(robot.team)
        x, y, heading = robot.x, robot.y, robot.heading
        if (robot.valid and team is not None
                and isfinite(x) and isfinite(y) and isfinite(heading)):
            robots.append(RobotPose(team, int(robot.id), x, y, heading))
    ball = frame.ball
    ball_xy = (ball.x, ball.y) if ball.valid and math.isfinite(ball.x) \
        and math.isfinite(ball.y) else None
    return robots, ball_xy
