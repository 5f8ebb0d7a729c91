"""The Curve schema (beyond the paper, section 4.3): limits, hand-over, length, navigation."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_robot import navigation, occupancy_grid, schemas
from roboroos_robot.schemas import Odometry, SchemaKind, SchemaRunner

V_MAX, A_MAX = 1.0, 2.0
W_MAX, A_W = 8.0, 40.0
LATERAL = 3.0
TOL = 1e-9
TURN_60_RAD = math.radians(60.0)


def make_curve(length_m=1.0, turn_rad=TURN_60_RAD, lateral=LATERAL, turn_distance_m=0.15):
    return schemas.curve(length_m, turn_rad, V_MAX, A_MAX, W_MAX, A_W, lateral, turn_distance_m)


class IdealRobot:
    """Odometry that follows the set-points exactly (integrated each tick)."""

    def __init__(self):
        self.forward_m = 0.0
        self.rotation_rad = 0.0

    @property
    def odometry(self):
        return Odometry(self.forward_m, self.rotation_rad)

    def move(self, point, dt_s):
        self.forward_m += point.forward_mps * dt_s
        self.rotation_rad += point.rotation_radps * dt_s


def run(runner, robot, ticks, dt_s=0.001, rng=None):
    points = []
    for _ in range(ticks):
        dt = dt_s if rng is None else float(rng.uniform(0.2e-3, 5e-3))
        point = runner.step(dt, robot.odometry)
        robot.move(point, dt)
        points.append((dt, point.forward_mps, point.rotation_radps))
    return np.array(points)


def assert_within_limits(points, v0=0.0, w0=0.0, lateral=LATERAL):
    dt, v, w = points[:, 0], points[:, 1], points[:, 2]
    assert np.abs(v).max() <= V_MAX + TOL
    assert np.abs(w).max() <= W_MAX + TOL
    assert np.abs(v * w).max() <= lateral + 1e-6
    dv = np.abs(np.diff(np.concatenate(([v0], v))))
    dw = np.abs(np.diff(np.concatenate(([w0], w))))
    assert (dv <= A_MAX * dt + TOL).all()
    assert (dw <= A_W * dt + TOL).all()


def start_at_speed(runner, robot, speed_mps=1.0):
    """Traverse until the set-point reaches speed_mps."""
    runner.switch(schemas.traverse(5.0, speed_mps, A_MAX), robot.odometry)
    for _ in range(5000):
        point = runner.step(0.001, robot.odometry)
        robot.move(point, 0.001)
        if point.forward_mps >= speed_mps:
            return point
    raise AssertionError('Traverse never reached its speed')


@pytest.mark.parametrize('turn_deg', [15.0, 45.0, -90.0, 100.0])
def test_curve_from_full_speed_respects_every_limit(turn_deg):
    runner, robot = SchemaRunner(schemas.RunnerLimits(3.0, 40.0)), IdealRobot()
    start = start_at_speed(runner, robot)
    runner.switch(make_curve(1.0, math.radians(turn_deg)), robot.odometry)
    points = run(runner, robot, 3000)
    assert_within_limits(points, start.forward_mps, start.rotation_radps)
    turning = points[:, 2] != 0.0
    assert points[turning, 1].min() > 0.1    # momentum carried: never stops in the turn
    assert np.abs(points[:, 1] * points[:, 2]).max() > 0.5 * LATERAL or abs(turn_deg) < 20


def test_curve_limits_hold_with_irregular_ticks():
    rng = np.random.default_rng(8)
    runner, robot = SchemaRunner(schemas.RunnerLimits(3.0, 40.0)), IdealRobot()
    start = start_at_speed(runner, robot)
    runner.switch(make_curve(0.8, math.radians(-70.0)), robot.odometry)
    points = run(runner, robot, 1500, rng=rng)
    assert_within_limits(points, start.forward_mps, start.rotation_radps)


def test_a_tighter_lateral_limit_slows_the_turn():
    speeds = {}
    for lateral in (1.0, 3.0):
        runner, robot = SchemaRunner(schemas.RunnerLimits(3.0, 40.0)), IdealRobot()
        start_at_speed(runner, robot)
        runner.switch(make_curve(1.0, math.radians(60.0), lateral=lateral), robot.odometry)
        points = run(runner, robot, 400)
        assert np.abs(points[:, 1] * points[:, 2]).max() <= lateral + 1e-6
        speeds[lateral] = points[:, 1].min()
    assert speeds[1.0] < speeds[3.0]


def test_curve_ends_at_its_length_and_turn():
    runner, robot = SchemaRunner(schemas.RunnerLimits(3.0, 40.0)), IdealRobot()
    start_at_speed(runner, robot, 0.6)
    begin = robot.odometry
    runner.switch(make_curve(0.5, math.radians(45.0)), begin)
    points = run(runner, robot, 4000)
    assert runner.finished
    assert robot.forward_m - begin.forward_m == pytest.approx(0.5, abs=2e-3)
    assert robot.rotation_rad - begin.rotation_rad == pytest.approx(math.radians(45.0), abs=2e-3)
    assert points[-1, 1] == 0.0 and points[-1, 2] == 0.0


def test_curve_from_rest_turns_and_drives():
    runner, robot = SchemaRunner(schemas.RunnerLimits(3.0, 40.0)), IdealRobot()
    runner.switch(make_curve(0.3, math.radians(-30.0)), robot.odometry)
    points = run(runner, robot, 3000)
    assert_within_limits(points)
    assert runner.finished and robot.forward_m == pytest.approx(0.3, abs=2e-3)
    assert robot.rotation_rad == pytest.approx(math.radians(-30.0), abs=2e-3)


def test_switching_traverse_curve_align_halt_mid_motion_never_jumps():
    runner, robot = SchemaRunner(schemas.RunnerLimits(3.0, 40.0)), IdealRobot()
    sequence = [(schemas.traverse(2.0, V_MAX, A_MAX), 500),
                (make_curve(1.0, math.radians(80.0)), 120),
                (schemas.align(math.radians(-60.0), W_MAX, A_W), 60),
                (make_curve(1.0, math.radians(-40.0)), 200),
                (schemas.traverse(1.0, V_MAX, A_MAX), 100),
                (schemas.halt(3.0), 800)]
    previous = (0.0, 0.0)
    for schema, ticks in sequence:
        runner.switch(schema, robot.odometry)
        assert (runner.set_point.forward_mps, runner.set_point.rotation_radps) == previous
        points = run(runner, robot, ticks)
        # per tick: at most the largest deceleration/acceleration of any schema in play
        dv = np.abs(np.diff(np.concatenate(([previous[0]], points[:, 1]))))
        dw = np.abs(np.diff(np.concatenate(([previous[1]], points[:, 2]))))
        assert dv.max() <= 3.0 * 0.001 + TOL, schema.kind.name
        assert dw.max() <= 40.0 * 0.001 + TOL, schema.kind.name
        assert np.abs(points[:, 1]).max() <= V_MAX + TOL
        previous = (points[-1, 1], points[-1, 2])
    assert previous == (0.0, 0.0) and runner.finished


def test_curve_refuses_bad_limits():
    runner = SchemaRunner(schemas.RunnerLimits())
    with pytest.raises(ValueError, match='CURVE'):
        runner.switch(schemas.Schema(SchemaKind.CURVE, 1.0, 1.0, 1.0), Odometry(0.0, 0.0))
    with pytest.raises(ValueError, match='CURVE'):
        runner.switch(make_curve(lateral=0.0), Odometry(0.0, 0.0))


def _open_grid():
    return occupancy_grid.build_obstacles([], occupancy_grid.GridConfig())


def test_curve_mode_curves_moderate_turns_and_aligns_large_ones():
    config = navigation.NavConfig(motion_mode='curve')
    goal = field.world_to_cell(0.9, 0.0)
    x, y = field.cell_centre(field.world_to_cell(0.0, 0.0))
    for heading_deg, kind in ((0.0, SchemaKind.CURVE), (40.0, SchemaKind.CURVE),
                              (-90.0, SchemaKind.CURVE), (150.0, SchemaKind.ALIGN)):
        decision = navigation.navigate(x, y, math.radians(heading_deg), goal, _open_grid(), config)
        assert decision.schema.kind == kind, heading_deg
        if kind == SchemaKind.CURVE:
            assert decision.schema.curve.turn_rad == pytest.approx(-math.radians(heading_deg))
            assert decision.schema.length > 0.5


def test_paper_mode_is_unchanged_by_the_new_fields():
    goal = field.world_to_cell(0.9, 0.0)
    x, y = field.cell_centre(field.world_to_cell(0.0, 0.0))
    paper = navigation.navigate(x, y, math.radians(40.0), goal, _open_grid(),
                                navigation.NavConfig())
    assert paper.schema.kind == SchemaKind.ALIGN and paper.schema.curve is None
