"""The placement queue: requests from other threads reach the world when its owner applies them."""
import math
import threading

import pytest

from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim import world
from roboroos_sim.placements import Placement, PlacementQueue


def make_placement(x_m=0.2, team=Team.OURS, robot_id=4, ball_xy_m=(-0.3, -0.1),
                   ball_velocity_mps=(0.0, 0.0)) -> Placement:
    return Placement(robots=(RobotPose(team, robot_id, x_m, 0.3, 0.5),), ball_xy_m=ball_xy_m,
                     ball_velocity_mps=ball_velocity_mps)


def test_a_submitted_placement_waits_for_apply_pending_and_then_reports_what_it_placed():
    w = world.World()
    before = w.robot_state(Team.OURS, 4)
    placements = PlacementQueue()
    pending = placements.submit(make_placement(ball_velocity_mps=(0.5, 0.0)))
    assert not pending.done() and not pending.succeeded()
    assert w.robot_state(Team.OURS, 4) == before          # nothing moves until the owner applies
    assert placements.apply_pending(w) == 1
    assert pending.done() and pending.succeeded() and pending.error is None
    assert pending.message() == 'placed 1 robots and the ball'
    state = w.robot_state(Team.OURS, 4)
    assert (state.x_m, state.y_m, state.heading_rad) == pytest.approx((0.2, 0.3, 0.5))
    ball = w.ball_state()
    assert (ball.x_m, ball.y_m, ball.vx_mps, ball.vy_mps) == pytest.approx((-0.3, -0.1, 0.5, 0.0))
    assert placements.apply_pending(w) == 0               # each placement is applied once


def test_placements_apply_in_order_and_a_refused_one_does_not_stop_the_rest():
    w = world.World()
    placements = PlacementQueue()
    first = placements.submit(make_placement(x_m=0.1, ball_xy_m=None))
    bad = placements.submit(make_placement(x_m=math.nan))
    last = placements.submit(make_placement(x_m=0.6, ball_xy_m=None))
    assert placements.apply_pending(w) == 3
    assert first.succeeded() and first.message() == 'placed 1 robots'
    assert bad.done() and not bad.succeeded() and 'non-finite' in bad.message()
    assert last.succeeded()
    assert w.robot_state(Team.OURS, 4).x_m == pytest.approx(0.6)   # the later one wins


def test_an_unknown_robot_is_refused_with_the_worlds_error():
    placements = PlacementQueue()
    pending = placements.submit(make_placement(robot_id=7))
    placements.apply_pending(world.World())
    assert not pending.succeeded() and 'no robot' in pending.error


def test_a_requester_on_another_thread_is_answered_when_the_owner_applies():
    w = world.World()
    placements = PlacementQueue()
    answers = []
    submitted = threading.Event()

    def request():
        pending = placements.submit(make_placement())
        submitted.set()
        answers.append((pending.wait(5.0), pending.message()))

    requester = threading.Thread(target=request)
    requester.start()
    assert submitted.wait(5.0)
    placements.apply_pending(w)
    requester.join(5.0)
    assert answers == [(True, 'placed 1 robots and the ball')]


def test_waiting_without_an_owner_times_out():
    pending = PlacementQueue().submit(make_placement())
    assert pending.wait(0.01) is False
    assert pending.message() == 'not applied yet'
