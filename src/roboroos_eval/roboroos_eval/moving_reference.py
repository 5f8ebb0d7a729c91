"""The motion-aware reference of the navigation study's moving suite (no ROS; issue 15).

The straight-line bound (metrics.time_bound_s with no obstacles) ignores the wanderers, so a
robot that waits for one to pass is charged for the wait. This reference is an oracle that knows
every other robot's recorded trajectory (the run's ground truth) and finds the earliest arrival in
the goal cell with a time-expanded search: the set of places the robot can be at each time step,
grown from the start and cut by the obstacles' positions at that time.

The robot obeys the limits of the static bound (metrics.py): at most PLAYING_SPEED_MPS, a turn on
the spot to its first direction, FIELD_MAX_ACCEL_MPS2 from rest, its centre OBSTACLE_CLEARANCE_M
from every other robot's centre and WALL_MARGIN_M inside the walls, at every time step. The
reachable set R_k at t_k = k * TIME_STEP_S is

    R_k = free(t_k) & reach(t_k) & dilate(R_(k-1), PLAYING_SPEED_MPS * TIME_STEP_S)

on a LATTICE_M lattice: reach(t) is where the robot could be by t with nobody in the way (turn on
the spot toward the point, then drive straight from rest: metrics.turn_time_s + drive_time_s), so
in an empty field the reference is the straight-line bound; the dilation is the speed limit while
going round or waiting for someone (speed may drop and return at once: a relaxation, so this stays
close to a lower bound; the lattice's disc is within 2 % of the true one, DISC_EXTRA_CELLS).
Obstacles move at most 1 m/s * TIME_STEP_S between two checks, less than their clearance, so
nobody is jumped over. The arrival time is refined inside the last step by reach(): the goal
cell's lattice points that R_k holds, at the earliest of their reach times if that is later than
t_(k-1).
Units: metres, seconds, radians; field frame.
"""
import math

import numpy as np

from roboroos_common import field, robot_hardware

from . import metrics as em

LATTICE_M = 0.01
TIME_STEP_S = 0.05
MAX_SEARCH_S = 20.0        # no arrival by then: no reference (nan)
# the lattice disc of a step: offsets within (r + DISC_EXTRA_CELLS) cells, r = 5 cells; its
# hull (what repeated steps grow to) is 0.984-1.020 of the true disc in every direction
DISC_EXTRA_CELLS = 0.1


def _grid() -> tuple[np.ndarray, np.ndarray]:
    """Lattice point coordinates (x, y arrays of shape (rows, cols)) inside the wall margin."""
    half_x = field.HALF_LENGTH_M - em.WALL_MARGIN_M
    half_y = field.HALF_WIDTH_M - em.WALL_MARGIN_M
    xs = np.arange(-half_x, half_x + 1e-9, LATTICE_M)
    ys = np.arange(-half_y, half_y + 1e-9, LATTICE_M)
    return np.meshgrid(xs, ys)


def _disc_offsets(radius_m: float) -> list[tuple[int, int]]:
    cells = radius_m / LATTICE_M + DISC_EXTRA_CELLS
    reach = int(math.floor(cells))
    return [(dr, dc) for dr in range(-reach, reach + 1) for dc in range(-reach, reach + 1)
            if dr * dr + dc * dc <= cells * cells]


def _dilate(mask: np.ndarray, offsets: list[tuple[int, int]]) -> np.ndarray:
    grown = mask.copy()
    rows, cols = mask.shape
    for dr, dc in offsets:
        grown[max(dr, 0):rows + min(dr, 0), max(dc, 0):cols + min(dc, 0)] |= \
            mask[max(-dr, 0):rows + min(-dr, 0), max(-dc, 0):cols + min(-dc, 0)]
    return grown


def _free_reach_time_s(xs: np.ndarray, ys: np.ndarray, start: em.Sample) -> np.ndarray:
    """Time to each lattice point with nobody in the way: turn toward it, then drive (the
    static bound's metrics.turn_time_s and drive_time_s, over the whole lattice)."""
    dx, dy = xs - start.x_m, ys - start.y_m
    distance = np.hypot(dx, dy)
    turn = np.angle(np.exp(1j * (np.arctan2(dy, dx) - start.heading_rad)))
    return np.where(distance < LATTICE_M / 2.0, 0.0,
                    em.turn_time_s(turn) + em.drive_time_s(distance))


def _position(trail: list[em.Sample], t_s: float) -> tuple[float, float]:
    """Where a recorded robot was at t_s: interpolated, held at its first/last sample outside."""
    if t_s <= trail[0].t_s:
        return trail[0].x_m, trail[0].y_m
    if t_s >= trail[-1].t_s:
        return trail[-1].x_m, trail[-1].y_m
    pose = em.interpolate_pose(trail, t_s)
    return pose.x_m, pose.y_m


def reference_time_s(start: em.Sample, goal: field.Cell, obstacles: list[list[em.Sample]],
                     clearance_m: float = em.OBSTACLE_CLEARANCE_M,
                     max_search_s: float = MAX_SEARCH_S) -> float:
    """Earliest arrival (s after start.t_s) of the robot's centre in the goal cell, knowing
    every obstacle's trail (ground-truth samples, field frame); nan if none by max_search_s.

    A start inside an obstacle's clearance is allowed until the robot leaves it (the robot is
    where it is); everywhere else the clearance holds at every step.
    """
    xs, ys = _grid()
    x0, y0, x1, y1 = em.cell_box(goal)
    in_goal = (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
    if not in_goal.any():
        raise ValueError(f'goal cell {goal} has no lattice point inside the wall margin')
    reach_s = _free_reach_time_s(xs, ys, start)
    offsets = _disc_offsets(robot_hardware.PLAYING_SPEED_MPS * TIME_STEP_S)
    start_index = np.unravel_index(np.argmin(np.hypot(xs - start.x_m, ys - start.y_m)),
                                   xs.shape)
    reachable = np.zeros(xs.shape, dtype=bool)
    reachable[start_index] = True
    trails = [trail for trail in obstacles if trail]
    for k in range(1, int(math.ceil(max_search_s / TIME_STEP_S)) + 1):
        t_s = k * TIME_STEP_S
        free = reach_s <= t_s
        for trail in trails:
            ox, oy = _position(trail, start.t_s + t_s)
            free &= (xs - ox) ** 2 + (ys - oy) ** 2 >= clearance_m ** 2
        grown = _dilate(reachable, offsets)
        reachable = grown & free
        reachable[start_index] |= grown[start_index] and not reachable.any()
        arrived = reachable & in_goal
        if arrived.any():
            return float(max(t_s - TIME_STEP_S, reach_s[arrived].min()))
    return math.nan
