"""General navigation: from the flood fill to the schema to run until the next packet (no ROS).

Section 3.2.1: "If the robot is at the goal cell, where the cell value is zero, the Halt schema is
chosen. If not, the adjacent cell with the smallest value is chosen as the next cell ... If the
chosen direction is different from the current direction of travel by more than a set threshold,
the Align schema is chosen ... approximately 10 deg. Alignment angles are currently restricted to
multiples of 45 deg."

The Traverse length runs to the centre of the last cell of the straight stretch the descent takes
in the chosen direction (measured along the heading), so the robot decelerates for the next turn
or the goal, not for every cell, and stops there if no packet arrives.

Beyond the paper (docs/robot.md, "Curve and look-ahead"), each off by default:
- look_ahead_cells = k > 0 (section 4.1's boundary effects): the descent is followed k cells and the
  robot steers from its sub-cell position at the centre of the farthest of those cells that the
  straight segment reaches without crossing an obstacle cell (the first cell is always allowed,
  as in the paper). Headings are then free, not multiples of 45 deg.
- motion_mode 'curve' (section 4.3): turns up to curve_max_turn_rad run as a Curve (forward speed
  kept, reduced for the turn) instead of Align-then-Traverse; larger turns still Align.
"""
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field, robot_hardware
from roboroos_common.validation import field_errors

from . import flood_fill, schemas

MOTION_MODES = ('paper', 'curve')
MAX_LOOK_AHEAD_CELLS = 10


@dataclass(frozen=True)
class NavConfig:
    """Navigation limits (paper 4.3: ~1 m/s playing speed)."""

    align_threshold_rad: float = math.radians(10.0)
    traverse_speed_mps: float = robot_hardware.PLAYING_SPEED_MPS
    traverse_accel_mps2: float = 2.0
    halt_decel_mps2: float = 3.0
    align_speed_radps: float = 8.0
    align_accel_radps2: float = 40.0
    motion_mode: str = 'paper'
    look_ahead_cells: int = 0
    curve_lateral_accel_mps2: float = 3.0
    curve_max_turn_rad: float = math.radians(100.0)
    curve_turn_distance_m: float = 0.15

    def validate(self) -> list[str]:
        errors = field_errors(
            self, positive=('traverse_speed_mps', 'traverse_accel_mps2', 'halt_decel_mps2',
                            'align_speed_radps', 'align_accel_radps2', 'curve_lateral_accel_mps2',
                            'curve_max_turn_rad', 'curve_turn_distance_m'),
            non_negative=('align_threshold_rad',))
        if self.motion_mode not in MOTION_MODES:
            errors.append(f"motion_mode {self.motion_mode!r} is not 'paper' or 'curve'")
        if not 0 <= self.look_ahead_cells <= MAX_LOOK_AHEAD_CELLS:
            errors.append(f'look_ahead_cells {self.look_ahead_cells} is not '
                          f'0..{MAX_LOOK_AHEAD_CELLS}')
        return errors


@dataclass(frozen=True)
class NavDecision:
    """What navigation chose: the schema, the next cell (None in the goal cell), the fill."""

    schema: schemas.Schema
    next_cell: field.Cell | None
    values: np.ndarray
    start_blocked: bool = False


def clamped_cell(x_m: float, y_m: float) -> field.Cell:
    """The cell of (x, y), a pose just off the table counting as the edge cell."""
    half_x = field.HALF_LENGTH_M - 1e-6
    half_y = field.HALF_WIDTH_M - 1e-6
    return field.world_to_cell(max(-half_x, min(half_x, x_m)), max(-half_y, min(half_y, y_m)))


