"""Look-ahead steering (beyond the paper, section 4.1's boundary effects) and the closed-loop
comparison of the paper's navigation with Curve + look-ahead (test_robot_closed_loop's robot)."""
import collections
import math

import numpy as np
import pytest
from test_robot_closed_loop import ROBOT_ID, SimRobot

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import flood_fill, navigation, occupancy_grid, schemas, servo
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator
from roboroos_robot.schema_loop import SchemaLoop

PAPER = navigation.NavConfig()
IMPROVED = navigation.NavConfig(motion_mode='curve', look_ahead_cells=3)


def make_grid(*robots_xy):
    config = occupancy_grid.GridConfig()
    return occupancy_grid.build_obstacles(
        [occupancy_grid.Obstacle(x, y, config.robot_clearance_m) for x, y in robots_xy], config)


def steer(x_m, y_m, heading_rad, goal, obstacles, cells):
    """(direction rad, target cell, descent path) the look-ahead picks; cells=0: the paper's."""
    values = flood_fill.flood_fill(obstacles, goal)
    here = field.world_to_cell(x_m, y_m)
    first = flood_fill.choose_next_cell(values, obstacles, here, heading_rad)
    if cells == 0:
        return flood_fill.step_heading_rad(first.step), first.cell, [first.cell], values
    target, path = navigation.look_ahead_target(x_m, y_m, here, values, obstacles, first, cells)
    tx, ty = field.cell_centre(target)
    return math.atan2(ty - y_m, tx - x_m), target, path, values


def test_look_ahead_target_lies_on_a_clear_falling_descent_path():
    rng = np.random.default_rng(4)
    checked = 0
    for _ in range(30):
        parked = [tuple(rng.uniform((-1.0, -0.5), (1.0, 0.5))) for _ in range(3)]
        grid = make_grid(*parked)
        goal = field.world_to_cell(1.0, float(rng.uniform(-0.5, 0.5)))
        start = field.world_to_cell(-0.9, float(rng.uniform(-0.5, 0.5)))
        if grid[goal.row, goal.col] or grid[start.row, start.col]:
            continue
        if not math.isfinite(flood_fill.flood_fill(grid, goal)[start.row, start.col]):
            continue
        x, y = field.cell_centre(start)
        x += float(rng.uniform(-0.04, 0.04))
        y += float(rng.uniform(-0.045, 0.045))
        _, target, path, values = steer(x, y, 0.0, goal, grid, 3)
        assert 1 <= len(path) <= 3 and target in path
        falling = [values[start.row, start.col]] + [values[c.row, c.col] for c in path]
        assert all(b < a for a, b in zip(falling, falling[1:], strict=False))  # strictly descending
        assert not any(grid[c.row, c.col] for c in path)
        if target != path[0]:
            assert navigation.segment_clear(x, y, target, grid, start)
            tx, ty = field.cell_centre(target)
            for t in np.linspace(0.0, 1.0, 1000)[1:]:                  # finer than the check
                cell = field.world_to_cell(x + t * (tx - x), y + t * (ty - y))
                assert cell == start or not grid[cell.row, cell.col]
        checked += 1
    assert checked >= 10


def test_look_ahead_does_not_cut_the_corner_of_an_obstacle():
    grid = make_grid((0.0, 0.0))
    goal = field.world_to_cell(0.6, 0.0)
    x, y = field.cell_centre(field.world_to_cell(-0.3, 0.2))
    _, target, path, _ = steer(x, y, 0.0, goal, grid, 6)
    assert navigation.segment_clear(x, y, target, grid, field.world_to_cell(x, y))
    assert len(path) == 6 and target != path[-1]          # the far cells are behind the corner


def test_crossing_a_cell_edge_changes_the_look_ahead_heading_smoothly():
    """The paper's next cell flips 0 <-> -45 deg at the edge; look-ahead moves < 1 deg a step."""
    grid = make_grid()
    goal = field.Cell(25, 7)
    x = field.cell_centre(field.Cell(10, 7))[0]
    low, high = field.cell_centre(field.Cell(10, 7))[1], field.cell_centre(field.Cell(10, 8))[1]
    paper, ahead = [], []
    for y in np.linspace(low, high, 41):
        paper.append(steer(x, y, 0.0, goal, grid, 0)[0])
        ahead.append(steer(x, y, 0.0, goal, grid, 3)[0])
    assert math.degrees(np.abs(np.diff(paper)).max()) == pytest.approx(45.0)
    assert math.degrees(np.abs(np.diff(ahead)).max()) < 1.0
    steps = np.degrees(ahead) / 45.0
    assert np.abs(steps - np.round(steps)).max() > 0.2        # headings are free, not 45 deg


