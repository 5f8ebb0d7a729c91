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
import collections
import heapq
import math
import threading
from dataclasses import dataclass

import numpy as np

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


_NEIGHBOURS = _neighbour_table()
# the same table split for flood_fill's loop: side neighbours, and diagonal neighbours with the
# two cells each passes
_SIDES = tuple(tuple(n for n, _, a, _ in entries if a < 0) for entries in _NEIGHBOURS)
_DIAGONALS = tuple(tuple((n, a, b) for n, _, a, b in entries if a >= 0)
                   for entries in _NEIGHBOURS)


# the newest fills by (obstacle mask, goal): a robot's next packet often has the same cells
# blocked and the same goal cell (docs/arena.md, "Speed": about one fill in ten repeats one of
# the last 32), and the fill is a function of those two alone, so a repeat gets a copy
FILL_CACHE_SIZE = 32
_fills: collections.OrderedDict[tuple[bytes, int, int], np.ndarray] = collections.OrderedDict()
_fills_lock = threading.Lock()   # robot_node's cognitive thread and plots may both fill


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
    key = (np.asarray(obstacles, dtype=bool).tobytes(), goal.col, goal.row)
    with _fills_lock:
        stored = _fills.get(key)
        if stored is not None:
            _fills.move_to_end(key)
            return stored.copy()
    filled = _fill(obstacles, goal)
    with _fills_lock:
        _fills[key] = filled.copy()
        if len(_fills) > FILL_CACHE_SIZE:
            _fills.popitem(last=False)
    return filled


def _fill(obstacles: np.ndarray, goal: field.Cell) -> np.ndarray:
    """flood_fill's Dijkstra (goal inside the grid)."""
    blocked = obstacles.ravel().tolist()
    start = goal.row * COLS + goal.col
    if blocked[start]:
        raise GoalBlockedError(f'goal cell ({goal.col}, {goal.row}) is an obstacle')
    # Obstacles start at -inf: no candidate is below it, so the loop needs no test of its own
    # for them; they become inf at the end. Dijkstra's values are the fixed point
    # value(c) = min over n of value(n) + |c - n| (each in float arithmetic), whatever the order
    # in which a cell's neighbours are relaxed, so the split loop gives the same values.
    values = np.where(obstacles.ravel(), -math.inf, math.inf).tolist()
    values[start] = 0.0
    heap = [(0.0, start)]
    pop, push = heapq.heappop, heapq.heappush
    sides, diagonals = _SIDES, _DIAGONALS
    while heap:
        value, index = pop(heap)
        if value > values[index]:
            continue
        candidate = value + 1.0
        for neighbour in sides[index]:
            if candidate < values[neighbour]:
                values[neighbour] = candidate
                push(heap, (candidate, neighbour))
        candidate = value + SQRT2
        for neighbour, side_a, side_b in diagonals[index]:
            if candidate < values[neighbour] and not (blocked[side_a] and blocked[side_b]):
                values[neighbour] = candidate
                push(heap, (candidate, neighbour))
    filled = np.array(values)
    filled[filled == -math.inf] = math.inf
    return filled.reshape(ROWS, COLS)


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
