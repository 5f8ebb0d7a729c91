"""The evaluation measures: bound, collisions, boundary events, kicks (roboroos_eval.metrics)."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_eval import metrics as em


def test_straight_path_time_is_ramp_plus_cruise():
    assert em.drive_time_s(0.1) == pytest.approx(math.sqrt(2 * 0.1 / 3.6))
    ramp = 1.0 / (2 * 3.6)
    assert em.drive_time_s(2.0) == pytest.approx(1.0 / 3.6 + (2.0 - ramp) / 1.0)


def test_turn_on_the_spot_is_limited_by_wheel_acceleration_and_speed():
    # alpha = 2 * 3.6 / 0.10 = 72 rad/s^2, omega = 20 rad/s: 90 degrees is bang-bang
    assert em.turn_time_s(math.pi / 2) == pytest.approx(2 * math.sqrt((math.pi / 2) / 72.0))
    assert em.turn_time_s(-math.pi / 2) == em.turn_time_s(math.pi / 2)
    assert em.turn_time_s(0.0) == 0.0


def test_turn_and_drive_times_of_arrays_equal_those_of_each_float():
    # the motion-aware reference takes them over its whole lattice (moving_reference.py)
    angles = np.array([[-3.0, -0.1, 0.0], [0.5, 1.5, math.pi]])
    lengths = np.array([0.0, 0.05, 1.0 / 7.2, 0.5, 2.0])
    turns, drives = em.turn_time_s(angles), em.drive_time_s(lengths)
    assert turns.shape == angles.shape and drives.shape == lengths.shape
    assert turns.tolist() == [[em.turn_time_s(float(a)) for a in row] for row in angles]
    assert drives.tolist() == [em.drive_time_s(float(d)) for d in lengths]
    assert type(em.turn_time_s(0.5)) is float and type(em.drive_time_s(0.5)) is float


def test_shortest_path_goes_round_an_obstacle_and_is_never_longer_than_a_real_detour():
    goal = field.world_to_cell(1.0, 0.0)
    box = em.cell_box(goal)
    free, _ = em.shortest_path((-1.0, 0.0), box, [])
    assert free == pytest.approx(box[0] - (-1.0))
    around, waypoints = em.shortest_path((-1.0, 0.0), box, [(0.0, 0.0)])
    assert around > free
    # a detour via (0, +-clearance) is feasible, so the shortest path is at most that long
    detour = 2 * math.hypot(1.0, em.OBSTACLE_CLEARANCE_M) - (1.0 - box[0])
    assert around <= detour + 1e-6
    for x, y in waypoints:
        assert math.hypot(x, y) >= em.OBSTACLE_CLEARANCE_M * math.cos(math.pi / 24) - 1e-9


def test_time_bound_adds_the_initial_turn():
    goal = field.world_to_cell(1.0, 0.0)
    facing, length = em.time_bound_s(em.Sample(0, -1.0, 0.0, 0.0), goal, [])
    behind, _ = em.time_bound_s(em.Sample(0, -1.0, 0.0, math.pi), goal, [])
    assert facing == pytest.approx(em.drive_time_s(length))
    assert behind == pytest.approx(facing + em.turn_time_s(math.pi))


def test_footprints_touch_face_to_face_and_not_a_little_apart():
    a = em.Sample(0, 0.0, 0.0, 0.0)
    touching = em.Sample(0, field.ROBOT_LENGTH_M, 0.0, 0.0)
    apart = em.Sample(0, field.ROBOT_LENGTH_M + 0.02, 0.0, 0.0)
    diagonal = em.Sample(0, 0.16, 0.16, math.pi / 4)
    assert em.footprint_gap_m(a, touching) == pytest.approx(0.0, abs=1e-9)
    assert em.footprint_gap_m(a, apart) == pytest.approx(0.02)
    assert em.footprint_gap_m(a, diagonal) > 0.0


def test_contact_episodes_count_each_touch_once():
    me = [em.Sample(t * 0.1, -0.3 + 0.05 * t, 0.0, 0.0) for t in range(12)]
    # the parked robot is reached at t = 0.3 s and stays touched; a second robot never is
    parked = [em.Sample(s.t_s, 0.0, 0.0, 0.0) for s in me]
    far = [em.Sample(s.t_s, 0.0, 0.6, 0.0) for s in me]
    me = [em.Sample(s.t_s, min(s.x_m, -field.ROBOT_LENGTH_M), 0.0, 0.0) for s in me]
    episodes = em.contact_episodes(me, {'theirs 1': parked, 'theirs 2': far})
    assert [c.other for c in episodes] == ['theirs 1']
    assert episodes[0].t_s == pytest.approx(0.3)
    assert episodes[0].ours_drove_in and episodes[0].ours_closing_mps == pytest.approx(0.5)
    # the same contact with the other robot driving into ours, which stands
    standing = [em.Sample(s.t_s, -field.ROBOT_LENGTH_M, 0.0, 0.0) for s in me]
    coming = [em.Sample(s.t_s, max(0.3 - 0.05 * k, 0.0), 0.0, 0.0) for k, s in enumerate(me)]
    hit = em.contact_episodes(standing, {'theirs 1': coming})
    assert len(hit) == 1 and not hit[0].ours_drove_in and hit[0].theirs_closing_mps > 0.4
    # jostling (touch, 1 cm apart, touch again) is one episode; 5 cm apart ends it
    jostle = [em.Sample(s.t_s, g, 0.0, 0.0)
              for s, g in zip(me, [0.0, 0.01, 0.0, 0.01, 0.05, 0.0] * 2, strict=False)]
    mine = [em.Sample(s.t_s, -field.ROBOT_LENGTH_M, 0.0, 0.0) for s in jostle]
    assert len(em.contact_episodes(mine, {'theirs 1': jostle})) == 3   # two 5 cm breaks


def _turning_trail(profile):
    """A trail at 100 Hz whose turn rate follows profile(t)."""
    trail, heading = [], 0.0
    for k in range(300):
        t = k * 0.01
        heading += profile(t) * 0.01
        trail.append(em.Sample(t, t, 0.0, field.wrap_angle(heading)))
    return trail


def test_a_zigzag_is_a_boundary_event_and_one_smooth_turn_is_not():
    zigzag = _turning_trail(lambda t: 6.0 if 0.5 <= t < 0.6 else (-6.0 if 0.8 <= t < 0.9 else 0))
    turns = em.abrupt_turns(zigzag)
    assert [round(t, 2) for t, _ in turns] == [0.49, 0.79]
    assert [change for _, change in turns] == [pytest.approx(0.6), pytest.approx(-0.6)]
    assert em.boundary_events(zigzag) == [turns[0][0]]
    slow = _turning_trail(lambda t: 1.0 if t < 2.0 else 0.0)     # 115 degrees, but gently
    assert em.abrupt_turns(slow) == [] and em.boundary_events(slow) == []
    apart = _turning_trail(lambda t: 6.0 if 0.2 <= t < 0.3 else (-6.0 if 1.5 <= t < 1.6 else 0))
    assert len(em.abrupt_turns(apart)) == 2 and em.boundary_events(apart) == []


def test_find_kick_measures_the_ball_direction_after_contact():
    robot, ball = [], []
    for k in range(60):
        t = k * 0.02
        x = -0.3 + 1.0 * t if t < 0.2 else -0.1 + 0.5 * (t - 0.2)
        robot.append(em.Sample(t, x, 0.0, 0.0))
        contact_x = -0.3 + 1.0 * 0.2 + field.ROBOT_LENGTH_M / 2 + field.BALL_RADIUS_M
        if t < 0.2:
            ball.append(em.BallSample(t, contact_x, 0.0))
        else:   # kicked at 2 m/s, 5 degrees left
            d = 2.0 * (t - 0.2)
            ball.append(em.BallSample(t, contact_x + d * math.cos(0.0873),
                                      d * math.sin(0.0873)))
    kick = em.find_kick(robot, ball)
    assert kick is not None and kick.t_s == pytest.approx(0.2, abs=0.05)
    assert kick.speed_mps == pytest.approx(2.0, rel=0.01)
    error = em.kick_error_rad(kick, (kick.ball_xy_m[0] + 1.0, kick.ball_xy_m[1]))
    assert math.degrees(error) == pytest.approx(5.0, abs=0.01)
    assert em.find_kick([em.Sample(s.t_s, -1.0, 0.5, 0.0) for s in robot], ball) is None


def test_interpolate_pose_between_samples_and_across_the_wrap():
    trail = [em.Sample(0.0, 0.0, 0.0, math.pi - 0.1), em.Sample(1.0, 1.0, 2.0, -math.pi + 0.1)]
    mid = em.interpolate_pose(trail, 0.5)
    assert (mid.x_m, mid.y_m) == (0.5, 1.0)
    assert abs(field.wrap_angle(mid.heading_rad - math.pi)) < 1e-9
    assert em.interpolate_pose(trail, 1.5) is None


def test_find_kick_of_a_rolling_ball_takes_the_direction_after_the_hit():
    """The ball rolls at the robot (-x, 0.5 m/s) and is hit at t = 0.3 s to 2 m/s, 5 deg left:
    the measured direction is the one after the hit, not the roll before it."""
    robot, ball = [], []
    contact_gap = field.ROBOT_LENGTH_M / 2 + field.BALL_RADIUS_M
    for k in range(80):
        t = k * 0.01
        rx = -0.3 + 0.8 * t
        robot.append(em.Sample(t, rx, 0.0, 0.0))
        if t < 0.3:
            ball.append(em.BallSample(t, -0.3 + 0.8 * 0.3 + contact_gap + 0.5 * (0.3 - t), 0.0))
        else:
            d = 2.0 * (t - 0.3)
            ball.append(em.BallSample(t, -0.06 + contact_gap + d * math.cos(0.0873),
                                      d * math.sin(0.0873)))
    kick = em.find_kick(robot, ball)
    assert kick is not None
    assert math.degrees(kick.direction_rad) == pytest.approx(5.0, abs=0.01)
    assert kick.speed_mps == pytest.approx(2.0, rel=0.01)
    # a ball the robot only pushes along at its own speed is no kick
    pushed = [em.BallSample(s.t_s, s.x_m + contact_gap, 0.0) for s in robot]
    assert em.find_kick(robot, pushed) is None


def test_find_kick_with_thump_times_skips_a_touch_before_the_thump():
    """A robot that brushes the ball at t = 0.2 s before its kick case 1 (reported at 0.9 s)
    and kicks at 1.0 s: only the touch after the thump is the kick."""
    robot, ball = [], []
    contact_gap = field.ROBOT_LENGTH_M / 2 + field.BALL_RADIUS_M
    for k in range(150):
        t = k * 0.01
        robot.append(em.Sample(t, -0.5 + 1.0 * t, 0.0, 0.0))
        if t < 0.2:
            ball.append(em.BallSample(t, -0.3 + contact_gap, 0.0))
        elif t < 1.0:   # the brush sends it off 60 deg left, slowly
            d = 0.4 * (t - 0.2)
            ball.append(em.BallSample(t, -0.3 + contact_gap + 0.5 * d, 0.866 * d))
        else:           # placed back in front of the robot for the real kick, 5 deg left
            d = 2.0 * (t - 1.0)
            ball.append(em.BallSample(t, 0.5 + contact_gap + d * math.cos(0.0873),
                                      d * math.sin(0.0873)))
    first = em.find_kick(robot, ball)
    assert first is not None and first.t_s == pytest.approx(0.2, abs=0.05)
    kick = em.find_kick(robot, ball, thump_times_s=[0.9])
    assert kick is not None and kick.t_s == pytest.approx(1.0, abs=0.05)
    assert math.degrees(kick.direction_rad) == pytest.approx(5.0, abs=0.05)
    assert em.find_kick(robot, ball, thump_times_s=[]) is None
