"""Messages <-> core types for the referee and opponents nodes (no rclpy: messages only)."""
import math

import pytest
from builtin_interfaces.msg import Time

from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Side, Stage
from roboroos_msgs.msg import RobotObservation, VisionFrame
from roboroos_sim import opponent_conversions as conversions
from roboroos_sim.placements import Placement
from roboroos_sim.referee import RefereeState


def make_frame(ball=(0.1, -0.2, 0.5, 0.0), robots=None, stamp_s=12.5):
    msg = VisionFrame()
    msg.header.stamp = Time(sec=int(stamp_s), nanosec=int(round((stamp_s % 1) * 1e9)))
    for team in (RobotObservation.TEAM_OURS, RobotObservation.TEAM_THEIRS):
        for robot_id in range(field.TEAM_SIZE):
            msg.robots.append(RobotObservation(team=team, id=robot_id, x=0.1 * robot_id,
                                               y=0.2 * team, heading=0.5, confidence=1.0,
                                               valid=True))
    if robots is not None:
        msg.robots = robots
    msg.ball.x, msg.ball.y, msg.ball.vx, msg.ball.vy = ball
    msg.ball.valid = True
    return msg


def test_world_from_frame_keeps_poses_time_and_ball_velocity():
    world = conversions.world_from_frame(make_frame())
    assert world.time_s == pytest.approx(12.5)
    assert len(world.robots) == 10
    assert world.robot(1, 3) == RobotPose(1, 3, pytest.approx(0.3), pytest.approx(0.2), 0.5)
    assert (world.ball.x_m, world.ball.y_m, world.ball.vx_mps) == (0.1, -0.2, 0.5)
    assert conversions.world_from_frame(make_frame(), time_s=3.0).time_s == 3.0


def test_world_from_frame_keeps_the_frame_number():
    msg = make_frame()
    msg.frame_number = 4294967295
    assert conversions.world_from_frame(msg).frame_number == 4294967295


def test_invalid_robots_are_left_out():
    robots = [RobotObservation(team=1, id=2, x=0.0, y=0.0, valid=False),
              RobotObservation(team=1, id=3, x=0.4, y=0.1, valid=True)]
    world = conversions.world_from_frame(make_frame(robots=robots))
    assert [(r.team, r.robot_id) for r in world.robots] == [(1, 3)]


@pytest.mark.parametrize('ball, field_name', [
    ((math.nan, 0.0, 0.0, 0.0), 'ball position'),
    ((0.0, 0.0, math.inf, 0.0), 'ball velocity'),
    ((3.0, 0.0, 0.0, 0.0), 'off the field'),
])
def test_bad_ball_rejected_naming_the_field(ball, field_name):
    with pytest.raises(conversions.BadGroundTruthError, match=field_name):
        conversions.world_from_frame(make_frame(ball=ball))


def test_ball_in_the_goal_box_is_accepted():
    inside = field.FIELD_LENGTH_M / 2.0 + field.GOAL_DEPTH_M / 2.0
    assert conversions.world_from_frame(make_frame(ball=(inside, 0.0, 0, 0))).ball.x_m == inside


def test_bad_robot_rejected_naming_it():
    robots = [RobotObservation(team=0, id=4, x=0.0, y=0.0, heading=math.nan, valid=True)]
    with pytest.raises(conversions.BadGroundTruthError, match=r'team=0, id=4\]\.heading'):
        conversions.world_from_frame(make_frame(robots=robots))


def test_ball_not_valid_rejected():
    msg = make_frame()
    msg.ball.valid = False
    with pytest.raises(conversions.BadGroundTruthError, match='ball.valid'):
        conversions.world_from_frame(msg)


def test_referee_state_round_trip():
    state = RefereeState(stage=Stage.KICKOFF, half=2, score_ours=3, score_theirs=1,
                         time_left_s=41.25, kickoff_side=Side.THEIRS, last_event='goal ours')
    msg = conversions.referee_to_msg(state, Time(sec=5))
    assert (msg.time_left.sec, msg.time_left.nanosec) == (41, 250_000_000)
    assert conversions.referee_from_msg(msg) == state


def test_placement_request_carries_robots_and_ball():
    placement = Placement(robots=(RobotPose(1, 2, 0.4, -0.3, math.pi),), ball_xy_m=(0.0, 0.1))
    request = conversions.placement_to_request(placement)
    assert request.place_ball and (request.ball.x, request.ball.y) == (0.0, 0.1)
    (robot,) = request.robots
    assert (robot.team, robot.id, robot.x, robot.y, robot.heading) == (1, 2, 0.4, -0.3, math.pi)
    assert not conversions.placement_to_request(Placement()).place_ball
