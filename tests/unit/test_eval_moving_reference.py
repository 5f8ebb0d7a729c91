"""The motion-aware reference of the moving suite (roboroos_eval.moving_reference) on hand-made
trails: no obstacle gives the straight-line bound, a robot standing in the way or in the goal
for a while lengthens it, one that has left does not."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_eval import metrics as em
from roboroos_eval import tables
from roboroos_eval.moving_reference import (
    TIME_STEP_S,
    _free_reach_time_s,
    _grid,
    reference_time_s,
)

GOAL = field.world_to_cell(0.95, 0.1)
START = em.Sample(0.0, -0.95, 0.0, 0.0)


def standing(x_m, y_m, from_s=0.0, until_s=30.0):
    return [em.Sample(from_s, x_m, y_m, 0.0), em.Sample(until_s, x_m, y_m, 0.0)]


def test_no_obstacle_gives_the_straight_line_bound_whatever_the_heading():
    for heading in (0.0, 1.0, math.pi):
        start = em.Sample(0.0, -0.95, 0.0, heading)
        bound, _ = em.time_bound_s(start, GOAL, [])
        assert reference_time_s(start, GOAL, []) == pytest.approx(bound, abs=0.02)


def test_the_free_reach_time_is_the_bounds_turn_then_drive_at_every_lattice_point():
    start = em.Sample(0.0, -0.31, 0.12, 2.5)
    xs, ys = _grid()
    reach = _free_reach_time_s(xs, ys, start)
    for row, col in [(0, 0), (40, 100), (xs.shape[0] - 1, xs.shape[1] - 1), (57, 64)]:
        dx, dy = xs[row, col] - start.x_m, ys[row, col] - start.y_m
        turn = field.wrap_angle(math.atan2(dy, dx) - start.heading_rad)
        assert reach[row, col] == pytest.approx(
            em.turn_time_s(turn) + em.drive_time_s(math.hypot(dx, dy)), abs=1e-12)


def test_the_start_time_shifts_the_trails_not_the_answer():
    late = em.Sample(5.0, -0.95, 0.0, 0.0)
    trail = standing(0.95, 0.1, from_s=5.0, until_s=6.0) + [em.Sample(6.2, 0.95, 0.6, 0.0)]
    early = [[em.Sample(s.t_s - 5.0, s.x_m, s.y_m, 0.0) for s in trail]]
    assert reference_time_s(late, GOAL, [trail]) == pytest.approx(
        reference_time_s(START, GOAL, early))


def test_a_robot_standing_in_the_goal_cell_delays_the_arrival_until_it_leaves():
    free = reference_time_s(START, GOAL, [])
    # it stands in the goal cell until 3 s, then is 0.5 m away at 3.5 s
    trail = standing(0.95, 0.1, until_s=3.0) + [em.Sample(3.5, 0.95, 0.6, 0.0)]
    blocked = reference_time_s(START, GOAL, [trail])
    assert blocked > 3.0 > free + 0.5
    assert blocked < 3.5


def test_a_wall_of_robots_across_the_field_for_a_while_lengthens_it_by_the_wait():
    # eight robots 0.2 m apart close the whole width at x = 0 until 2 s, then leave at once
    # (a hand-made trail: 5 m off the table 50 ms later)
    wall = [standing(0.0, y, until_s=2.0) + [em.Sample(2.05, 0.0, 5.0, 0.0)]
            for y in np.arange(-0.7, 0.71, 0.2)]
    reference = reference_time_s(START, GOAL, wall)
    # the robot waits before the wall (0.12 m clearance) and drives the last ~0.95 m from there
    assert reference > 2.0 + 0.8
    assert reference < 2.0 + em.drive_time_s(1.1)


def test_a_parked_robot_is_never_faster_than_no_robot_and_a_standing_one_is_waited_for():
    free = reference_time_s(START, GOAL, [])
    assert reference_time_s(START, GOAL, [standing(0.0, 0.05)]) >= free
    # a robot on the line that has left before we get there changes nothing
    gone = standing(-0.5, 0.0, until_s=0.1) + [em.Sample(0.2, -0.5, 0.6, 0.0)]
    assert reference_time_s(START, GOAL, [gone]) == pytest.approx(free)


def test_a_robot_crossing_the_line_costs_the_oracle_no_more_than_a_short_detour():
    free = reference_time_s(START, GOAL, [])
    # it crosses x = 0 upward at 0.4 m/s, on the straight line (y ~ 0.03) at 1.1 s, when the
    # straight line's robot would be there too: knowing its trail, the oracle slips past
    crossing = [em.Sample(t, 0.0, 0.03 + 0.4 * (t - 1.1), 0.0) for t in np.arange(0.0, 3.6, 0.1)]
    reference = reference_time_s(START, GOAL, [crossing])
    assert free - 1e-9 <= reference < free + 4 * TIME_STEP_S


def test_no_arrival_within_the_search_is_nan():
    assert math.isnan(reference_time_s(START, GOAL, [standing(0.95, 0.1)], max_search_s=2.0))


def test_median_interval_holds_the_median_and_needs_two_values():
    values = [0.8, 0.9, 1.0, 0.85, 0.95, math.nan]
    text = tables.median_interval(values)
    low, high = (float(v) for v in text.strip('[]').split(','))
    assert low <= 0.9 <= high
    assert tables.median_interval([0.5]) == '–'


def test_a_contact_counts_as_unseen_when_the_last_packet_before_had_the_robot_invalid():
    from roboroos_eval.runs import _seen_before
    from roboroos_msgs.msg import RfPacket, RobotObservation

    def packet(valid):
        return RfPacket(robots=[RobotObservation(team=1, id=3, valid=valid)])
    contact = em.Contact(2.0, 'theirs 3', 0.5, 0.0)
    assert _seen_before([(1.0, packet(False)), (1.9, packet(True))], contact)
    assert not _seen_before([(1.0, packet(True)), (1.9, packet(False)), (2.1, packet(True))],
                            contact)
    assert _seen_before([], contact)
