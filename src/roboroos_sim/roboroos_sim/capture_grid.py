"""When the simulated camera captures, and the scene it sees then: a regular grid (no ROS).

A real CCD exposes on its own crystal, on a regular grid; the robot's frame-age estimator
(roboroos_robot/frame_age.py) relies on that grid (c_k = phi + k T). The simulator can only give
the camera the states it published, and those are not regular: 50 Hz in matches, but each state
is stamped with the physics thread's (late) wake-up, and after a stall of the physics thread the
publication grid starts again from that wake-up. Measured in a 40 s match (docs/simulator.md):
intervals between ground-truth stamps p1 6-11 ms, p99 26-54 ms, their phase on the 20 ms grid
wandering by +-10 ms. Rendering the newest state on a free-running timer, or the state nearest
each deadline, inherits all of that (capture intervals of 20, 30, 60 ms; a capture grid that
slips by tens of ms).

So the camera captures at exact deadlines d_k = d_0 + k T (T = 1 / rate_hz, d_0 the first state
received) and draws the scene at d_k interpolated between the two states around it (stamps
t_a < d_k <= t_b, a = (d_k - t_a) / (t_b - t_a)):

    x(d_k) = x_a + a (x_b - x_a),  heading(d_k) = heading_a + a wrap(heading_b - heading_a)

An object that moved faster than max_speed_mps between the two states (a placement, a
teleport) is drawn where it is in the nearer state instead. Deadlines inside a gap between states
longer than max_gap_s are not captured (frames lost: the grid stays). The capture is rendered when
the state after the deadline arrives, about half a ground-truth interval after the deadline.
"""
import math
from dataclasses import dataclass

from roboroos_common.field import wrap_angle
from roboroos_common.vocabulary import RobotPose

RESTART_BACKWARD_S = 1.0    # a stamp this far before the last one restarts the grid (s)


@dataclass(frozen=True)
class Scene:
    """What the camera draws: robots and the ball (None when not on the table), at stamp_s."""
    stamp_s: float
    robots: tuple[RobotPose, ...]
    ball_xy_m: tuple[float, float] | None


@dataclass(frozen=True)
class CaptureCounts:
    captured: int            # frames captured
    missed_deadlines: int    # deadlines in a gap longer than max_gap_s (frames lost)
    stale: int               # states not newer than the last one (ignored)


class CaptureGrid:
    """Feed every ground-truth Scene to offer(); it returns the frames to render."""

    def __init__(self, rate_hz: float, max_gap_s: float = 0.1, max_speed_mps: float = 10.0):
        self.period_s = self._period(rate_hz)
        if not (math.isfinite(max_gap_s) and max_gap_s > 0.0):
            raise ValueError(f'max_gap_s={max_gap_s} must be > 0')
        if not (math.isfinite(max_speed_mps) and max_speed_mps > 0.0):
            raise ValueError(f'max_speed_mps={max_speed_mps} must be > 0')
        self.max_gap_s = max_gap_s
        self.max_speed_mps = max_speed_mps
        self._first_s: float | None = None
        self._next_index = 0
        self._last: Scene | None = None
        self._captured = self._missed = self._stale = 0

    @staticmethod
    def _period(rate_hz: float) -> float:
        if not (math.isfinite(rate_hz) and rate_hz > 0.0):
            raise ValueError(f'rate_hz={rate_hz} must be > 0')
        return 1.0 / rate_hz

    def set_rate(self, rate_hz: float) -> None:
        """A new frame rate: the grid restarts at the next state."""
        self.period_s = self._period(rate_hz)
        self._first_s = None

    def counts(self) -> CaptureCounts:
        return CaptureCounts(self._captured, self._missed, self._stale)

    def deadline_s(self, index: int) -> float:
        """Capture time of frame index (s); index 0 is the first state received."""
        return self._first_s + index * self.period_s

    def offer(self, scene: Scene) -> list[Scene]:
        """One ground-truth state; returns the frames captured up to it (usually 0 or 1)."""
        stamp_s = scene.stamp_s
        if not math.isfinite(stamp_s):
            self._stale += 1
            return []
        last = self._last
        if last is not None and stamp_s <= last.stamp_s:
            if last.stamp_s - stamp_s <= RESTART_BACKWARD_S:
                self._stale += 1
                return []
            self._first_s = None           # the clock went back: a new grid
        self._last = scene
        if self._first_s is None:
            self._first_s, self._next_index = stamp_s, 1
            self._captured += 1
            return [scene]
        frames = []
        gap_s = stamp_s - last.stamp_s
        if gap_s > self.max_gap_s:
            # every deadline in the gap is lost: counted, not visited (a stamp far ahead, from a
            # stalled clock or a hostile message, would otherwise take forever to walk through)
            first_after = max(self._next_index,
                              math.floor((stamp_s - self._first_s) / self.period_s))
            while self.deadline_s(first_after) <= stamp_s:    # at most once: float rounding
                first_after += 1
            self._missed += first_after - self._next_index
            self._next_index = first_after
            return frames
        while (deadline := self.deadline_s(self._next_index)) <= stamp_s:
            self._next_index += 1
            frames.append(interpolate(last, scene, deadline, self.max_speed_mps))
        self._captured += len(frames)
        return frames


def interpolate(before: Scene, after: Scene, stamp_s: float, max_speed_mps: float) -> Scene:
    """The scene at stamp_s between two states (see the module doc); stamp_s in their span."""
    span_s = after.stamp_s - before.stamp_s
    ratio = min(1.0, max(0.0, (stamp_s - before.stamp_s) / span_s))
    nearer = after if ratio >= 0.5 else before
    limit_m = max_speed_mps * span_s
    earlier = {(r.team, r.robot_id): r for r in before.robots}
    robots = []
    for robot in after.robots:
        old = earlier.get((robot.team, robot.robot_id))
        if old is None or math.hypot(robot.x_m - old.x_m, robot.y_m - old.y_m) > limit_m:
            if old is None or nearer is after:
                robots.append(robot)
            else:
                robots.append(old)
            continue
        robots.append(RobotPose(
            robot.team, robot.robot_id, old.x_m + ratio * (robot.x_m - old.x_m),
            old.y_m + ratio * (robot.y_m - old.y_m),
            wrap_angle(old.heading_rad + ratio * wrap_angle(robot.heading_rad - old.heading_rad))))
    ball = nearer.ball_xy_m
    if before.ball_xy_m is not None and after.ball_xy_m is not None:
        (x0, y0), (x1, y1) = before.ball_xy_m, after.ball_xy_m
        if math.hypot(x1 - x0, y1 - y0) <= limit_m:
            ball = (x0 + ratio * (x1 - x0), y0 + ratio * (y1 - y0))
    return Scene(stamp_s, tuple(robots), ball)
