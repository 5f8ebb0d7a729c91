"""Flood fill of the occupancy grid from the goal cell, and the choice of the next cell (no ROS).

Section 3.2.1: "Each non-obstacle cell in the grid is set to the approximate Euclidean distance of
the shortest path to the goal from that cell ... beginning with the goal cell, which is assigned
the value of zero. Each unmarked cell adjacent to the goal cell is set to an approximate of the
distance between it and the goal cell. Cells adjacent to the newly processed cells are then
calculated by adding the distance between the adjacent cells to that in the already calculated
cell." That wavefront, run in order of increasing value, is Dijkstra's algorithm over the
8-neighbourhood with step costs 1 (side) and sqrt(2) (diagonal), in cell units:

    value(goal) = 0,   value(c) = min over neighbours n of value(n) + |c - n|.

A diagonal step squeezing between two blocked side cells is not allowed (the robot would clip
both). Obstacles and unreachable cells keep value inf.

Next cell: the neighbour with the smallest value; "in the cases where there are multiple cells with
the same value, the cell in the current direction of travel is chosen".
"""
import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from roboroos_common import field

ROWS = field.GRID_ROWS
COLS = field.GRID_COLS
SQRT2 = math.sqrt(2.0)
TIE_TOLERANCE = 1e-6

# The 8 neighbour steps (dcol, drow) in counter-clockwise order from +x: step k points at k*45 deg.
STEPS = ((1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1))


class NavigationError(ValueError):
    """The flood fill cannot give a path."""


class GoalBlockedError(NavigationError):
    """The goal cell is an obstacle."""


class UnreachableError(NavigationError):
    """No free path joins the robot's cell to the goal cell."""


def _neighbour_table() -> tuple[tuple[tuple[int, float, int, int], ...], ...]:
    """For each flat cell index: (neighbour index, step cost, side cell a, side cell b).

    Side cells are -1 for side steps; for diagonal steps they are the two cells the step passes.
    """
    table = []
    for row in range(ROWS):
        for col in range(COLS):
            entries = []
            for dcol, drow in STEPS:
                ncol, nrow = col + dcol, row + drow
                if not (0 <= ncol < COLS and 0 <= nrow < ROWS):
                    continue
                if dcol and drow:
                    entries.append((nrow * COLS + ncol, SQRT2,
                                    row * COLS + ncol, nrow * COLS + col))
                else:
                    entries.append((nrow * COLS + ncol, 1.0, -1, -1))
            table.append(tuple(entries))
    return tuple(table)


def _padded_tables(table) -> tuple[np.ndarray, np.ndarray]:
    """_neighbour_table as the arrays the compiled fill reads: per cell its side neighbours
    (N x 4) and its diagonal neighbours with the two cells each passes (N x 4 x 3), -1 after
    the last."""
    sides = np.full((len(table), 4), -1, dtype=np.int64)
    diagonals = np.full((len(table), 4, 3), -1, dtype=np.int64)
    for index, entries in enumerate(table):
        side = [n for n, _, a, _ in entries if a < 0]
        diagonal = [(n, a, b) for n, _, a, b in entries if a >= 0]
        sides[index, :len(side)] = side
        diagonals[index, :len(diagonal)] = diagonal
    for array in (sides, diagonals):
        array.setflags(write=False)
    return sides, diagonals


_NEIGHBOURS = _neighbour_table()
_SIDES, _DIAGONALS = _padded_tables(_NEIGHBOURS)


def flood_fill(obstacles: np.ndarray, goal: field.Cell) -> np.ndarray:
    """Path distance (cells) from every cell to the goal cell.

    Args:
        obstacles: (GRID_ROWS, GRID_COLS) bool mask, True = obstacle.
        goal: the goal cell.
    Returns:
        (GRID_ROWS, GRID_COLS) float array: 0 at the goal, inf at obstacles and unreachable cells.
    Raises:
        GoalBlockedError: the goal cell is an obstacle.
        field.OutsideField: the goal is not a cell of the grid.
    """
    if not (0 <= goal.col < COLS and 0 <= goal.row < ROWS):
        raise field.OutsideField(f'goal cell ({goal.col}, {goal.row}) is outside the '
                                 f'{COLS}x{ROWS} grid')
    blocked = np.ascontiguousarray(obstacles, dtype=np.bool_).ravel()
    start = goal.row * COLS + goal.col
    if blocked[start]:
        raise GoalBlockedError(f'goal cell ({goal.col}, {goal.row}) is an obstacle')
    return _dijkstra(blocked, start, _SIDES, _DIAGONALS).reshape(ROWS, COLS)


