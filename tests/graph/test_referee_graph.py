"""referee_node over DDS: state published (latched), placements requested, a goal counted once,
play restarted after the simulator restarted.

The test process plays the simulator: it publishes /sim/ground_truth at 50 Hz, numbered 0, 1, 2,
... as sim_node numbers it, with a ball it moves by hand, and serves /sim/place_objects,
recording the requests; restart() numbers from 0 again as a restarted simulator does.
"""
import threading
import time

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from roboroos_common import field, topics
from roboroos_msgs.msg import RefereeState, RobotObservation, VisionFrame
from roboroos_msgs.srv import PlaceObjects

pytestmark = pytest.mark.graph
LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)


class FakeSim:
    """Ground truth at 50 Hz with a settable ball; a place-objects service that obeys."""

    def __init__(self, graph):
        self.lock = threading.Lock()
        self.ball = (0.3, 0.2, 0.0, 0.0)
        self.frame_number = 0
        self.requests = []
        self.publisher = graph.publisher(topics.GROUND_TRUTH, VisionFrame)
        self.service = graph.node.create_service(PlaceObjects, topics.PLACE_OBJECTS,
                                                 self._on_place)
        self.timer = graph.node.create_timer(0.02, self._publish)
        self.clock = graph.node.get_clock()

    def set_ball(self, x_m, y_m, vx_mps=0.0, vy_mps=0.0):
        with self.lock:
            self.ball = (x_m, y_m, vx_mps, vy_mps)

    def restart(self, x_m, y_m):
        """A restarted simulator: frames numbered from 0 again, the ball at rest at (x, y) m."""
        with self.lock:
            self.frame_number = 0
            self.ball = (x_m, y_m, 0.0, 0.0)

    def _on_place(self, request, response):
        with self.lock:
            self.requests.append(request)
            if request.place_ball:
                self.ball = (request.ball.x, request.ball.y, 0.0, 0.0)
        response.success = True
        response.message = 'placed'
        return response

    def _publish(self):
        msg = VisionFrame()
        msg.header.stamp = self.clock.now().to_msg()
        msg.header.frame_id = 'field'
        for team in (RobotObservation.TEAM_OURS, RobotObservation.TEAM_THEIRS):
            for robot_id in range(field.TEAM_SIZE):
                x = (-0.3 - 0.2 * robot_id) * (1 if team == RobotObservation.TEAM_OURS else -1)
                msg.robots.append(RobotObservation(team=team, id=robot_id, x=x, y=0.5,
                                                   heading=0.0, confidence=1.0, valid=True))
        with self.lock:
            x, y, vx, vy = self.ball
            msg.frame_number = self.frame_number
            self.frame_number += 1
        msg.ball.x, msg.ball.y, msg.ball.vx, msg.ball.vy = x, y, vx, vy
        msg.ball.confidence, msg.ball.valid = 1.0, True
        self.publisher.publish(msg)


def wait_for_stage(graph, stage, timeout_s, until=None):
    condition = until or (lambda m: m.stage == stage)
    return graph.collect(topics.REFEREE_STATE, RefereeState, qos=LATCHED, timeout_s=timeout_s,
                         until=condition)[-1]


