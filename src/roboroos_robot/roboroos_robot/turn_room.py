"""Room to turn in place: an Align beside another robot sweeps our corners into it (no ROS).

Beyond the paper (issue 15, moving robots). An Align turns the footprint about its centre, so
its corners sweep a circle of the footprint's half diagonal (0.096 m for 0.15 x 0.12 m,
roboroos_common/field.py), and another robot whose centre is nearer than that plus its own half
diagonal can be clipped. The grid keeps robot_clearance_m (0.15 m) centre to centre, so two
robots side by side stand that close: turning beside a robot was the largest cause left of the
moving suite's contacts (docs/results.md, "What is left", and the thirteenth session's moving-02).

Before an Align, every other robot's centre (where it is now) should be at least clearance_m
from ours. If one is nearer, ours first drives straight along its heading away from it (back
when it lies ahead of our centre, forward when behind) just far enough, and turns at a later
decision. A step that would pass nearer another robot than it is now (or than clearance_m), or
take the footprint into a wall, is not taken: the Align runs as the paper's does. Metres,
radians, field frame.
"""
import math
from collections.abc import Sequence

from roboroos_common import field

HALF_DIAGONAL_M = math.hypot(field.ROBOT_LENGTH_M, field.ROBOT_WIDTH_M) / 2.0


def _segment_distance_m(x0: float, y0: float, x1: float, y1: float, px: float,
                        py: float) -> float:
    """Distance from (px, py) to the segment (x0, y0)-(x1, y1)."""
    dx, dy = x1 - x0, y1 - y0
    length_sq = dx * dx + dy * dy
    t = 0.0 if length_sq == 0.0 else max(0.0, min(1.0, ((px - x0) * dx + (py - y0) * dy)
                                                  / length_sq))
    return math.hypot(x0 + t * dx - px, y0 + t * dy - py)


def step_before_turn_m(x_m: float, y_m: float, heading_rad: float,
                       others_xy: Sequence[tuple[float, float]],
                       clearance_m: float) -> float | None:
    """Signed distance to drive along heading_rad before turning in place (negative: back),
    or None: room to turn already, or no step that makes room without coming nearer anything.
    """
    nearest = None
    for ox, oy in others_xy:
        distance = math.hypot(ox - x_m, oy - y_m)
        if distance < clearance_m and (nearest is None or distance < nearest[0]):
            nearest = (distance, ox, oy)
    if nearest is None:
        return None
    _, ox, oy = nearest
    cos_h, sin_h = math.cos(heading_rad), math.sin(heading_rad)
    along = (ox - x_m) * cos_h + (oy - y_m) * sin_h
    across_sq = max(0.0, (ox - x_m) ** 2 + (oy - y_m) ** 2 - along * along)
    reach = math.sqrt(max(0.0, clearance_m * clearance_m - across_sq))
    # away from it: the distance then grows all the way (it never passes beside us)
    step = along - reach if along >= 0.0 else along + reach
    end_x, end_y = x_m + step * cos_h, y_m + step * sin_h
    if (abs(end_x) > field.HALF_LENGTH_M - HALF_DIAGONAL_M
            or abs(end_y) > field.HALF_WIDTH_M - HALF_DIAGONAL_M):
        return None
    for px, py in others_xy:
        kept = min(math.hypot(px - x_m, py - y_m), clearance_m)
        if _segment_distance_m(x_m, y_m, end_x, end_y, px, py) < kept - 1e-9:
            return None
    return step
