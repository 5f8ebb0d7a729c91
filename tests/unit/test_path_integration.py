"""Path integration (section 3.3): a 120 ms old vision pose brought up to now."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_robot.path_integration import PathIntegrator, Pose


def arc_pose(t_s, speed_mps=1.0, turn_radps=1.5):
    """True pose on a circular arc starting at the origin facing +x."""
    heading = turn_radps * t_s
    radius = speed_mps / turn_radps
    return Pose(radius * math.sin(heading), radius * (1 - math.cos(heading)), heading)


def drive(integrator, seconds, speed_mps=1.0, turn_radps=1.5, rng=None):
    """Record the odometry of the arc at ~1 kHz with irregular ticks; returns the end time (s)."""
    t_s = 0.0
    while t_s < seconds:
        integrator.record(int(t_s * 1e9), speed_mps * t_s, turn_radps * t_s)
        t_s += 0.001 if rng is None else rng.uniform(0.0005, 0.004)
    return t_s


def error(a, b):
    return math.hypot(a.x_m - b.x_m, a.y_m - b.y_m), abs(a.heading_rad - b.heading_rad)


def test_compensation_reduces_pose_error_at_120_ms_latency():
    rng = np.random.default_rng(7)
    integrator = PathIntegrator(history_s=0.5)
    now_s = drive(integrator, 1.0, rng=rng)
    now_s = integrator._times[-1] * 1e-9
    capture_s = now_s - 0.120
    vision = arc_pose(capture_s)
    truth = arc_pose(now_s)
    raw_pos, raw_head = error(vision, truth)
    fixed = integrator.compensate(vision, int(capture_s * 1e9))
    pos, head = error(fixed, truth)
    assert raw_pos > 0.1 and raw_head > 0.15           # 120 mm at 1 m/s: two cells
    assert pos < 0.01 and head < 0.01
    assert pos < raw_pos / 10


def test_switched_off_returns_the_vision_pose():
    integrator = PathIntegrator(enabled=False)
    drive(integrator, 0.5)
    vision = Pose(0.1, 0.2, 0.3)
    assert integrator.compensate(vision, int(0.3e9)) == vision


def test_no_history_after_capture_changes_nothing():
    integrator = PathIntegrator()
    drive(integrator, 0.2)
    vision = Pose(0.1, 0.2, 0.3)
    assert integrator.compensate(vision, int(5e9)) == vision


def test_history_is_trimmed_to_about_its_length():
    integrator = PathIntegrator(history_s=0.5)
    drive(integrator, 3.0)
    assert 500 <= len(integrator) <= 700


def test_stationary_robot_is_not_moved():
    integrator = PathIntegrator()
    for tick in range(300):
        integrator.record(tick * 1_000_000, 2.0, -1.0)
    vision = Pose(-0.5, 0.4, 1.0)
    fixed = integrator.compensate(vision, 100_000_000)
    assert fixed.x_m == pytest.approx(-0.5) and fixed.heading_rad == pytest.approx(1.0)


def _summed_one_by_one(pose, forward, rotation):
    """The module docstring's sums, sample after sample."""
    x, y, heading = pose.x_m, pose.y_m, pose.heading_rad
    for index in range(1, len(forward)):
        ds, dtheta = forward[index] - forward[index - 1], rotation[index] - rotation[index - 1]
        mid = heading + dtheta / 2.0
        x += ds * math.cos(mid)
        y += ds * math.sin(mid)
        heading += dtheta
    return x, y, heading


def test_compensation_is_the_sums_of_the_docstring_value_for_value():
    rng = np.random.default_rng(4)
    for _ in range(200):
        integrator = PathIntegrator()
        forward, rotation, times = [0.0], [0.0], [0]
        for _ in range(int(rng.integers(2, 300))):
            standing = rng.random() < 0.3          # runs of samples without motion
            forward.append(forward[-1] + (0.0 if standing else rng.uniform(-1e-3, 3e-3)))
            rotation.append(rotation[-1] + (0.0 if standing else rng.uniform(-5e-3, 5e-3)))
            times.append(times[-1] + int(rng.integers(500_000, 1_500_000)))
        for time_ns, f, r in zip(times, forward, rotation, strict=True):
            integrator.record(time_ns, f, r)
        pose = Pose(*rng.choice([0.0, -0.0, 0.3, -1.2], 2), float(rng.choice([0.0, 2.0])))
        capture = int(rng.integers(0, times[-1]))
        first = max(np.searchsorted(times, capture, side='right') - 1, 0)
        x, y, heading = _summed_one_by_one(pose, forward[first:], rotation[first:])
        got = integrator.compensate(pose, capture)
        assert (got.x_m, got.y_m) == (x, y)
        assert got.heading_rad == field.wrap_angle(heading)
