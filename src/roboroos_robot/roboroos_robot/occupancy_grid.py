"""The robot's coarse occupancy grid of the field, built from the latest packet (no ROS).

Section 3.2.1, general navigation: a 30x15 grid (roboroos_common.field) in which every object
foreign to the robot (opponents, team-mates, the ball) is an obstacle, inflated so that a cell is
blocked when the robot standing on its centre would touch the object; our defence box (field
robots only: the goalkeeper lives there) and the cells next to the walls are obstacles too.

Frame: field frame (REP 103, metres). Arrays are indexed [row, col]: row along +y, col along +x.
Cells are 91.3 x 101.7 mm (docs/robot.md says why not the paper's 45 mm).
"""
import functools
import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from roboroos_common import field
from roboroos_common.validation import field_errors

ROWS = field.GRID_ROWS
COLS = field.GRID_COLS

# Cell-centre coordinates, [row, col] like the grid.
_CENTRE_X_M = (-field.HALF_LENGTH_M
               + (np.arange(COLS) + 0.5) * field.CELL_LENGTH_M)[np.newaxis, :].repeat(ROWS, 0)
_CENTRE_Y_M = (-field.HALF_WIDTH_M
               + (np.arange(ROWS) + 0.5) * field.CELL_WIDTH_M)[:, np.newaxis].repeat(COLS, 1)
# the same centres once per column (x) and once per row (y): a cell's distance from a point is
# made of its column's x and its row's y alone
_COLUMN_X_M = _CENTRE_X_M[0, :].copy()
_ROW_Y_M = _CENTRE_Y_M[:, 0].copy()


@dataclass(frozen=True)
class Obstacle:
    """A foreign object: centre (m) and clearance (m), the centre distance below which a cell is
    blocked (the robot's own radius plus the object's).

    reach_from_m, reach_to_m: the object blocks only cells whose centres are this far (m) from
    build_obstacles' origin (our robot): a moving robot drawn where it will be, only where we
    would get to at about that time (cognition, prediction_arrival_speed_mps). By default
    (0, inf) every cell."""

    x_m: float
    y_m: float
    clearance_m: float
    reach_from_m: float = 0.0
    reach_to_m: float = math.inf


@dataclass(frozen=True)
class GridConfig:
    """How obstacles are drawn.

    robot_clearance_m: centre distance robot-robot below which a cell is blocked (our half
        diagonal 96 mm + theirs, less the part of a cell the robot may sit off its centre).
    ball_clearance_m: the same for the ball (our half length 75 mm + ball radius 21 mm).
    block_defence_area: mark our defence area (field robots; the goalkeeper lives there).
    block_wall_cells: mark the ring of cells next to the walls.
    """

    robot_clearance_m: float = 0.15
    ball_clearance_m: float = 0.09
    block_defence_area: bool = True
    block_wall_cells: bool = True

    def validate(self) -> list[str]:
        return field_errors(self, positive=('robot_clearance_m', 'ball_clearance_m'))


@functools.lru_cache(maxsize=4)
def _static_mask(block_defence_area: bool, block_wall_cells: bool) -> np.ndarray:
    """The defence area and wall cells (read-only: the same every packet, made once)."""
    mask = np.zeros((ROWS, COLS), dtype=bool)
    if block_wall_cells:
        mask[0, :] = mask[-1, :] = True
        mask[:, 0] = mask[:, -1] = True
    if block_defence_area:
        goal_line_x = -field.HALF_LENGTH_M
        # every cell overlapping the area, so no part of the robot's cell reaches into it
        mask |= ((np.abs(_CENTRE_X_M - goal_line_x) - field.CELL_LENGTH_M / 2.0
                  < field.DEFENCE_AREA_DEPTH_M)
                 & (np.abs(_CENTRE_Y_M) - field.CELL_WIDTH_M / 2.0
                    < field.DEFENCE_AREA_WIDTH_M / 2.0))
    mask.flags.writeable = False
    return mask


def build_obstacles(obstacles: Iterable[Obstacle], config: GridConfig,
                    origin_xy_m: tuple[float, float] | None = None) -> np.ndarray:
    """Boolean obstacle mask [row, col]: True where the robot must not go.

    Args:
        obstacles: every foreign object with its clearance (m); non-finite ones are skipped
            (the node rejects such packets before they get here).
        config: static obstacles to add.
        origin_xy_m: where the obstacles' reach_from_m / reach_to_m are measured from (m);
            None: every obstacle blocks all its cells, whatever its reach.
    Returns:
        (GRID_ROWS, GRID_COLS) bool array.
    """
    static = _static_mask(bool(config.block_defence_area), bool(config.block_wall_cells))
    isfinite = math.isfinite
    drawn = [o for o in obstacles if isfinite(o.x_m) and isfinite(o.y_m)]
    if not drawn:
        return static.copy()
    # all obstacles at once (a dozen numpy calls a packet, not a dozen per obstacle): each
    # cell's (y - y_o)^2 + (x - x_o)^2, the squares worked out per row and per column, the
    # same operations on the same values as one obstacle at a time
    rows_sq = np.square(_ROW_Y_M - np.array([o.y_m for o in drawn])[:, np.newaxis])
    columns_sq = np.square(_COLUMN_X_M - np.array([o.x_m for o in drawn])[:, np.newaxis])
    limits_sq = np.array([o.clearance_m ** 2 for o in drawn])
    inside = rows_sq[:, :, np.newaxis] + columns_sq[:, np.newaxis, :] \
        < limits_sq[:, np.newaxis, np.newaxis]
    reached = [i for i, o in enumerate(drawn) if o.reach_from_m > 0.0 or o.reach_to_m < math.inf]
    if origin_xy_m is not None and reached:
        distance_m = np.hypot(_CENTRE_X_M - origin_xy_m[0], _CENTRE_Y_M - origin_xy_m[1])
        for i in reached:
            inside[i] &= (distance_m >= drawn[i].reach_from_m) & (distance_m <= drawn[i].reach_to_m)
    return inside.any(axis=0) | static

