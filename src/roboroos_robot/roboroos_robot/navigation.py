"""General navigation: from the flood fill to the schema to run until the next packet (no ROS).

Section 3.2.1: "If the robot is at the goal cell, where the cell value is zero, the Halt schema is
chosen. If not, the adjacent cell with the smallest value is chosen as the next cell ... If the
chosen direction is different from the current direction of travel by more than a set threshold,
the Align schema is chosen ... approximately 10 deg. Alignment angles are currently restricted to
multiples of 45 deg."

The Traverse length runs to the centre of the last cell of the straight stretch the descent takes
in the chosen direction (measured along the heading), so the robot decelerates for the next turn
or the goal, not for every cell, and stops there if no packet arrives.
"""
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field

from . import flood_fill, schemas


@dataclass(frozen=True)
class NavConfig:
    """Navigation limits (paper 4.3: ~1 m/s playing speed)."""

    align_threshold_rad: float = math.radians(10.0)
    traverse_speed_mps: float = 1.0
    traverse_accel_mps2: float = 2.0
    halt_decel_mps2: float = 3.0
    align_speed_radps: float = 8.0
    align_accel_radps2: float = 40.0


@dataclass(frozen=True)
class NavDecision:
    """What navigation chose: the schema, the next cell (None in the goal cell), the fill."""

    schema: schemas.Schema
    next_cell: field.Cell | None
    values: np.ndarray
    start_blocked: bool = False


def _clamped_cell(x_m: float, y_m: float) -> field.Cell:
    half_x = field.FIELD_LENGTH_M / 2.0 - 1e-6
    half_y = field.FIELD_WIDTH_M / 2.0 - 1e-6
    return field.world_to_cell(max(-half_x, min(half_x, x_m)), max(-half_y, min(half_y, y_m)))


def navigate(x_m: float, y_m: float, heading_rad: float, goal: field.Cell,
             obstacles: np.ndarray, config: NavConfig) -> NavDecision:
    """Choose Halt, Align or Traverse for a robot at (x, y, heading) heading for goal.

    Raises:
        flood_fill.GoalBlockedError, flood_fill.UnreachableError: no path; the caller halts
            and reports it.
    """
    values = flood_fill.flood_fill(obstacles, goal)
    here = _clamped_cell(x_m, y_m)
    choice = flood_fill.choose_next_cell(values, obstacles, here, heading_rad)
    if choice is None:
        return NavDecision(schemas.halt(config.halt_decel_mps2, 'goal'), None, values)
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