def test_look_ahead_in_the_goal_cell_halts_and_next_to_it_aims_at_it():
    grid = make_grid()
    goal = field.world_to_cell(0.5, 0.0)
    x, y = field.cell_centre(goal)
    assert navigation.navigate(x, y, 0.0, goal, grid, IMPROVED).schema.kind == \
        schemas.SchemaKind.HALT
    decision = navigation.navigate(x - field.CELL_LENGTH_M, y, 0.0, goal, grid, IMPROVED)
    assert decision.next_cell == goal and decision.schema.length >= 0.5 * field.CELL_LENGTH_M


def run_goto(start, goal_cell, parked, seconds, nav, latency_s=0.12):
    """test_robot_closed_loop.run_match with a NavConfig and several parked robots.

    Returns (time the robot first stood in the goal cell slower than 0.05 m/s or None, Align
    episodes, closest centre distance to any parked robot (m), robot).
    """
    robot = SimRobot(*start)
    integrator = PathIntegrator(0.5, True)
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, nav=nav), integrator)
    loop = SchemaLoop(lambda: robot, schemas.SchemaRunner(schemas.RunnerLimits(3.0, 40.0)),
                      servo.ServoConfig(), integrator)
    history = collections.deque()
    trace, aligns, last_align, sequence, reached_s = [], 0, False, 0, None
    others = tuple(RobotReport(1, i, x, y, 0.0, True) for i, (x, y) in enumerate(parked))
    for tick in range(int(seconds * 1000)):
        now_ns = robot.time_ns
        history.append((now_ns, robot.x, robot.y, robot.heading))
        if tick % 40 == 0 and tick > 0:
            capture_ns = now_ns - int(latency_s * 1e9)
            old = next(h for h in history if h[0] >= capture_ns)
            while history and history[0][0] < capture_ns - 10**8:
                history.popleft()
            sequence += 1
            packet = Packet(sequence, now_ns, latency_s,
                            (RobotReport(0, ROBOT_ID, old[1], old[2], old[3], True),) + others,
                            BallReport(1.2, 0.6, True),
                            (CommandReport(ROBOT_ID, CommandKind.GOTO, goal_cell.col,
                                           goal_cell.row),))
            decision = brain.step(packet, now_ns, False)
            assert not decision.problem, decision.problem
            loop.slot.put(decision.schema)
            is_align = decision.schema.kind == schemas.SchemaKind.ALIGN
            aligns += is_align and not last_align
            last_align = is_align
        loop.tick(now_ns)
        robot.step(0.001)
        trace.append((robot.x, robot.y))
        speed = abs(robot.v_left + robot.v_right) / 2
        if reached_s is None and speed < 0.05 and \
                field.world_to_cell(robot.x, robot.y) == goal_cell:
            reached_s = (tick + 1) / 1000
    trace = np.array(trace)
    closest = min(np.hypot(trace[:, 0] - x, trace[:, 1] - y).min() for x, y in parked)
    return reached_s, aligns, closest, robot


SCENARIOS = {
    'one parked robot': ((-0.6, 0.0, 0.0), (0.6, 0.0), [(0.0, 0.0)]),
    'two parked robots': ((-0.9, -0.2, 0.3), (0.9, 0.1), [(-0.3, 0.0), (0.3, -0.15)]),
}


@pytest.mark.parametrize('name', sorted(SCENARIOS))
def test_curve_and_look_ahead_reach_the_goal_sooner_with_fewer_aligns(name):
    start, goal_xy, parked = SCENARIOS[name]
    goal = field.world_to_cell(*goal_xy)
    results = {}
    for label, nav in (('paper', PAPER), ('improved', IMPROVED)):
        reached_s, aligns, closest, robot = run_goto(start, goal, parked, 8.0, nav)
        assert reached_s is not None, f'{label} never reached the goal'
        assert field.world_to_cell(robot.x, robot.y) == goal
        assert closest > field.ROBOT_WIDTH_M, f'{label} touched a parked robot'
        results[label] = (reached_s, aligns)
    assert results['improved'][1] < results['paper'][1]
    assert results['improved'][0] <= results['paper'][0]
