"""Schemas (section 3.1): limits respected, lengths honoured, smooth switching."""
import math

import numpy as np
import pytest

from roboroos_robot import schemas
from roboroos_robot.schemas import Odometry, SchemaKind, SchemaRunner

LIMITS = schemas.RunnerLimits(forward_decel_mps2=2.0, rotation_decel_radps2=20.0)


def run(runner, odometry, seconds, dt_s=0.001, rng=None):
    """Perfect tracking: odometry integrates the set-points. Returns (odometry, trace)."""
    trace = []
    elapsed = 0.0
    while elapsed < seconds:
        step = dt_s if rng is None else dt_s * rng.uniform(0.5, 3.0)
        point = runner.step(step, odometry)
        odometry = Odometry(odometry.forward_m + point.forward_mps * step,
                            odometry.rotation_rad + point.rotation_radps * step)
        trace.append((step, point.forward_mps, point.rotation_radps))
        elapsed += step
    return odometry, np.array(trace)


@pytest.mark.parametrize('length_m,speed_mps,accel_mps2', [
    (1.0, 1.0, 2.0),       # trapezoid: reaches 1 m/s
    (0.1, 1.0, 2.0),       # triangle: too short to reach it
    (-0.5, 0.8, 3.0),      # backwards
    (0.36, 3.0, 3.0),      # the paper's kick
])
def test_traverse_respects_limits_and_stops_at_its_length(length_m, speed_mps, accel_mps2):
    runner = SchemaRunner(LIMITS)
    start = Odometry(5.0, 1.0)
    runner.switch(schemas.traverse(length_m, speed_mps, accel_mps2), start)
    end, trace = run(runner, start, 3.0)
    speeds = trace[:, 1]
    assert np.abs(speeds).max() <= speed_mps + 1e-9
    accel = np.abs(np.diff(speeds)) / trace[1:, 0]
    assert accel.max() <= accel_mps2 + 1e-6
    assert end.forward_m - start.forward_m == pytest.approx(length_m, abs=1e-3)
    assert speeds[-1] == 0.0 and runner.finished
    peak = min(speed_mps, math.sqrt(accel_mps2 * abs(length_m)))
    assert np.abs(speeds).max() == pytest.approx(peak, rel=0.02)


def test_align_turns_by_its_length_with_measured_irregular_ticks():
    runner = SchemaRunner(LIMITS)
    start = Odometry(0.0, 0.0)
    runner.switch(schemas.align(-math.pi / 2, 6.0, 30.0), start)
    end, trace = run(runner, start, 2.0, rng=np.random.default_rng(3))
    assert end.rotation_rad == pytest.approx(-math.pi / 2, abs=0.01)
    assert np.abs(trace[:, 2]).max() <= 6.0 + 1e-9
    assert np.all(trace[:, 1] == 0.0)
    assert runner.schema.kind == SchemaKind.ALIGN and trace[-1, 2] == 0.0


def test_halt_decelerates_to_rest_without_exceeding_its_deceleration():
    runner = SchemaRunner(LIMITS)
    odometry = Odometry(0.0, 0.0)
    runner.switch(schemas.traverse(10.0, 1.0, 2.0), odometry)
    odometry, _ = run(runner, odometry, 1.0)
    assert runner.set_point.forward_mps == pytest.approx(1.0)
    runner.switch(schemas.halt(3.0), odometry)
    _, trace = run(runner, odometry, 0.5)
    decel = -np.diff(np.concatenate([[1.0], trace[:, 1]])) / trace[:, 0]
    assert decel.max() <= 3.0 + 1e-6
    assert trace[-1, 1] == 0.0
    assert runner.finished


def test_switch_mid_motion_has_no_velocity_jump():
    runner = SchemaRunner(LIMITS)
    odometry = Odometry(0.0, 0.0)
    runner.switch(schemas.traverse(2.0, 1.0, 2.0), odometry)
    odometry, first = run(runner, odometry, 0.6)
    before = runner.set_point
    runner.switch(schemas.align(math.pi / 2, 6.0, 30.0), odometry)
    odometry, second = run(runner, odometry, 0.8)
    runner.switch(schemas.traverse(0.3, 1.0, 2.0), odometry)
    _, third = run(runner, odometry, 1.0)
    trace = np.concatenate([first, second, third])
    jumps_v = np.abs(np.diff(trace[:, 1]))
    jumps_w = np.abs(np.diff(trace[:, 2]))
    assert jumps_v.max() <= 2.0 * 0.001 + 1e-9
    assert jumps_w.max() <= 30.0 * 0.001 + 1e-9
    assert abs(second[0, 1] - before.forward_mps) <= 2.0 * 0.001 + 1e-9


def test_shortened_length_mid_motion_still_stops_smoothly():
    runner = SchemaRunner(LIMITS)
    odometry = Odometry(0.0, 0.0)
    runner.switch(schemas.traverse(2.0, 1.0, 2.0), odometry)
    odometry, _ = run(runner, odometry, 0.8)
    runner.switch(schemas.traverse(0.3, 1.0, 2.0), odometry)
    start = odometry.forward_m
    odometry, trace = run(runner, odometry, 1.0)
    assert odometry.forward_m - start == pytest.approx(0.3, abs=2e-3)
    assert np.abs(np.diff(trace[:, 1])).max() <= 2.0 * 0.001 + 1e-9


def test_bad_schema_parameters_are_refused():
    runner = SchemaRunner(LIMITS)
    with pytest.raises(ValueError):
        runner.switch(schemas.traverse(1.0, 0.0, 2.0), Odometry(0.0, 0.0))
    with pytest.raises(ValueError):
        runner.switch(schemas.traverse(math.nan, 1.0, 2.0), Odometry(0.0, 0.0))
