"""No progress: a robot that drives and does not move backs off, then plans again (no ROS).

Beyond the paper (issue 15, moving robots). Traced on the graph (docs/results.md, "Moving
robots", the graph test's run that did not reach): pressed against a robot of theirs, ours drove
its wheels and did not move. The encoders counted the slipping wheels, so path integration
(section 3.3) put its pose up to 0.8 rad off. The Curves it chose by that pose drove it on into
the other robot for 8 s. The pattern is Nav2's: a progress checker (required_movement_radius,
movement_time_allowance) and its BackUp recovery. While navigation drives, vision's own reports
of our pose (not the compensated pose, which the slip corrupts) must leave a disc of
progress_radius_m or turn by more than progress_turn_rad within progress_time_s. If they do not,
the robot backs off by backup_distance_m along its heading, toward whichever end (front or back)
has more room, and navigation plans again once the backup has had its time.

A decision counts as driving when navigation planned it (flood-fill values) and its schema is not
a Halt. Anything else (halted, a kick's own schemas, the goalkeeper's rule, no path) resets the
check. Times are the robot's clock (ns), distances m, angles rad, field frame.
"""
import math
from collections.abc import Iterable
from dataclasses import dataclass

from roboroos_common import field
from roboroos_common.validation import field_errors

from . import schemas
from .path_integration import Pose

ROOM_PROBE_M = 0.1       # room is measured this far ahead of and behind the robot's centre


@dataclass(frozen=True)
class ProgressConfig:
    progress_time_s: float = 0.0        # 0: off (the paper)
    progress_radius_m: float = 0.02
    progress_turn_rad: float = 0.15
    backup_distance_m: float = 0.06
    backup_speed_mps: float = 0.5
    backup_accel_mps2: float = 2.0

    def validate(self) -> list[str]:
        return field_errors(self, positive=('progress_radius_m', 'progress_turn_rad',
                                            'backup_distance_m', 'backup_speed_mps',
                                            'backup_accel_mps2'),
                            non_negative=('progress_time_s',))


def backup_duration_s(distance_m: float, speed_mps: float, accel_mps2: float) -> float:
    """Time a Traverse of distance_m takes from rest to rest (trapezoid, or triangle)."""
    if distance_m >= speed_mps * speed_mps / accel_mps2:
        return distance_m / speed_mps + speed_mps / accel_mps2
    return 2.0 * math.sqrt(distance_m / accel_mps2)


def room_m(x_m: float, y_m: float, others_xy: Iterable[tuple[float, float]]) -> float:
    """Distance from (x, y) to the nearest other robot's centre or wall."""
    room = min(field.HALF_LENGTH_M - abs(x_m), field.HALF_WIDTH_M - abs(y_m))
    for ox, oy in others_xy:
        room = min(room, math.hypot(ox - x_m, oy - y_m))
    return room


def backup_sign(pose: Pose, others_xy: tuple[tuple[float, float], ...]) -> float:
    """-1 to back up (more room behind, or as much), +1 to drive forward."""
    cos_h, sin_h = math.cos(pose.heading_rad), math.sin(pose.heading_rad)
    ahead = room_m(pose.x_m + ROOM_PROBE_M * cos_h, pose.y_m + ROOM_PROBE_M * sin_h, others_xy)
    behind = room_m(pose.x_m - ROOM_PROBE_M * cos_h, pose.y_m - ROOM_PROBE_M * sin_h, others_xy)
    return 1.0 if ahead > behind else -1.0


class ProgressChecker:
    """The anchor pose and time of the last progress, and the backup in hand."""

    def __init__(self, config: ProgressConfig):
        self.config = config
        self._anchor: tuple[float, float, float, int] | None = None   # x, y, heading, ns
        self._backup_until_ns: int | None = None

    @property
    def enabled(self) -> bool:
        return self.config.progress_time_s > 0.0

    def reset(self) -> None:
        self._anchor = None
        self._backup_until_ns = None

    def backing_up(self, now_ns: int) -> bool:
        """A backup started earlier still has its time (leave its schema running)."""
        if self._backup_until_ns is not None and now_ns < self._backup_until_ns:
            return True
        self._backup_until_ns = None
        return False

    def observe(self, vision: Pose | None, now_ns: int,
                others_xy: tuple[tuple[float, float], ...]) -> schemas.Schema | None:
        """One driving decision at now_ns with vision's report of our pose (None: not seen):
        the backup Traverse to run instead when there was no progress, else None."""
        if vision is None:
            return None
        anchor = self._anchor
        if anchor is None or self._moved(anchor, vision):
            self._anchor = (vision.x_m, vision.y_m, vision.heading_rad, now_ns)
            return None
        config = self.config
        if (now_ns - anchor[3]) * 1e-9 < config.progress_time_s:
            return None
        duration_s = backup_duration_s(config.backup_distance_m, config.backup_speed_mps,
                                       config.backup_accel_mps2)
        self._backup_until_ns = now_ns + int(duration_s * 1e9)
        self._anchor = None
        return schemas.traverse(backup_sign(vision, others_xy) * config.backup_distance_m,
                                config.backup_speed_mps, config.backup_accel_mps2, 'backup')

    def _moved(self, anchor: tuple[float, float, float, int], vision: Pose) -> bool:
        config = self.config
        return (math.hypot(vision.x_m - anchor[0], vision.y_m - anchor[1])
                > config.progress_radius_m
                or abs(field.wrap_angle(vision.heading_rad - anchor[2]))
                > config.progress_turn_rad)
