"""Robot-robot contacts from ground-truth poses (no ROS): one definition for the studies
(roboroos_eval.metrics) and the match summary (roboroos_bringup.match_metrics).

A contact: two robots' rectangles (150 x 120 mm, length along the heading) within CONTACT_GAP_M;
one per contact episode (it ends once they are CONTACT_RELEASE_M further apart, so a robot
jostling against another counts once), split by who drove into whom (the larger closing speed
along the line between the centres just before). Field frame, metres, seconds, radians.
"""
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field

CONTACT_GAP_M = 0.004
CONTACT_RELEASE_M = 0.02     # an episode ends when they are this much further apart


@dataclass(frozen=True)
class Sample:
    """One ground-truth pose of one robot."""

    t_s: float
    x_m: float
    y_m: float
    heading_rad: float


_HALF_L_M, _HALF_W_M = field.ROBOT_LENGTH_M / 2.0, field.ROBOT_WIDTH_M / 2.0
_LOCAL_X_M = np.array([_HALF_L_M, -_HALF_L_M, -_HALF_L_M, _HALF_L_M])    # front left first,
_LOCAL_Y_M = np.array([_HALF_W_M, _HALF_W_M, -_HALF_W_M, -_HALF_W_M])    # anticlockwise
_FAR_CENTRES_M = field.ROBOT_LENGTH_M * 1.5      # beyond: the gap is centres - L sqrt 2


