"""Time-parametrised check of our own next motion against moving robots (no ROS; issue 15).

Beyond the paper. The occupancy grid (section 3.2.1) is a snapshot: with obstacle_prediction_s
it also blocks where a moving robot will be, but the flood fill still has no notion of *when*
either robot is where. This check does, in the pattern of the SSL planners of TIGERs Mannheim
(Sumatra's pathfinder: other robots as circles moved along their velocity, radius plus a margin)
and ER-Force: over a short horizon, our robot along the direction it is about to drive and every
moving robot at its constant velocity, sampled every CHECK_STEP_S, must stay apart by

    clearance_m + margin_s * |v_other|        (the faster it goes, the less sure its path)

(or, for a robot already nearer than that, as far apart as they are now: no closer).

If the schema's speed would bring us that close, the largest speed of SPEED_SCALES (a fraction
of the schema's) that keeps them apart is taken; 0 is waiting (Halt). When none keeps them apart
(the other drives into us whatever we do) we wait too: slowing down when a contact cannot be
avoided (issue 15), so that we are not the one who drives in.

Our motion at scale s: from the current forward speed, toward s times the schema's speed at the
schema's acceleration (Halt: at halt_decel_mps2), along the drive direction, no farther than the
schema's length. Units: metres, seconds, radians; field frame.
"""
import math
from dataclasses import dataclass

SPEED_SCALES = (1.0, 0.75, 0.5, 0.25, 0.0)   # tried in this order
CHECK_STEP_S = 0.05


@dataclass(frozen=True)
class MovingRobot:
    """Another robot where it is now (its report moved on by its velocity over the frame age)."""

    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float


@dataclass(frozen=True)
class Motion:
    """Our robot's next motion: from (x, y) along direction_rad, at most length_m."""

    x_m: float
    y_m: float
    direction_rad: float
    length_m: float
    forward_mps: float        # current speed along direction_rad (>= 0)
    speed_mps: float          # the schema's speed
    accel_mps2: float         # the schema's acceleration
    decel_mps2: float         # Halt's deceleration (scale 0)


def _travel_m(motion: Motion, scale: float, t_s: float) -> float:
    """Distance along the direction after t_s, speed ramping from forward_mps to the target."""
    target = scale * motion.speed_mps
    v0 = max(motion.forward_mps, 0.0)
    rate = motion.accel_mps2 if target >= v0 else (
        motion.decel_mps2 if scale == 0.0 else motion.accel_mps2)
    ramp_s = abs(target - v0) / rate
    if t_s <= ramp_s:
        sign = 1.0 if target >= v0 else -1.0
        distance = v0 * t_s + 0.5 * sign * rate * t_s ** 2
    else:
        distance = 0.5 * (v0 + target) * ramp_s + target * (t_s - ramp_s)
    return min(distance, max(motion.length_m, 0.0))


def closest_approach_m(motion: Motion, scale: float, others: list[MovingRobot],
                       horizon_s: float, clearance_m: float, margin_s: float) -> float:
    """The smallest (distance - required separation) over the horizon (after now) and the
    others; negative: too close."""
    c, s = math.cos(motion.direction_rad), math.sin(motion.direction_rad)
    required = [min(clearance_m + margin_s * math.hypot(o.vx_mps, o.vy_mps),
                    math.hypot(o.x_m - motion.x_m, o.y_m - motion.y_m)) for o in others]
    worst = math.inf
    steps = max(1, int(round(horizon_s / CHECK_STEP_S)))
    for k in range(1, steps + 1):
        t_s = horizon_s * k / steps
        along = _travel_m(motion, scale, t_s)
        x, y = motion.x_m + along * c, motion.y_m + along * s
        for other, apart_m in zip(others, required, strict=True):
            gap = math.hypot(other.x_m + other.vx_mps * t_s - x,
                             other.y_m + other.vy_mps * t_s - y) - apart_m
            worst = min(worst, gap)
    return worst


def speed_scale(motion: Motion, others: list[MovingRobot], horizon_s: float,
                clearance_m: float, margin_s: float) -> float:
    """The fraction of the schema's speed to drive at (module docstring): 1 when the motion
    stays clear of every moving robot over horizon_s."""
    if not others or horizon_s <= 0.0:
        return 1.0
    for scale in SPEED_SCALES:
        if closest_approach_m(motion, scale, others, horizon_s, clearance_m,
                              margin_s) >= -1e-9:
            return scale
    return 0.0