def navigate(x_m: float, y_m: float, heading_rad: float, goal: field.Cell,
             obstacles: np.ndarray, config: NavConfig) -> NavDecision:
    """Choose Halt, Align or Traverse for a robot at (x, y, heading) heading for goal.

    Raises:
        flood_fill.GoalBlockedError, flood_fill.UnreachableError: no path; the caller halts
            and reports it.
    """
    values = flood_fill.flood_fill(obstacles, goal)
    here = clamped_cell(x_m, y_m)
    choice = flood_fill.choose_next_cell(values, obstacles, here, heading_rad)
    if choice is None:
        return NavDecision(schemas.halt(config.halt_decel_mps2, 'goal'), None, values)
    if config.motion_mode != 'paper' or config.look_ahead_cells > 0:
        return _navigate_extended(x_m, y_m, heading_rad, here, choice, values, obstacles,
                                  config)
    direction_rad = flood_fill.step_heading_rad(choice.step)
    turn_rad = field.wrap_angle(direction_rad - heading_rad)
    if abs(turn_rad) > config.align_threshold_rad:
        schema = schemas.align(turn_rad, config.align_speed_radps, config.align_accel_radps2)
    else:
        run = flood_fill.straight_run(values, here, choice.step)
        dcol, drow = flood_fill.STEPS[choice.step]
        end_x, end_y = field.cell_centre(field.Cell(here.col + run * dcol, here.row + run * drow))
        along_m = ((end_x - x_m) * math.cos(direction_rad)
                   + (end_y - y_m) * math.sin(direction_rad))
        # the robot is off the straight line by less than half a cell; never drive backwards
        length_m = max(along_m, 0.5 * min(field.CELL_LENGTH_M, field.CELL_WIDTH_M))
        schema = schemas.traverse(length_m, config.traverse_speed_mps,
                                  config.traverse_accel_mps2)
    return NavDecision(schema, choice.cell, values, choice.start_blocked)


def descent_path(values: np.ndarray, obstacles: np.ndarray, first: flood_fill.NextCell,
                 cells: int) -> list[field.Cell]:
    """The first `cells` cells (at least `first`) of the greedy flood-fill descent."""
    path = [first.cell]
    heading = flood_fill.step_heading_rad(first.step)
    while len(path) < cells:
        choice = flood_fill.choose_next_cell(values, obstacles, path[-1], heading)
        if choice is None:
            break
        path.append(choice.cell)
        heading = flood_fill.step_heading_rad(choice.step)
    return path


def segment_clear(x_m: float, y_m: float, cell: field.Cell, obstacles: np.ndarray,
                  start: field.Cell) -> bool:
    """The straight segment from (x, y) to cell's centre crosses no obstacle cell.

    Exact: every blocked cell in the segment's bounding box is clipped against the segment
    (Liang-Barsky); touching a corner counts as crossing. The robot's own cell (start) is not
    checked (it may be inside a team-mate's inflation).
    """
    end_x, end_y = field.cell_centre(cell)
    here = clamped_cell(x_m, y_m)
    for row in range(min(here.row, cell.row), max(here.row, cell.row) + 1):
        for col in range(min(here.col, cell.col), max(here.col, cell.col) + 1):
            if (col, row) == (start.col, start.row) or not obstacles[row, col]:
                continue
            centre_x, centre_y = field.cell_centre(field.Cell(col, row))
            if _segment_meets_box(x_m, y_m, end_x, end_y, centre_x, centre_y,
                                  field.CELL_LENGTH_M / 2.0, field.CELL_WIDTH_M / 2.0):
                return False
    return True


def _segment_meets_box(x0: float, y0: float, x1: float, y1: float, cx: float, cy: float,
                       half_x: float, half_y: float) -> bool:
    """Segment (x0, y0)-(x1, y1) meets the closed box centre (cx, cy), half sizes (m)."""
    t_in, t_out = 0.0, 1.0
    for p0, d, low, high in ((x0, x1 - x0, cx - half_x, cx + half_x),
                             (y0, y1 - y0, cy - half_y, cy + half_y)):
        if abs(d) < 1e-12:
            if p0 < low or p0 > high:
                return False
            continue
        t0, t1 = (low - p0) / d, (high - p0) / d
        t_in, t_out = max(t_in, min(t0, t1)), min(t_out, max(t0, t1))
        if t_in > t_out:
            return False
    return True


def look_ahead_target(x_m: float, y_m: float, here: field.Cell, values: np.ndarray,
                      obstacles: np.ndarray, first: flood_fill.NextCell,
                      cells: int) -> tuple[field.Cell, list[field.Cell]]:
    """The farthest of the next `cells` descent cells reachable in a straight, clear line.

    Returns the target cell and the descent path it was chosen from.
    """
    path = descent_path(values, obstacles, first, max(1, cells))
    for cell in reversed(path[1:]):
        if segment_clear(x_m, y_m, cell, obstacles, here):
            return cell, path
    return path[0], path


