"""Path integration: bring an old vision pose up to now with the robot's own encoder motion.

Section 3.3: "The information processed by the robots is out of date by approximately 120ms ...
The rotational and translational velocities of the robot since the frame was captured are
integrated by summation. The result is added to the position and orientation information from
the vision sensor."

The 1 kHz thread records cumulative odometry (forward m, rotation rad, from the encoders) with
the encoders' sample time; compensate() sums the motion recorded after the capture time,

    x += ds cos(theta + dtheta / 2),  y += ds sin(theta + dtheta / 2),  theta += dtheta,

starting from the vision pose (field frame, m, rad). Times are wall-clock nanoseconds, the clock
of the encoder samples and of the packet stamps. Thread safety: record() and compensate() may run
in different threads; a lock guards the history.
"""
import bisect
import math
import threading
from dataclasses import dataclass

from roboroos_common import field


@dataclass(frozen=True)
class Pose:
    x_m: float
    y_m: float
    heading_rad: float


class PathIntegrator:
    """Short history of the robot's own motion and the compensation of old poses."""

    def __init__(self, history_s: float = 0.5, enabled: bool = True):
        self._history_ns = int(history_s * 1e9)
        self.enabled = enabled
        self._times: list[int] = []
        self._forward: list[float] = []
        self._rotation: list[float] = []
        self._lock = threading.Lock()

    def record(self, time_ns: int, forward_m: float, rotation_rad: float) -> None:
        """Add one cumulative odometry sample (times must increase; older ones are ignored)."""
        with self._lock:
            times = self._times
            if times and time_ns <= times[-1]:
                return
            times.append(time_ns)
            self._forward.append(forward_m)
            self._rotation.append(rotation_rad)
            cut = time_ns - self._history_ns
            if times[0] < cut and len(times) > 64:
                drop = bisect.bisect_left(times, cut)
                if drop > len(times) // 4:   # trim in batches, not every tick
                    del times[:drop], self._forward[:drop], self._rotation[:drop]

    def compensate(self, pose: Pose, capture_time_ns: int, forward_scale: float = 1.0,
                   rotation_scale: float = 1.0) -> Pose:
        """The vision pose captured at capture_time_ns moved by the motion since then, each
        step's forward and rotation motion times forward_scale and rotation_scale (the share
        of the wheels' motion the robot followed; 1: all of it, the paper).

        Returns the pose unchanged when disabled or when there is no history after the capture.
        Motion before the oldest kept sample (frames older than history_s) is lost: the result
        then covers only the recorded part.
        """
        if not self.enabled:
            return pose
        with self._lock:
            start = bisect.bisect_right(self._times, capture_time_ns)
            if start >= len(self._times):
                return pose
            first = max(start - 1, 0)
            forward = self._forward[first:]
            rotation = self._rotation[first:]
        x, y, heading = pose.x_m, pose.y_m, pose.heading_rad
        cos, sin = math.cos, math.sin
        last_forward, last_rotation = forward[0], rotation[0]
        for index in range(1, len(forward)):
            now_forward, now_rotation = forward[index], rotation[index]
            ds = (now_forward - last_forward) * forward_scale
            dtheta = (now_rotation - last_rotation) * rotation_scale
            last_forward, last_rotation = now_forward, now_rotation
            if ds == 0.0 and dtheta == 0.0 and x and y and heading:
                continue          # standing still: adding zeros to non-zero sums changes nothing
            mid = heading + dtheta / 2.0
            x += ds * cos(mid)
            y += ds * sin(mid)
            heading += dtheta
        return Pose(x, y, field.wrap_angle(heading))

    def motion_between(self, start_ns: int, end_ns: int) -> tuple[float, float] | None:
        """(forward m, rotation rad) the encoders recorded from start_ns to end_ns, each end
        interpolated between the samples around it; None when start_ns is older than the
        history kept or there is no history (the slip check then has nothing to compare)."""
        with self._lock:
            times = self._times
            if not times or start_ns < times[0] or end_ns < start_ns:
                return None
            start, end = self._cumulative(start_ns), self._cumulative(end_ns)
        return end[0] - start[0], end[1] - start[1]

    def _cumulative(self, time_ns: int) -> tuple[float, float]:
        """Cumulative (forward, rotation) at time_ns, under the lock, time_ns >= the oldest."""
        times = self._times
        index = bisect.bisect_right(times, time_ns)
        if index >= len(times):
            return self._forward[-1], self._rotation[-1]
        t0, t1 = times[index - 1], times[index]
        weight = (time_ns - t0) / (t1 - t0)
        forward, rotation = self._forward, self._rotation
        return (forward[index - 1] + weight * (forward[index] - forward[index - 1]),
                rotation[index - 1] + weight * (rotation[index] - rotation[index - 1]))

    def __len__(self) -> int:
        with self._lock:
            return len(self._times)


def followed_shares(last: Pose, seen: Pose, motion: tuple[float, float],
                    forward_tolerance_m: float,
                    rotation_tolerance_rad: float) -> tuple[float, float]:
    """The shares (forward, rotation; 0-1) of the encoders' motion (forward m, rotation rad)
    between two vision poses, last and seen, that the robot followed (wheels slipping: beyond
    the paper; docs/robot.md, "Slipping wheels"): for each, 1 within its tolerance of vision's
    motion, with tolerance 0 (no check) or when the wheels moved less than the tolerance (then
    the robot was pushed, not slipping), else vision's motion over the wheels' clipped to 0-1."""
    turned = field.wrap_angle(seen.heading_rad - last.heading_rad)
    mid = last.heading_rad + turned / 2.0
    moved = (seen.x_m - last.x_m) * math.cos(mid) + (seen.y_m - last.y_m) * math.sin(mid)
    return (_share(moved, motion[0], forward_tolerance_m),
            _share(turned, motion[1], rotation_tolerance_rad))


def _share(seen: float, wheels: float, tolerance: float) -> float:
    if tolerance <= 0.0 or abs(wheels) <= tolerance or abs(wheels - seen) <= tolerance:
        return 1.0
    return min(max(seen / wheels, 0.0), 1.0)
