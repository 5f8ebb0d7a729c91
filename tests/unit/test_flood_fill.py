"""Occupancy grid and flood fill (section 3.2.1): hand-checked values, paths around robots."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_robot import flood_fill, occupancy_grid
from roboroos_robot.flood_fill import SQRT2, GoalBlockedError, UnreachableError

ROWS, COLS = field.GRID_ROWS, field.GRID_COLS


def empty_grid() -> np.ndarray:
    return np.zeros((ROWS, COLS), dtype=bool)


def follow(values, obstacles, start, heading_rad=0.0, max_steps=200):
    """The greedy descent from start to the goal: list of cells entered."""
    path = [start]
    cell = start
    for _ in range(max_steps):
        choice = flood_fill.choose_next_cell(values, obstacles, cell, heading_rad)
        if choice is None:
            return path
        heading_rad = flood_fill.step_heading_rad(choice.step)
        cell = choice.cell
        path.append(cell)
    raise AssertionError(f'no goal after {max_steps} steps: {path[-5:]}')


def test_open_grid_values_are_octile_distances():
    values = flood_fill.flood_fill(empty_grid(), field.Cell(10, 7))
    assert values[7, 10] == 0.0
    assert values[7, 11] == pytest.approx(1.0)
    assert values[8, 11] == pytest.approx(SQRT2)
    # 5 columns and 2 rows away: 2 diagonal steps + 3 side steps
    assert values[9, 15] == pytest.approx(2 * SQRT2 + 3)
    assert values[0, 0] == pytest.approx(7 * SQRT2 + 3)


def test_hand_checked_wall_detour():
    """A wall of three cells between start and goal: the fill goes round its end."""
    obstacles = empty_grid()
    obstacles[6:9, 12] = True              # rows 6-8 of column 12
    values = flood_fill.flood_fill(obstacles, field.Cell(14, 7))
    assert math.isinf(values[7, 12])
    # round the end of the wall at row 9 (or row 5, the same by symmetry):
    # (11,7) -> (11,8) 1 -> (12,9) sqrt2 -> (13,8) sqrt2 -> (14,7) sqrt2 = 1 + 3 sqrt2
    assert values[7, 11] == pytest.approx(1 + 3 * SQRT2)
    # (10,7) -> (11,8) -> (12,9) -> (13,8) -> (14,7): four diagonals
    assert values[7, 10] == pytest.approx(4 * SQRT2)
    assert values[5, 12] == pytest.approx(2 * SQRT2) == values[9, 12]


def test_diagonal_squeeze_between_two_blocked_cells_is_not_taken():
    obstacles = empty_grid()
    obstacles[7, 11] = obstacles[8, 10] = True
    values = flood_fill.flood_fill(obstacles, field.Cell(11, 8))
    assert values[7, 10] > SQRT2 + 1e-9      # not the direct diagonal


def test_goal_on_obstacle_raises():
    obstacles = empty_grid()
    obstacles[7, 10] = True
    with pytest.raises(GoalBlockedError):
        flood_fill.flood_fill(obstacles, field.Cell(10, 7))


def test_enclosed_goal_is_unreachable_not_faked():
    obstacles = empty_grid()
    obstacles[5:10, 5] = obstacles[5:10, 9] = True
    obstacles[5, 5:10] = obstacles[9, 5:10] = True
    values = flood_fill.flood_fill(obstacles, field.Cell(7, 7))
    with pytest.raises(UnreachableError):
        flood_fill.choose_next_cell(values, obstacles, field.Cell(20, 7), 0.0)


def test_halt_in_goal_cell():
    values = flood_fill.flood_fill(empty_grid(), field.Cell(3, 3))
    assert flood_fill.choose_next_cell(values, empty_grid(), field.Cell(3, 3), 0.0) is None


def test_tie_broken_toward_direction_of_travel():
    # goal straight ahead two rows up and two columns right: (1,1) diagonal is unique best,
    # but from (5,5) to goal (9,5) the straight step wins; a tie: goal (7, 6) from (5,5):
    # (6,5) and (6,6) both lie on shortest paths: values 1+sqrt2? (6,5)->(7,6) sqrt2: 1.414;
    # (6,6)->(7,6) 1.0. Not a tie. Use a symmetric case: goal (7,5), obstacle at (6,5):
    obstacles = empty_grid()
    obstacles[5, 6] = True
    values = flood_fill.flood_fill(obstacles, field.Cell(7, 5))
    assert values[4, 6] == pytest.approx(values[6, 6])
    up = flood_fill.choose_next_cell(values, obstacles, field.Cell(5, 5), math.pi / 4)
    down = flood_fill.choose_next_cell(values, obstacles, field.Cell(5, 5), -math.pi / 4)
    assert up.cell == field.Cell(6, 6)
    assert down.cell == field.Cell(6, 4)


def test_path_goes_around_a_robot_and_is_not_trapped_behind_it():
    """A robot parked between start and goal: the descent reaches the goal, never entering an
    obstacle cell, and without a local minimum (the fill has none by construction)."""
    config = occupancy_grid.GridConfig()
    parked_x, parked_y = field.cell_centre(field.Cell(15, 7))
    obstacles = occupancy_grid.build_obstacles(
        [occupancy_grid.Obstacle(parked_x, parked_y, config.robot_clearance_m)], config)
    assert obstacles[7, 14] and obstacles[7, 16] and obstacles[6, 15]
    goal, start = field.Cell(20, 7), field.Cell(10, 7)
    values = flood_fill.flood_fill(obstacles, goal)
    path = follow(values, obstacles, start)
    assert path[-1] == goal
    assert not any(obstacles[c.row, c.col] for c in path[1:])
    steps = zip(path, path[1:], strict=False)
    assert all(values[b.row, b.col] < values[a.row, a.col] for a, b in steps)
    assert len(path) < 16


def test_grid_marks_walls_defence_area_ball_and_robots():
    config = occupancy_grid.GridConfig()
    obstacles = occupancy_grid.build_obstacles([], config)
    assert obstacles[0, :].all() and obstacles[:, 0].all() and obstacles[:, -1].all()
    assert obstacles[3:12, 1:3].all()                   # cells overlapping our defence area
    assert not obstacles[2, 2] and not obstacles[7, 3]
    assert not obstacles[7, 27]                          # theirs is not an obstacle
    assert not obstacles[1:-1, 4:-1].any()
    keeper = occupancy_grid.build_obstacles([], occupancy_grid.GridConfig(
        block_defence_area=False))
    assert not keeper[7, 2]
    ball = occupancy_grid.build_obstacles(
        [occupancy_grid.Obstacle(0.0, 0.0, config.ball_clearance_m)], config)
    assert ball.sum() - obstacles.sum() in (1, 2, 4)


def test_a_cell_is_blocked_exactly_when_a_finite_obstacle_is_nearer_than_its_clearance():
    config = occupancy_grid.GridConfig()
    rng = np.random.default_rng(5)
    static = occupancy_grid.build_obstacles([], config)
    for count in (1, 3, 12):
        items = [occupancy_grid.Obstacle(float(x), float(y), float(c)) for x, y, c in zip(
            rng.uniform(-1.6, 1.6, count), rng.uniform(-0.9, 0.9, count),
            rng.choice([0.09, 0.15, 0.3], count), strict=True)]
        items.append(occupancy_grid.Obstacle(math.nan, 0.0, 0.15))      # skipped
        mask = occupancy_grid.build_obstacles(items, config)
        for row in range(ROWS):
            for col in range(COLS):
                x_m, y_m = field.cell_centre(field.Cell(col, row))
                near = any((x_m - o.x_m) ** 2 + (y_m - o.y_m) ** 2 < o.clearance_m ** 2 - 1e-12
                           for o in items[:-1])
                far = all((x_m - o.x_m) ** 2 + (y_m - o.y_m) ** 2 > o.clearance_m ** 2 + 1e-12
                          for o in items[:-1])
                if near:
                    assert mask[row, col], (row, col)
                elif far:
                    assert mask[row, col] == static[row, col], (row, col)


def test_own_cell_blocked_by_neighbour_inflation_still_gives_a_way_out():
    config = occupancy_grid.GridConfig()
    mate_x, mate_y = field.cell_centre(field.Cell(15, 7))
    obstacles = occupancy_grid.build_obstacles(
        [occupancy_grid.Obstacle(mate_x, mate_y, config.robot_clearance_m)], config)
    assert obstacles[7, 16]                               # we stand here, next to the mate
    values = flood_fill.flood_fill(obstacles, field.Cell(25, 7))
    choice = flood_fill.choose_next_cell(values, obstacles, field.Cell(16, 7), 0.0)
    assert choice.start_blocked
    assert choice.cell == field.Cell(17, 7)


def test_straight_run_counts_cells_in_one_direction():
    values = flood_fill.flood_fill(empty_grid(), field.Cell(20, 7))
    assert flood_fill.straight_run(values, field.Cell(10, 7), 0) == 10
    values = flood_fill.flood_fill(empty_grid(), field.Cell(20, 9))
    # from (10, 7): one or two diagonal steps then straight along +x
    choice = flood_fill.choose_next_cell(values, empty_grid(), field.Cell(10, 7), 0.0)
    run = flood_fill.straight_run(values, field.Cell(10, 7), choice.step)
    assert 1 <= run <= 10


def test_repeated_fill_is_a_copy_of_the_same_values():
    """A repeat of (obstacles, goal) comes from the cache: the same values, and its own array
    (a caller writing to one does not change the next)."""
    obstacles = empty_grid()
    obstacles[5:10, 12] = True
    goal = field.Cell(3, 7)
    first = flood_fill.flood_fill(obstacles, goal)
    uncached = flood_fill._fill(obstacles, goal)
    first[0, 0] = -1.0
    second = flood_fill.flood_fill(obstacles, goal)
    np.testing.assert_array_equal(second, uncached)
    obstacles[5, 12] = False        # another mask: filled afresh
    np.testing.assert_array_equal(flood_fill.flood_fill(obstacles, goal),
                                  flood_fill._fill(obstacles, goal))
