"""opponents_node drives the simulator's 'theirs' robots through the robot hardware interface.

sim_node runs the physics (motor model, traction, collisions); opponents_node reads the ground
truth and writes PWM, into the shared-memory blocks or over /opponent_<id>/hw/wheel_cmd
(hw_backend). The checks are on the ground truth that sim_node publishes.
"""
import math
import time

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from roboroos_common import field, topics
from roboroos_common.vocabulary import Side, Team
from roboroos_msgs.msg import RefereeState, VisionFrame
from roboroos_sim.opponents import StrategyConfig
from roboroos_sim.referee import kickoff_formation

pytestmark = pytest.mark.graph


def stamp_ns(stamp) -> int:
    return stamp.sec * 10**9 + stamp.nanosec


def theirs(frame):
    return {r.id: r for r in frame.robots if r.team == Team.THEIRS and r.valid}


def pose_errors(frame, poses):
    robots = theirs(frame)
    return {i: (math.hypot(robots[i].x - poses[3 * i], robots[i].y - poses[3 * i + 1]),
                abs(field.wrap_angle(robots[i].heading - poses[3 * i + 2])))
            for i in range(field.TEAM_SIZE) if i in robots}


STATIC_POSES = StrategyConfig().static_poses


def arrived(frame):
    """All five static opponents at their poses (6 cm, 0.2 rad)."""
    errors = pose_errors(frame, STATIC_POSES)
    return len(errors) == field.TEAM_SIZE and all(
        distance < 0.06 and heading < 0.2 for distance, heading in errors.values())


def start_sim(graph, params=None):
    """sim_node from the kickoff scenario (their robots > 0.2 m from STATIC_POSES), publishing."""
    sim = graph.start('roboroos_sim', 'sim_node', params={'scenario': 'kickoff', **(params or {})})
    graph.wait_for_topic(topics.GROUND_TRUTH, timeout_s=20.0)
    return sim


@pytest.mark.parametrize('backend', ['shm', 'topic'])
def test_static_opponents_drive_to_their_poses_and_hold(graph, backend):
    start_sim(graph, {'hw_backend': backend})
    start = graph.collect(topics.GROUND_TRUTH, VisionFrame, count=1,
                          qos=qos_profile_sensor_data)[0]
    assert max(e for e, _ in pose_errors(start, STATIC_POSES).values()) > 0.2   # not there yet
    graph.start('roboroos_sim', 'opponents_node',
                params={'strategy': 'static', 'follow_referee': False, 'hw_backend': backend})
    graph.collect(topics.GROUND_TRUTH, VisionFrame, qos=qos_profile_sensor_data,
                  timeout_s=30.0, until=arrived)
    # holding: a second later they are still there
    later = graph.collect(topics.GROUND_TRUTH, VisionFrame, count=100,
                          qos=qos_profile_sensor_data, timeout_s=10.0)
    assert arrived(later[-1]), pose_errors(later[-1], STATIC_POSES)


def test_opponents_started_first_drive_on_through_a_simulator_restart(graph):
    """The blocks do not exist yet when the opponents start; a new simulator makes new ones.

    Each simulator starts from the kickoff line-up, away from the poses (checked in the test
    above), so their robots having closed half their distance to the poses in frames of the
    second one were driven through its new blocks. (Half, not arrival: the test above judges
    arrival; alongside a match the last centimetres took longer than 30 s once.)
    """
    graph.start('roboroos_sim', 'opponents_node',
                params={'strategy': 'static', 'follow_referee': False})
    graph.wait_for_node('/opponents_node', timeout_s=20.0)
    for restart in range(2):
        sim = start_sim(graph)           # the kickoff line-up, in new blocks
        frames = graph.collect(topics.GROUND_TRUTH, VisionFrame, qos=qos_profile_sensor_data,
                               timeout_s=30.0, until=closed_half_the_distance())
        assert frames, f'simulator {restart}: no ground truth'
        graph.processes.remove(sim)      # stopped on purpose: not a death check_alive reports
        assert sim.stop() == 0, sim.log_tail()


