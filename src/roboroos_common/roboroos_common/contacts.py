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


def robot_corners(x_m: float, y_m: float, heading_rad: float) -> np.ndarray:
    """The four corners (4 x 2) of a robot's footprint, length along its heading."""
    c, s = math.cos(heading_rad), math.sin(heading_rad)
    half_l, half_w = field.ROBOT_LENGTH_M / 2.0, field.ROBOT_WIDTH_M / 2.0
    local = np.array([[half_l, half_w], [-half_l, half_w], [-half_l, -half_w], [half_l, -half_w]])
    return local @ np.array([[c, s], [-s, c]]) + np.array([x_m, y_m])


def point_segment_distance(px: float, py: float, ax: float, ay: float, bx: float,
                            by: float) -> float:
    """Distance from (px, py) to the segment (ax, ay)-(bx, by)."""
    dx, dy = bx - ax, by - ay
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0.0 else max(0.0, min(1.0, ((px - ax) * dx + (py - ay) * dy)
                                               / length2))
    return math.hypot(ax + t * dx - px, ay + t * dy - py)


def _overlap(a: np.ndarray, b: np.ndarray) -> bool:
    """Separating-axis test of two convex quadrilaterals."""
    for poly in (a, b):
        for i in range(4):
            edge = poly[(i + 1) % 4] - poly[i]
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return False
    return True


def footprint_gap_m(a: Sample, b: Sample) -> float:
    """Distance between two robots' footprints (0 when they touch or overlap)."""
    centres_m = math.hypot(a.x_m - b.x_m, a.y_m - b.y_m)
    if centres_m > field.ROBOT_LENGTH_M * 1.5:
        return centres_m - field.ROBOT_LENGTH_M * math.sqrt(2.0)
    pa = robot_corners(a.x_m, a.y_m, a.heading_rad)
    pb = robot_corners(b.x_m, b.y_m, b.heading_rad)
    if _overlap(pa, pb):
        return 0.0
    gaps = [point_segment_distance(*p, *q[i], *q[(i + 1) % 4])
            for p_set, q in ((pa, pb), (pb, pa)) for p in p_set for i in range(4)]
    return min(gaps)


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
    for name, trail in others.items():
        touching = False
        for index, (mine, theirs) in enumerate(zip(me, trail, strict=False)):
            gap = footprint_gap_m(mine, theirs)
            now = gap <= gap_m or (touching and gap <= gap_m + CONTACT_RELEASE_M)
            if now and not touching:
                before = max(index - 2, 0)
                episodes.append(Contact(
                    mine.t_s, name, _closing_mps(me[before], mine, theirs),
                    _closing_mps(trail[before], theirs, mine)))
            touching = now
    return sorted(episodes, key=lambda c: c.t_s)