# The fill is compiled (numba, cached on disk beside this file): every robot fills its grid at
# each packet, 120 times a simulated second in a match, and the interpreted loop took 115 us a
# fill where this takes 4 (docs/arena.md, "Speed"). Its values are Dijkstra's, the fixed point
# value(c) = min over n of value(n) + |c - n| in float arithmetic, which does not depend on the
# order of relaxation (tests/unit/test_flood_fill.py compares it with an interpreted Dijkstra).
@njit(cache=True)
def _dijkstra(blocked, start, sides, diagonals):
    """flood_fill's Dijkstra over flat cells (the goal inside the grid and free). Obstacles
    start at -inf: no candidate is below it, so they need no test of their own; they become
    inf at the end. The heap is two arrays, (value, cell) ordered as heapq orders tuples."""
    count = blocked.shape[0]
    values = np.empty(count)
    for index in range(count):
        values[index] = -math.inf if blocked[index] else math.inf
    values[start] = 0.0
    heap_values = np.empty(8 * count + 1)      # at most one push per edge, and the goal
    heap_cells = np.empty(8 * count + 1, dtype=np.int64)
    size = _push(heap_values, heap_cells, 0, 0.0, start)
    while size > 0:
        value, index = heap_values[0], heap_cells[0]
        size = _pop(heap_values, heap_cells, size)
        if value > values[index]:
            continue
        candidate = value + 1.0
        for k in range(4):
            neighbour = sides[index, k]
            if neighbour < 0:
                break
            if candidate < values[neighbour]:
                values[neighbour] = candidate
                size = _push(heap_values, heap_cells, size, candidate, neighbour)
        candidate = value + SQRT2
        for k in range(4):
            neighbour = diagonals[index, k, 0]
            if neighbour < 0:
                break
            if candidate < values[neighbour] and not (blocked[diagonals[index, k, 1]]
                                                      and blocked[diagonals[index, k, 2]]):
                values[neighbour] = candidate
                size = _push(heap_values, heap_cells, size, candidate, neighbour)
    for index in range(count):
        if values[index] == -math.inf:
            values[index] = math.inf
    return values


@njit(cache=True)
def _before(value_a, cell_a, value_b, cell_b):
    return value_a < value_b or (value_a == value_b and cell_a < cell_b)


@njit(cache=True)
def _push(heap_values, heap_cells, size, value, cell):
    """Sift (value, cell) up from the end; returns the new size."""
    position = size
    while position > 0:
        parent = (position - 1) // 2
        if not _before(value, cell, heap_values[parent], heap_cells[parent]):
            break
        heap_values[position], heap_cells[position] = heap_values[parent], heap_cells[parent]
        position = parent
    heap_values[position], heap_cells[position] = value, cell
    return size + 1


@njit(cache=True)
def _pop(heap_values, heap_cells, size):
    """Remove the top, sifting the last entry down from it; returns the new size."""
    size -= 1
    if size == 0:
        return 0
    value, cell = heap_values[size], heap_cells[size]
    position = 0
    while True:
        child = 2 * position + 1
        if child >= size:
            break
        if child + 1 < size and _before(heap_values[child + 1], heap_cells[child + 1],
                                        heap_values[child], heap_cells[child]):
            child += 1
        if not _before(heap_values[child], heap_cells[child], value, cell):
            break
        heap_values[position], heap_cells[position] = heap_values[child], heap_cells[child]
        position = child
    heap_values[position], heap_cells[position] = value, cell
    return size