def robot_corners(x_m: np.ndarray, y_m: np.ndarray,
                  heading_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The corners' x and y (N x 4) of N robots' footprints (poses as arrays of N), length
    along the heading, front left first and anticlockwise."""
    c, s = np.cos(heading_rad)[:, None], np.sin(heading_rad)[:, None]
    return (x_m[:, None] + _LOCAL_X_M * c - _LOCAL_Y_M * s,
            y_m[:, None] + _LOCAL_X_M * s + _LOCAL_Y_M * c)


def point_segment_distance(px, py, ax, ay, bx, by):
    """Distance from the points (px, py) to the segments (ax, ay)-(bx, by): numbers or arrays
    that broadcast together (the footprints' corners against their edges here, obstacle
    centres against a path segment in roboroos_eval.metrics)."""
    dx, dy = np.subtract(bx, ax), np.subtract(by, ay)    # numpy's: a point's 0 / 0 is no error
    length2 = dx * dx + dy * dy
    with np.errstate(invalid='ignore', divide='ignore'):
        t = np.where(length2 == 0.0, 0.0,
                     np.clip(((px - ax) * dx + (py - ay) * dy) / length2, 0.0, 1.0))
    return np.hypot(ax + t * dx - px, ay + t * dy - py)


def _separated(ax, ay, bx, by) -> np.ndarray:
    """Separating-axis test of N pairs of convex quadrilaterals (N x 4 corners each): True
    where an edge normal of either separates them."""
    separated = np.zeros(ax.shape[0], dtype=bool)
    for px, py in ((ax, ay), (bx, by)):
        for i in range(4):
            j = (i + 1) % 4
            normal_x, normal_y = -(py[:, j] - py[:, i]), px[:, j] - px[:, i]
            pa = ax * normal_x[:, None] + ay * normal_y[:, None]
            pb = bx * normal_x[:, None] + by * normal_y[:, None]
            separated |= (pa.max(axis=1) < pb.min(axis=1)) | (pb.max(axis=1) < pa.min(axis=1))
    return separated


def _corner_to_edges_m(px, py, qx, qy) -> np.ndarray:
    """The least distance (N,) from any corner of p to any edge of q (N x 4 corners each)."""
    best = np.full(px.shape[0], np.inf)
    for i in range(4):
        j = (i + 1) % 4
        distances = point_segment_distance(px, py, qx[:, i:i + 1], qy[:, i:i + 1],
                                           qx[:, j:j + 1], qy[:, j:j + 1])
        np.minimum(best, distances.min(axis=1), out=best)
    return best


def footprint_gaps_m(a_x_m, a_y_m, a_heading_rad, b_x_m, b_y_m, b_heading_rad) -> np.ndarray:
    """Distances (N,) between N pairs of robot footprints given by their poses (arrays of N):
    0 where they touch or overlap. Robots further apart than 1.5 lengths get the cheap
    centres - L sqrt 2 (a lower bound, far above every contact threshold)."""
    a_x_m, a_y_m, a_h = (np.asarray(v, dtype=float) for v in (a_x_m, a_y_m, a_heading_rad))
    b_x_m, b_y_m, b_h = (np.asarray(v, dtype=float) for v in (b_x_m, b_y_m, b_heading_rad))
    centres_m = np.hypot(a_x_m - b_x_m, a_y_m - b_y_m)
    gaps = centres_m - field.ROBOT_LENGTH_M * math.sqrt(2.0)
    near = np.flatnonzero(centres_m <= _FAR_CENTRES_M)
    if near.size:
        ax, ay = robot_corners(a_x_m[near], a_y_m[near], a_h[near])
        bx, by = robot_corners(b_x_m[near], b_y_m[near], b_h[near])
        apart = np.minimum(_corner_to_edges_m(ax, ay, bx, by), _corner_to_edges_m(bx, by, ax, ay))
        gaps[near] = np.where(_separated(ax, ay, bx, by), apart, 0.0)
    return gaps


def footprint_gap_m(a: Sample, b: Sample) -> float:
    """Distance between two robots' footprints (0 when they touch or overlap)."""
    return float(footprint_gaps_m([a.x_m], [a.y_m], [a.heading_rad],
                                  [b.x_m], [b.y_m], [b.heading_rad])[0])


def _poses(trail: list[Sample]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """x, y and heading of a trail's samples, as arrays."""
    return (np.array([s.x_m for s in trail], dtype=float),
            np.array([s.y_m for s in trail], dtype=float),
            np.array([s.heading_rad for s in trail], dtype=float))


@dataclass(frozen=True)
class Contact:
    """One contact episode; closing speeds (m/s) of each robot toward the other just before,
    along the line between their centres: the faster one drove into the other."""

    t_s: float
    other: str
    ours_closing_mps: float
    theirs_closing_mps: float

    @property
    def ours_drove_in(self) -> bool:
        return self.ours_closing_mps > self.theirs_closing_mps


def _closing_mps(before: Sample, now: Sample, toward: Sample) -> float:
    dt = now.t_s - before.t_s
    if dt <= 0.0:
        return 0.0
    dx, dy = toward.x_m - now.x_m, toward.y_m - now.y_m
    distance = math.hypot(dx, dy) or 1.0
    return ((now.x_m - before.x_m) * dx + (now.y_m - before.y_m) * dy) / (distance * dt)


def contact_episodes(me: list[Sample], others: dict[str, list[Sample]],
                     gap_m: float = CONTACT_GAP_M) -> list[Contact]:
    """Each episode of contact, in time order; others sampled at me's times."""
    episodes = []
    my_poses = _poses(me)
    for name, trail in others.items():
        count = min(len(me), len(trail))
        if count == 0:
            continue
        gaps = footprint_gaps_m(*(v[:count] for v in my_poses),
                                *(v[:count] for v in _poses(trail[:count])))
        # the samples beyond the release distance end an episode and start none: only the
        # others are walked through, in order
        touching, last = False, -2
        for index in np.flatnonzero(gaps <= gap_m + CONTACT_RELEASE_M).tolist():
            if index != last + 1:
                touching = False                  # the samples between were apart
            gap = gaps[index]
            now = gap <= gap_m or touching
            if now and not touching:
                mine, theirs, before = me[index], trail[index], max(index - 2, 0)
                episodes.append(Contact(
                    mine.t_s, name, _closing_mps(me[before], mine, theirs),
                    _closing_mps(trail[before], theirs, mine)))
            touching, last = now, index
    return sorted(episodes, key=lambda c: c.t_s)