def test_referee_node_restarts_counts_a_goal_once_and_latches_its_state(graph):
    sim = FakeSim(graph)
    graph.start('roboroos_sim', 'referee_node',
                params={'half_length_s': 30.0, 'goal_pause_s': 0.5, 'placement_s': 0.5,
                        'kickoff_first': 'theirs'})
    state = wait_for_stage(graph, RefereeState.STAGE_KICKOFF, 20.0)
    assert state.kickoff_side == RefereeState.SIDE_THEIRS and state.half == 1
    with sim.lock:
        first = sim.requests[0]
    assert len(first.robots) == 10 and first.place_ball
    assert (first.ball.x, first.ball.y) == (0.0, 0.0)

    sim.set_ball(0.1, 0.0, 0.5, 0.0)          # the kickoff is taken
    state = wait_for_stage(graph, RefereeState.STAGE_PLAY, 5.0)
    assert state.last_event == 'kickoff taken'

    inside_goal_x = field.FIELD_LENGTH_M / 2.0 + 0.08
    sim.set_ball(inside_goal_x, 0.05)         # in our attacking goal at +x, and it stays there
    state = wait_for_stage(graph, RefereeState.STAGE_HALT, 5.0)
    assert (state.score_ours, state.score_theirs) == (1, 0)
    assert state.last_event.startswith('goal ours')
    assert state.kickoff_side == RefereeState.SIDE_THEIRS
    # the restart places the ball at the centre again and hands the kickoff to theirs; while
    # the ball sat in the goal (HALT) it was not counted again
    messages = graph.collect(topics.REFEREE_STATE, RefereeState, qos=LATCHED, timeout_s=5.0,
                             until=lambda m: m.stage == RefereeState.STAGE_KICKOFF)
    assert all((m.score_ours, m.score_theirs) == (1, 0) for m in messages)
    assert messages[-1].kickoff_side == RefereeState.SIDE_THEIRS
    with sim.lock:
        assert len(sim.requests) == 2
        assert (sim.requests[1].ball.x, sim.requests[1].ball.y) == (0.0, 0.0)

    # a late joiner gets the current state at once from the latched publisher
    start = time.monotonic()
    late = graph.collect(topics.REFEREE_STATE, RefereeState, qos=LATCHED, count=1,
                         timeout_s=5.0)[0]
    assert time.monotonic() - start < 2.0
    assert late.score_ours == 1


def test_referee_node_restarts_play_when_the_simulator_restarted(graph):
    sim = FakeSim(graph)
    graph.start('roboroos_sim', 'referee_node',
                params={'half_length_s': 30.0, 'goal_pause_s': 0.5, 'placement_s': 0.5,
                        'drop_pause_s': 0.3})
    wait_for_stage(graph, RefereeState.STAGE_KICKOFF, 20.0)
    sim.set_ball(0.1, 0.0, 0.5, 0.0)
    wait_for_stage(graph, RefereeState.STAGE_PLAY, 5.0)
    sim.set_ball(-field.FIELD_LENGTH_M / 2.0 - 0.08, 0.0)    # their goal at -x
    state = wait_for_stage(graph, RefereeState.STAGE_KICKOFF, 10.0)
    assert (state.score_ours, state.score_theirs) == (0, 1)
    sim.set_ball(0.1, 0.0, 0.5, 0.0)
    wait_for_stage(graph, RefereeState.STAGE_PLAY, 5.0)
    sim.set_ball(0.4, 0.3, 0.3, 0.0)                          # in play, rolling
    with sim.lock:
        requests_before = len(sim.requests)

    sim.restart(0.03, 0.0)          # the new world: the ball at rest near the centre
    messages = graph.collect(
        topics.REFEREE_STATE, RefereeState, qos=LATCHED, timeout_s=10.0,
        until=lambda m: (m.stage == RefereeState.STAGE_PLAY
                         and m.last_event.startswith('drop ball')))
    stages = [m.stage for m in messages]
    halt = stages.index(RefereeState.STAGE_HALT)
    assert messages[halt].last_event == 'simulator restarted'
    placement = stages.index(RefereeState.STAGE_PLACEMENT, halt)
    assert messages[placement].last_event == 'drop ball at (0.00, 0.00) m'
    assert stages.index(RefereeState.STAGE_PLAY, placement) == len(messages) - 1
    assert all((m.score_ours, m.score_theirs) == (0, 1) for m in messages)
    assert messages[-1].time_left.sec == pytest.approx(messages[halt].time_left.sec, abs=1)
    with sim.lock:
        (drop,) = sim.requests[requests_before:]
    assert drop.place_ball and (drop.ball.x, drop.ball.y) == (0.0, 0.0)