def _run_beyond(values: np.ndarray, obstacles: np.ndarray, cell: field.Cell,
                direction_rad: float) -> float:
    """Length (m) the descent keeps going from cell within 45 deg of direction_rad."""
    length_m = 0.0
    for _ in range(flood_fill.COLS):
        choice = flood_fill.choose_next_cell(values, obstacles, cell, direction_rad)
        if choice is None:
            break
        step_rad = flood_fill.step_heading_rad(choice.step)
        if abs(field.wrap_angle(step_rad - direction_rad)) > math.pi / 4.0 + 1e-6:
            break
        dcol, drow = flood_fill.STEPS[choice.step]
        length_m += math.hypot(dcol * field.CELL_LENGTH_M, drow * field.CELL_WIDTH_M)
        cell = choice.cell
    return length_m


def _navigate_extended(x_m: float, y_m: float, heading_rad: float, here: field.Cell,
                       choice: flood_fill.NextCell, values: np.ndarray, obstacles: np.ndarray,
                       config: NavConfig) -> NavDecision:
    """navigate() with look-ahead and/or Curve (module docstring)."""
    if config.look_ahead_cells > 0:
        target, _ = look_ahead_target(x_m, y_m, here, values, obstacles, choice,
                                      config.look_ahead_cells)
        target_x, target_y = field.cell_centre(target)
        direction_rad = math.atan2(target_y - y_m, target_x - x_m)
        length_m = (math.hypot(target_x - x_m, target_y - y_m)
                    + _run_beyond(values, obstacles, target, direction_rad))
    else:
        direction_rad = flood_fill.step_heading_rad(choice.step)
        run = flood_fill.straight_run(values, here, choice.step)
        dcol, drow = flood_fill.STEPS[choice.step]
        end_x, end_y = field.cell_centre(field.Cell(here.col + run * dcol, here.row + run * drow))
        length_m = ((end_x - x_m) * math.cos(direction_rad)
                    + (end_y - y_m) * math.sin(direction_rad))
    length_m = max(length_m, 0.5 * min(field.CELL_LENGTH_M, field.CELL_WIDTH_M))
    turn_rad = field.wrap_angle(direction_rad - heading_rad)
    if config.motion_mode == 'curve' and abs(turn_rad) <= config.curve_max_turn_rad:
        schema = schemas.curve(length_m, turn_rad, config.traverse_speed_mps,
                               config.traverse_accel_mps2, config.align_speed_radps,
                               config.align_accel_radps2, config.curve_lateral_accel_mps2,
                               config.curve_turn_distance_m)
    elif abs(turn_rad) > config.align_threshold_rad:
        schema = schemas.align(turn_rad, config.align_speed_radps, config.align_accel_radps2)
    else:
        schema = schemas.traverse(length_m, config.traverse_speed_mps,
                                  config.traverse_accel_mps2)
    return NavDecision(schema, choice.cell, values, choice.start_blocked)


def go_direct(x_m: float, y_m: float, heading_rad: float, target_x_m: float,
              target_y_m: float, config: NavConfig, speed_mps: float | None = None,
              accel_mps2: float | None = None, tag: str = '') -> schemas.Schema:
    """Align toward a nearby point, or Traverse to it once facing it (final approach)."""
    dx, dy = target_x_m - x_m, target_y_m - y_m
    distance_m = math.hypot(dx, dy)
    if distance_m < 1e-3:
        return schemas.halt(config.halt_decel_mps2, tag)
    turn_rad = field.wrap_angle(math.atan2(dy, dx) - heading_rad)
    if abs(turn_rad) > config.align_threshold_rad:
        return schemas.align(turn_rad, config.align_speed_radps, config.align_accel_radps2, tag)
    return schemas.traverse(distance_m * math.cos(turn_rad),
                            speed_mps or config.traverse_speed_mps,
                            accel_mps2 or config.traverse_accel_mps2, tag)