def closed_half_the_distance():
    """until= for collect: every opponent has halved its distance to its pose since the first
    frame seen, or is within the 6 cm of arrival."""
    first = {}

    def done(frame) -> bool:
        errors = pose_errors(frame, STATIC_POSES)
        if not first:
            first.update(errors)
            return False
        return len(errors) == field.TEAM_SIZE and all(
            errors[i][0] <= max(first[i][0] / 2.0, 0.06) for i in first)
    return done


def test_chaser_takes_their_kickoff_after_the_referee_placed_everyone(graph):
    graph.start('roboroos_sim', 'sim_node', params={'scenario': 'kickoff'})
    # both recorded from the start: the KICKOFF stage lasts about half a second
    truth: list[VisionFrame] = []
    graph.node.create_subscription(VisionFrame, topics.GROUND_TRUTH, truth.append,
                                   qos_profile_sensor_data)
    latched = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
    referee: list[RefereeState] = []
    graph.node.create_subscription(RefereeState, topics.REFEREE_STATE, referee.append, latched)
    graph.wait_for_topic(topics.GROUND_TRUTH, timeout_s=20.0)
    graph.start('roboroos_sim', 'opponents_node', params={'strategy': 'chaser'})
    # The referee waits in PRE_GAME until this probe has heard it, then starts the match:
    # discovery of a new participant can take seconds here (3 s announcement period), longer
    # than the placement and kickoff stages the test must see.
    graph.start('roboroos_sim', 'referee_node',
                params={'half_length_s': 30.0, 'kickoff_first': 'theirs', 'placement_s': 2.0,
                        'kickoff_timeout_s': 20.0, 'auto_start': False})
    wait_until(graph, lambda: referee, 30.0, 'a /referee/state')
    assert referee[0].stage == RefereeState.STAGE_PRE_GAME
    graph.set_parameters('/referee_node', {'auto_start': True})
    kickoff = wait_until(graph, lambda: next(
        (m for m in list(referee) if m.stage == RefereeState.STAGE_KICKOFF), None), 30.0,
        'KICKOFF', lambda: f'stages {[m.stage for m in referee][-20:]}')
    assert kickoff.kickoff_side == RefereeState.SIDE_THEIRS
    # at the kickoff, before anything has been kicked into them, ours (no robot nodes: they stand
    # still) are where the referee's placement put them: the world as it was when the referee
    # announced the kickoff (a frame received later may already show the kick, on a busy machine)
    announced_ns = stamp_ns(kickoff.header.stamp)
    before = [f for f in list(truth) if stamp_ns(f.header.stamp) <= announced_ns]
    assert before, f'no ground truth before the kickoff ({len(truth)} frames received)'
    frame = before[-1]
    placed = {p.robot_id: p for p in kickoff_formation(Side.THEIRS) if p.team == Team.OURS}
    ours = {r.id: r for r in frame.robots if r.team == Team.OURS}
    for robot_id, pose in placed.items():
        assert math.hypot(ours[robot_id].x - pose.x_m, ours[robot_id].y - pose.y_m) < 0.03
    play = wait_until(graph, lambda: next(
        (m for m in list(referee) if m.stage == RefereeState.STAGE_PLAY), None), 30.0, 'PLAY')
    # their kicker (placed behind the ball by the referee) kicked well before the timeout
    assert play.last_event == 'kickoff taken'
    wait_until(graph, lambda: any(f.ball.x < -0.1 for f in list(truth)
                                         if stamp_ns(f.header.stamp) > announced_ns), 5.0,
               'the ball kicked toward our goal (x < -0.1 m)')


def wait_until(graph, condition, timeout_s, what, detail=lambda: ''):
    """condition()'s first truthy value within timeout_s, or fail naming what was awaited."""
    deadline = time.monotonic() + timeout_s
    while not (value := condition()):
        graph.check_alive()
        assert time.monotonic() < deadline, \
            f'no {what} in {timeout_s} s; {detail()}' + graph._logs()
        time.sleep(0.05)
    return value
