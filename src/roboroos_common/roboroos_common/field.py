"""Field, goal, robot and ball geometry of the RoboCup-98 small-size league, and the 30x15 grid.

Field frame (REP 103): origin at the field centre, +x toward the opponent goal, +y to the left
seen from our goal, metres, radians counter-clockwise from +x. Our goal is at x = -FIELD_LENGTH_M/2.

Sources: the RoboCup-98 small-size rules (table-tennis table 2.74 x 1.525 m, 10 cm walls,
50 cm x 18 cm goals, 3 cm corner panels, robots <= 180 cm^2 and <= 18 cm long, 42.7 mm golf ball;
docs/simulator.md, "Dimensions and their source") and the paper (section 3.2.1: a 30x15 grid, each
robot covering at least one cell). The rules of the day do not confirm the defence area's size;
DEFENCE_AREA_* are our choice (docs/simulator.md says why).
"""
import math
from dataclasses import dataclass

FIELD_LENGTH_M = 2.74
FIELD_WIDTH_M = 1.525
# the centre-to-wall distances every bound on the table is measured from
HALF_LENGTH_M = FIELD_LENGTH_M / 2.0
HALF_WIDTH_M = FIELD_WIDTH_M / 2.0
WALL_HEIGHT_M = 0.10
WALL_THICKNESS_M = 0.025
CORNER_PANEL_LEG_M = 0.03
GOAL_WIDTH_M = 0.50
GOAL_DEPTH_M = 0.18
DEFENCE_AREA_DEPTH_M = 0.225   # from the goal line into the field
DEFENCE_AREA_WIDTH_M = 0.80    # centred on the goal: 15 cm either side of the posts

BALL_DIAMETER_M = 0.0427
BALL_RADIUS_M = BALL_DIAMETER_M / 2.0
BALL_MASS_KG = 0.046

# 150 mm x 120 mm = 180 cm^2, the rules' limit; covers a full 91 x 102 mm cell in any orientation.
ROBOT_LENGTH_M = 0.15
ROBOT_WIDTH_M = 0.12
# A robot's centre when its front meets a ball straight ahead: half its length and a ball radius
# behind the ball's centre (the robot's kick zone and MAPS's playable kicks start from it).
BALL_CONTACT_M = ROBOT_LENGTH_M / 2.0 + BALL_RADIUS_M

GRID_COLS = 30   # along +x
GRID_ROWS = 15   # along +y
CELL_LENGTH_M = FIELD_LENGTH_M / GRID_COLS   # 0.0913 m along x
CELL_WIDTH_M = FIELD_WIDTH_M / GRID_ROWS     # 0.1017 m along y

TEAM_SIZE = 5
GOALKEEPER_ID = 0


class OutsideField(ValueError):
    """A position that is not on the table."""


@dataclass(frozen=True)
class Cell:
    """One grid cell: col 0..GRID_COLS-1 along +x, row 0..GRID_ROWS-1 along +y."""

    col: int
    row: int


def in_field(x_m: float, y_m: float, margin_m: float = 0.0) -> bool:
    """True when (x, y) is a finite point on the table, at least margin_m inside its edges."""
    if not (math.isfinite(x_m) and math.isfinite(y_m)):
        return False
    return (abs(x_m) <= HALF_LENGTH_M - margin_m
            and abs(y_m) <= HALF_WIDTH_M - margin_m)


def in_goal_mouth_y(y_m: float) -> bool:
    """True when y lies between the goal posts."""
    return abs(y_m) < GOAL_WIDTH_M / 2.0


def world_to_cell(x_m: float, y_m: float) -> Cell:
    """The cell containing (x, y); points on the far edges belong to the last cell.

    Raises:
        OutsideField: (x, y) is not finite or lies off the table.
    """
    if not in_field(x_m, y_m):
        raise OutsideField(f'({x_m:.3f} m, {y_m:.3f} m) is outside the '
                           f'{FIELD_LENGTH_M} x {FIELD_WIDTH_M} m field')
    col = int((x_m + HALF_LENGTH_M) / CELL_LENGTH_M)
    row = int((y_m + HALF_WIDTH_M) / CELL_WIDTH_M)
    return Cell(min(col, GRID_COLS - 1), min(row, GRID_ROWS - 1))


def cell_centre(cell: Cell) -> tuple[float, float]:
    """Field coordinates (m) of the centre of a cell.

    Raises:
        OutsideField: the cell is not in the 30x15 grid.
    """
    if not (0 <= cell.col < GRID_COLS and 0 <= cell.row < GRID_ROWS):
        raise OutsideField(f'cell ({cell.col}, {cell.row}) is outside the '
                           f'{GRID_COLS}x{GRID_ROWS} grid')
    return (-HALF_LENGTH_M + (cell.col + 0.5) * CELL_LENGTH_M,
            -HALF_WIDTH_M + (cell.row + 0.5) * CELL_WIDTH_M)


def in_defence_area(x_m: float, y_m: float, ours: bool = True, margin_m: float = 0.0) -> bool:
    """True when (x, y) is inside our (ours=True, at -x) or their defence area, grown by
    margin_m (m) on its open sides."""
    goal_line_x = -HALF_LENGTH_M if ours else HALF_LENGTH_M
    return (abs(x_m - goal_line_x) <= DEFENCE_AREA_DEPTH_M + margin_m
            and abs(y_m) <= DEFENCE_AREA_WIDTH_M / 2.0 + margin_m)


def wrap_angle(angle_rad: float) -> float:
    """Angle wrapped into (-pi, pi]."""
    wrapped = math.remainder(angle_rad, 2.0 * math.pi)
    return math.pi if wrapped == -math.pi else wrapped