@dataclass(frozen=True)
class NextCell:
    """The flood fill's choice for the robot's next move.

    cell: the neighbour to enter; step: index into STEPS (heading = step * 45 deg);
    value: its flood-fill value (cells); start_blocked: the robot's own cell is an obstacle
    (e.g. inside a team-mate's inflation) and the choice came from the free cells around it.
    """

    cell: field.Cell
    step: int
    value: float
    start_blocked: bool


def step_heading_rad(step: int) -> float:
    """Field-frame heading (rad) of grid step k: k * 45 deg, wrapped into (-pi, pi]."""
    return field.wrap_angle(step * math.pi / 4.0)


def choose_next_cell(values: np.ndarray, obstacles: np.ndarray, current: field.Cell,
                     heading_rad: float) -> NextCell | None:
    """The lowest-valued neighbour of the robot's cell, ties broken toward heading_rad.

    Returns None when the robot is in the goal cell (value 0).

    If the robot's own cell is blocked and no neighbour has a finite value (it stands deep in an
    inflated region), the ring of cells two steps out is searched and the step toward the best of
    them is taken if that neighbour is at least inside the field; the caller sees start_blocked.

    Raises:
        UnreachableError: no neighbour (nor, from a blocked cell, any cell two steps out)
            leads to the goal.
    """
    if values[current.row, current.col] == 0.0:
        return None
    best = _best_step(values, current, heading_rad, reach=1)
    start_blocked = bool(obstacles[current.row, current.col])
    if best is None and start_blocked:
        best = _best_step(values, current, heading_rad, reach=2)
    if best is None:
        raise UnreachableError(f'no free path from cell ({current.col}, {current.row}) to the goal')
    step, value = best
    dcol, drow = STEPS[step]
    return NextCell(field.Cell(current.col + dcol, current.row + drow), step, value,
                    start_blocked)


def _best_step(values: np.ndarray, current: field.Cell, heading_rad: float,
               reach: int) -> tuple[int, float] | None:
    best_step, best_value, best_turn = -1, math.inf, math.inf
    for step, (dcol, drow) in enumerate(STEPS):
        col, row = current.col + reach * dcol, current.row + reach * drow
        if not (0 <= col < COLS and 0 <= row < ROWS):
            continue
        value = float(values[row, col])
        if not math.isfinite(value):
            continue
        turn = abs(field.wrap_angle(step_heading_rad(step) - heading_rad))
        if value < best_value - TIE_TOLERANCE or (
                value <= best_value + TIE_TOLERANCE and turn < best_turn):
            best_step, best_value, best_turn = step, value, turn
    if best_step < 0:
        return None
    return best_step, best_value


def straight_run(values: np.ndarray, start: field.Cell, step: int, max_cells: int = COLS) -> int:
    """How many cells the greedy descent keeps going in direction `step` from `start`.

    Counts the cells entered (at least 1) while each next cell in that direction is also the
    descent's choice (strictly lower value and the lowest neighbour). The Traverse length uses it
    so the robot "is allowed to build up greater speed along straight sections" (section 4.1).
    """
    dcol, drow = STEPS[step]
    heading = step_heading_rad(step)
    count = 1
    col, row = start.col + dcol, start.row + drow
    while count < max_cells and values[row, col] > 0.0:
        choice = _best_step(values, field.Cell(col, row), heading, reach=1)
        if choice is None or choice[0] != step or choice[1] >= values[row, col]:
            break
        col, row = col + dcol, row + drow
        count += 1
    return count


def nearest_free_cell(obstacles: np.ndarray, cell: field.Cell) -> field.Cell | None:
    """The free cell nearest (in metres, centre to centre) to cell; cell itself if free.

    The kicking routine uses it when its kick point falls on a blocked cell (e.g. next to a wall):
    it then heads for the nearest cell it may enter, and says so by the goal cell it reports.
    Returns None when every cell is blocked.
    """
    if not obstacles[cell.row, cell.col]:
        return cell
    rows, cols = np.nonzero(~obstacles)
    if rows.size == 0:
        return None
    distance_sq = (((cols - cell.col) * field.CELL_LENGTH_M) ** 2
                   + ((rows - cell.row) * field.CELL_WIDTH_M) ** 2)
    best = int(np.argmin(distance_sq))
    return field.Cell(int(cols[best]), int(rows[best]))
