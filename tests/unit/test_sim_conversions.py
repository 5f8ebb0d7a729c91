"""Simulator message conversions: ground truth frames, joint states, placement requests."""
import math

import pytest

from roboroos_common.vocabulary import Team
from roboroos_msgs.msg import RobotObservation
from roboroos_msgs.srv import PlaceObjects
from roboroos_sim import conversions, world


def test_ground_truth_frame_carries_every_robot_and_the_ball():
    w = world.World()
    w.place_ball(0.3, -0.2, 0.5, 0.1)
    snapshot = w.snapshot()
    frame = conversions.ground_truth_frame(snapshot, 1_700_000_000_123_456_789, 42)
    assert (frame.header.stamp.sec, frame.header.stamp.nanosec) == (1_700_000_000, 123_456_789)
    assert frame.header.frame_id == 'field' and frame.frame_number == 42
    assert len(frame.robots) == 10 and all(r.valid for r in frame.robots)
    keeper = next(r for r in frame.robots if r.team == RobotObservation.TEAM_THEIRS and r.id == 0)
    state = w.robot_state(Team.THEIRS, 0)
    assert (keeper.x, keeper.y, keeper.heading) == (state.x_m, state.y_m, state.heading_rad)
    assert (frame.ball.x, frame.ball.y, frame.ball.vx, frame.ball.vy) == (0.3, -0.2, 0.5, 0.1)
    robots, ball = conversions.render_inputs(frame)
    assert len(robots) == 10 and ball == (0.3, -0.2)
    assert {r.team for r in robots} == {Team.OURS, Team.THEIRS}


def test_render_inputs_skip_invalid_and_non_finite():
    frame = conversions.ground_truth_frame(world.World().snapshot(), 0, 0)
    frame.robots[3].valid = False
    frame.robots[4].x = math.nan
    frame.ball.valid = False
    robots, ball = conversions.render_inputs(frame)
    assert len(robots) == 8 and ball is None


def test_joint_state_has_wheel_angles_speeds_and_pwm():
    w = world.World()
    w.set_pwm(Team.OURS, 2, 0.5, -0.25)
    for _ in range(100):
        w.step(0.001)
    state = w.robot_state(Team.OURS, 2)
    msg = conversions.joint_state(state, 5_000_000_001)
    assert list(msg.name) == ['left_wheel', 'right_wheel']
    assert list(msg.position) == [state.left_wheel_rad, state.right_wheel_rad]
    assert list(msg.velocity) == [state.left_wheel_radps, state.right_wheel_radps]
    assert list(msg.effort) == [0.5, -0.25]
    assert msg.velocity[0] > 0 > msg.velocity[1]


def place_request(*robots, ball=None):
    request = PlaceObjects.Request()
    request.robots = [RobotObservation(team=t, id=i, x=x, y=y, heading=h)
                      for t, i, x, y, h in robots]
    if ball is not None:
        request.place_ball = True
        request.ball.x, request.ball.y = ball[:2]
        request.ball.vx, request.ball.vy = ball[2:] or (0.0, 0.0)
    return request


def test_placement_accepts_a_good_request():
    placement = conversions.placement_from_request(place_request(
        (RobotObservation.TEAM_OURS, 1, 0.1, 0.2, 0.3),
        (RobotObservation.TEAM_THEIRS, 4, -0.1, -0.2, -0.3), ball=(0.5, 0.0)))
    assert [(r.team, r.robot_id) for r in placement.robots] == [(Team.OURS, 1), (Team.THEIRS, 4)]
    assert placement.ball_xy_m == (0.5, 0.0) and placement.ball_velocity_mps == (0.0, 0.0)
    assert conversions.placement_from_request(place_request()).ball_xy_m is None
    rolling = conversions.placement_from_request(place_request(ball=(0.5, 0.0, -1.0, 0.5)))
    assert rolling.ball_velocity_mps == (-1.0, 0.5)


@pytest.mark.parametrize('robots, ball, fragment', [
    ([(7, 1, 0.0, 0.0, 0.0)], None, 'team'),
    ([(0, 5, 0.0, 0.0, 0.0)], None, 'id=5'),
    ([(0, 1, 2.0, 0.0, 0.0)], None, 'off the table'),
    ([(0, 1, 0.0, 0.0, math.nan)], None, 'non-finite'),
    ([(0, 1, 0.0, 0.0, 0.0), (0, 1, 0.2, 0.0, 0.0)], None, 'twice'),
    ([], (math.nan, 0.0), 'ball'),
    ([], (0.0, 0.9), 'ball'),
    ([], (0.0, 0.0, math.inf, 0.0), 'velocity'),
    ([], (0.0, 0.0, 6.0, 0.0), 'velocity'),
])
def test_placement_rejects_bad_requests_naming_the_field(robots, ball, fragment):
    with pytest.raises(conversions.BadPlacement, match=fragment):
        conversions.placement_from_request(place_request(*robots, ball=ball))
