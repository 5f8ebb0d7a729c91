"""The camera's capture grid: exact deadlines, the scene interpolated to them (no ROS)."""
import math
import time

import numpy as np
import pytest

from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim.capture_grid import CaptureGrid, Scene, interpolate

PERIOD_S = 0.04


def moving_scene(stamp_s):
    """Robot 1 drives along x at 1 m/s turning at 2 rad/s; the ball rolls along y at 0.5 m/s."""
    t = stamp_s - 100.0
    robots = (RobotPose(Team.OURS, 1, -0.5 + t, 0.1, math.remainder(2.0 * t, 2 * math.pi)),
              RobotPose(Team.THEIRS, 0, 0.3, -0.2, 1.0))
    return Scene(stamp_s, robots, (0.2, -0.3 + 0.5 * t))


def captures_of(stamps, rate_hz=25.0, **options):
    grid = CaptureGrid(rate_hz, **options)
    frames = [f for s in stamps for f in grid.offer(moving_scene(float(s)))]
    return frames, grid


def test_jittery_ground_truth_gives_exact_40ms_captures_of_the_scene_then():
    rng = np.random.default_rng(1)
    # 50 Hz states stamped 0..25 ms late, as a loaded physics thread wakes up
    stamps = 100.0 + 0.02 * np.arange(500) + rng.uniform(0.0, 0.025, 500)
    stamps = np.maximum.accumulate(stamps + 1e-6 * np.arange(500))
    frames, grid = captures_of(stamps)
    times = np.array([f.stamp_s for f in frames])
    assert np.diff(times) == pytest.approx(np.full(times.size - 1, PERIOD_S), abs=1e-9)
    assert len(frames) == pytest.approx((stamps[-1] - stamps[0]) / PERIOD_S, abs=1.5)
    for frame in frames[1:]:
        truth = moving_scene(frame.stamp_s)
        robot, expected = frame.robots[0], truth.robots[0]
        assert math.hypot(robot.x_m - expected.x_m, robot.y_m - expected.y_m) < 1e-9
        assert abs(math.remainder(robot.heading_rad - expected.heading_rad, 2 * math.pi)) < 1e-3
        assert frame.ball_xy_m == pytest.approx(truth.ball_xy_m, abs=1e-9)
    assert grid.counts().missed_deadlines == 0


def test_a_long_gap_loses_its_frames_and_keeps_the_grid():
    stamps = np.concatenate([100.0 + 0.02 * np.arange(20), 100.6 + 0.02 * np.arange(20)])
    frames, grid = captures_of(stamps)
    index = (np.array([f.stamp_s for f in frames]) - 100.0) / PERIOD_S
    assert index == pytest.approx(np.round(index), abs=1e-6)      # never off the grid
    assert set(range(10, 16)).isdisjoint(np.round(index).astype(int))
    assert grid.counts().missed_deadlines == 6     # 100.40 .. 100.60 s: in a gap > 0.1 s


def test_slow_and_fast_ground_truth_keep_the_camera_rate():
    frames, _ = captures_of(100.0 + 0.1 * np.arange(11), max_gap_s=0.15)    # 10 Hz truth
    assert len(frames) == 26
    frames, _ = captures_of(100.0 + 0.01 * np.arange(401))                  # 100 Hz truth
    assert len(frames) == 101


def test_a_teleported_robot_is_drawn_where_it_is_not_half_way():
    before = Scene(10.0, (RobotPose(Team.OURS, 2, -1.0, 0.0, 0.0),), (0.0, 0.0))
    after = Scene(10.02, (RobotPose(Team.OURS, 2, 1.0, 0.0, 3.0),), (0.01, 0.0))
    early = interpolate(before, after, 10.005, max_speed_mps=10.0)
    late = interpolate(before, after, 10.015, max_speed_mps=10.0)
    assert early.robots[0].x_m == -1.0 and late.robots[0].x_m == 1.0
    assert early.ball_xy_m == pytest.approx((0.0025, 0.0))        # the ball did roll


def test_heading_interpolates_the_short_way_round():
    before = Scene(10.0, (RobotPose(Team.OURS, 2, 0.0, 0.0, 3.1),), None)
    after = Scene(10.02, (RobotPose(Team.OURS, 2, 0.0, 0.0, -3.1),), None)
    mid = interpolate(before, after, 10.01, max_speed_mps=10.0)
    assert abs(mid.robots[0].heading_rad) == pytest.approx(math.pi, abs=1e-9)
    assert mid.ball_xy_m is None


def test_stale_nan_and_backward_clock():
    grid = CaptureGrid(25.0)
    assert len(grid.offer(moving_scene(100.0))) == 1
    assert grid.offer(moving_scene(100.0)) == [] and grid.offer(moving_scene(99.99)) == []
    assert grid.offer(moving_scene(float('nan'))) == []
    assert grid.counts().stale == 3
    assert [f.stamp_s for f in grid.offer(moving_scene(50.0))] == [50.0]   # reset: new grid
    assert grid.offer(moving_scene(50.02)) == [] and len(grid.offer(moving_scene(50.04))) == 1


def test_bad_settings_are_rejected():
    for options, name in (({'rate_hz': 0.0}, 'rate_hz'), ({'rate_hz': 25.0, 'max_gap_s': 0.0},
                                                            'max_gap_s')):
        with pytest.raises(ValueError, match=name):
            CaptureGrid(**options)


def test_a_stamp_far_ahead_is_counted_not_walked_through_and_the_grid_restarts():
    grid = CaptureGrid(25.0)
    grid.offer(Scene(1000.0, (), None))
    started = time.perf_counter()
    assert grid.offer(Scene(2.0 ** 31, (), None)) == []          # a hostile stamp, 68 years on
    assert time.perf_counter() - started < 0.01
    assert grid.counts().missed_deadlines == int((2.0 ** 31 - 1000.0) / 0.04)
    assert grid.offer(Scene(1000.1, (), None)) != []             # the clock "went back": new grid
    exact = CaptureGrid(25.0)
    exact.offer(Scene(10.0, (), None))
    exact.offer(Scene(10.5, (), None))                        # 0.5 s gap: deadlines 1..12 lost
    assert exact.counts().missed_deadlines == 12
    assert [round(s.stamp_s, 3) for s in exact.offer(Scene(10.52, (), None))] == [10.52]
    assert [round(s.stamp_s, 3) for s in exact.offer(Scene(10.57, (), None))] == [10.56]
