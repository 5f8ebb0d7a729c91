"""The motion schemas Halt, Traverse and Align and the runner that steps them at 1 kHz (no ROS).

Section 3.1: Halt "reduces the robot's velocity until the robot has been stopped"; Traverse and
Align give translation and rotation. "Each schema has a length parameter ... that allows the schema
to terminate safely in the event of loss of communications ... The length of the turn is
determined by encoder feedback ... the length parameter may be modified or the schema switched out
in a smooth transition ... The schemas also have variable acceleration and velocity parameters."

Profile (trapezoidal, shaped by the remaining length d measured from the encoders): the set-point
speed moves toward

    v_target = sign(d) * min(v_max, sqrt(2 a_max |d|))     (exactly: its discrete form below)

by at most a_max * dt per tick, dt the measured tick length. sqrt(2 a |d|) is the highest speed
from which the robot can still stop in |d| at deceleration a, so a short schema is a triangle, a
long one a trapezoid, and a schema whose length ran out with no new information decelerates to
rest. Switching schemas keeps the set-points (v, w) where they are and only changes where they
head, so a switch never makes them jump. The channel a schema does not own (w for Traverse, v for
Align, both for Halt) decays to zero at that channel's deceleration limit.

Curve (beyond the paper, section 4.3: "a new schema ... that allows translational and rotational
velocity to be blended, so that the robot's momentum may be carried through turns"): the forward
channel runs the same length profile, the rotational channel a profile over the turn, both from the
encoders. The forward target is further capped so that the lateral acceleration stays bounded and
the rest of the turn fits into turn_distance_m of travel:

    |v| <= a_lat / w_peak,   |v| <= d_turn * w_peak / (2 |theta_r|),   |v| * |w| <= a_lat,

w_peak = min(w_max, sqrt(a_w |theta_r|)) the peak of the rotational profile for the remaining turn
theta_r (a triangle of duration 2 theta_r / w_peak). The forward target may only rise while
(v + a dt) |w| <= a_lat and w is capped at a_lat / |v|, so v*w never exceeds a_lat once it holds.

Units: forward velocity v (m/s), rotational velocity w (rad/s, counter-clockwise), lengths m/rad.
"""
import enum
import math
from dataclasses import dataclass
from typing import NamedTuple


class SchemaKind(enum.IntEnum):
    """Numbers match roboroos_msgs/RobotStatus SCHEMA_*."""

    HALT = 0
    TRAVERSE = 1
    ALIGN = 2
    CURVE = 3


@dataclass(frozen=True)
class CurveLimits:
    """The rotational half of a Curve: turn (rad, counter-clockwise positive) and its limits.

    rotation_speed_radps, rotation_accel_radps2 (> 0); lateral_accel_mps2: bound on v*w (> 0);
    turn_distance_m: travel in which the rest of the turn should fit (> 0).
    """

    turn_rad: float
    rotation_speed_radps: float
    rotation_accel_radps2: float
    lateral_accel_mps2: float = 3.0
    turn_distance_m: float = 0.15


@dataclass(frozen=True)
class Schema:
    """One schema instance.

    length: m for Traverse (negative: backwards), rad for Align (counter-clockwise positive);
        unused for Halt.
    max_speed: m/s or rad/s (> 0). max_accel: m/s^2 or rad/s^2 (> 0); for Halt, the forward
        deceleration (the rotational one comes from the runner's limits).
    tag: free text for status and tests (e.g. 'kick').
    curve: the turn of a Curve (length is then its forward length, m); None otherwise.
    """

    kind: SchemaKind
    length: float = 0.0
    max_speed: float = 1.0
    max_accel: float = 1.0
    tag: str = ''
    curve: CurveLimits | None = None


def halt(decel_mps2: float, tag: str = '') -> Schema:
    return Schema(SchemaKind.HALT, 0.0, 1.0, decel_mps2, tag)


def traverse(length_m: float, speed_mps: float, accel_mps2: float, tag: str = '') -> Schema:
    return Schema(SchemaKind.TRAVERSE, length_m, speed_mps, accel_mps2, tag)


def align(angle_rad: float, speed_radps: float, accel_radps2: float, tag: str = '') -> Schema:
    return Schema(SchemaKind.ALIGN, angle_rad, speed_radps, accel_radps2, tag)


def curve(length_m: float, turn_rad: float, speed_mps: float, accel_mps2: float,
          rotation_speed_radps: float, rotation_accel_radps2: float,
          lateral_accel_mps2: float = 3.0, turn_distance_m: float = 0.15,
          tag: str = '') -> Schema:
    return Schema(SchemaKind.CURVE, length_m, speed_mps, accel_mps2, tag,
                  CurveLimits(turn_rad, rotation_speed_radps, rotation_accel_radps2,
                              lateral_accel_mps2, turn_distance_m))


@dataclass(frozen=True)
class RunnerLimits:
    """Decelerations for the channel a schema does not own."""

    forward_decel_mps2: float = 2.0
    rotation_decel_radps2: float = 20.0


class Odometry(NamedTuple):
    """Cumulative wheel travel turned into robot motion: forward (m) and rotation (rad); a
    tuple, made every tick of the 1 kHz loop."""

    forward_m: float
    rotation_rad: float


class SetPoint(NamedTuple):
    """The active schema's velocity this tick (m/s, rad/s); a tuple, made every tick."""

    forward_mps: float
    rotation_radps: float


_TRAVERSE, _ALIGN, _CURVE = SchemaKind.TRAVERSE, SchemaKind.ALIGN, SchemaKind.CURVE


def approach(current: float, target: float, max_change: float) -> float:
    """current moved toward target by at most max_change (>= 0)."""
    if target > current:
        return min(target, current + max_change)
    return max(target, current - max_change)


def profile_speed(current: float, remaining: float, max_speed: float, max_accel: float,
                  dt_s: float) -> float:
    """Next set-point speed of a length-limited trapezoidal profile.

    Args:
        current: the present set-point (signed, m/s or rad/s).
        remaining: signed length still to go (m or rad); 0 or of the other sign: stop.
        max_speed, max_accel: profile limits (> 0).
        dt_s: measured tick length (s).
    """
    # sqrt(2 a d): still able to stop in d; the discrete version for a tick of dt, from
    # v dt + v^2 / 2a = d, keeps a long tick from carrying the robot past the end
    distance = abs(remaining)
    half_step = max_accel * dt_s / 2.0
    stop_speed = math.sqrt(2.0 * max_accel * distance + half_step * half_step) - half_step
    target = math.copysign(min(max_speed, stop_speed, distance / dt_s if dt_s > 0 else 0.0),
                           remaining)
    return approach(current, target, max_accel * dt_s)


class SchemaRunner:
    """Steps the active schema; owned by the 1 kHz thread.

    switch() may be called between steps (the node hands schemas over through a locked slot and
    the 1 kHz thread calls switch() itself, so no lock is needed here).
    """

    def __init__(self, limits: RunnerLimits):
        self._limits = limits
        self._schema = halt(limits.forward_decel_mps2)
        self._start = Odometry(0.0, 0.0)
        self._forward_mps = 0.0
        self._rotation_radps = 0.0
        self._progress = 0.0

    @property
    def schema(self) -> Schema:
        return self._schema

    @property
    def set_point(self) -> SetPoint:
        return SetPoint(self._forward_mps, self._rotation_radps)

    @property
    def progress(self) -> float:
        """Length travelled since the active schema started (m or rad, signed)."""
        return self._progress

    @property
    def finished(self) -> bool:
        """The schema's length is used up and both set-points are zero."""
        return is_finished(self._schema, self._forward_mps, self._rotation_radps, self._progress)

    def fields(self) -> tuple:
        """(schema, forward set-point, rotation set-point, progress): the runner's state in one
        tuple, for schema_loop's per-tick snapshot (is_finished and SetPoint work on it)."""
        return self._schema, self._forward_mps, self._rotation_radps, self._progress

    def switch(self, schema: Schema, odometry: Odometry) -> None:
        """Make schema active from now; set-points carry over (no velocity jump)."""
        if schema.max_speed <= 0.0 or schema.max_accel <= 0.0:
            raise ValueError(f'schema {schema.kind.name}: max_speed {schema.max_speed} and '
                             f'max_accel {schema.max_accel} must be > 0')
        if not math.isfinite(schema.length):
            raise ValueError(f'schema {schema.kind.name}: length {schema.length} is not finite')
        if schema.kind == SchemaKind.CURVE:
            limits = schema.curve
            if limits is None or not math.isfinite(limits.turn_rad) or min(
                    limits.rotation_speed_radps, limits.rotation_accel_radps2,
                    limits.lateral_accel_mps2, limits.turn_distance_m) <= 0.0:
                raise ValueError(f'schema CURVE: limits {limits} must be finite and > 0')
        self._schema = schema
        self._start = odometry
        self._progress = 0.0

    def step(self, dt_s: float, odometry: Odometry) -> SetPoint:
        """Advance by the measured tick dt_s (s) with the latest encoder odometry."""
        schema = self._schema
        kind = schema.kind
        if kind == _TRAVERSE:
            self._progress = progress = odometry.forward_m - self._start.forward_m
            forward = profile_speed(self._forward_mps, _remaining(schema.length, progress),
                                    schema.max_speed, schema.max_accel, dt_s)
            rotation = approach(self._rotation_radps, 0.0,
                                self._limits.rotation_decel_radps2 * dt_s)
        elif kind == _ALIGN:
            self._progress = progress = odometry.rotation_rad - self._start.rotation_rad
            rotation = profile_speed(self._rotation_radps, _remaining(schema.length, progress),
                                     schema.max_speed, schema.max_accel, dt_s)
            forward = approach(self._forward_mps, 0.0, self._limits.forward_decel_mps2 * dt_s)
        elif kind == _CURVE:
            start = self._start
            self._progress = progress = odometry.forward_m - start.forward_m
            turned = odometry.rotation_rad - start.rotation_rad
            forward, rotation = curve_speeds(
                self._forward_mps, self._rotation_radps, _remaining(schema.length, progress),
                _remaining(schema.curve.turn_rad, turned), schema, dt_s)
        else:
            self._progress = 0.0
            forward = approach(self._forward_mps, 0.0, schema.max_accel * dt_s)
            rotation = approach(self._rotation_radps, 0.0,
                                self._limits.rotation_decel_radps2 * dt_s)
        self._forward_mps = forward
        self._rotation_radps = rotation
        return tuple.__new__(SetPoint, (forward, rotation))  # SetPoint(...) without its __new__


def is_finished(schema: Schema, forward_mps: float, rotation_radps: float,
                progress: float) -> bool:
    """SchemaRunner.finished of a runner with these fields."""
    if forward_mps != 0.0 or rotation_radps != 0.0:
        return False
    if schema.kind == SchemaKind.HALT:
        return True
    return abs(schema.length - progress) < 1e-3 or (
        schema.length * (schema.length - progress) <= 0.0)


def curve_speeds(forward_mps: float, rotation_radps: float, remaining_m: float,
                 remaining_rad: float, schema: Schema, dt_s: float) -> tuple[float, float]:
    """Next (v, w) set-points of a Curve (module docstring: the caps and why v*w stays bounded).

    Args:
        forward_mps, rotation_radps: present set-points.
        remaining_m, remaining_rad: forward length and turn still to go (signed; 0 = done).
        schema: the Curve (max_speed/max_accel forward, schema.curve rotational).
        dt_s: measured tick length (s).
    """
    limits = schema.curve
    lateral = limits.lateral_accel_mps2
    cap_mps = schema.max_speed
    turn = abs(remaining_rad)
    if turn > 0.0:
        peak_radps = min(limits.rotation_speed_radps,
                         math.sqrt(limits.rotation_accel_radps2 * turn))
        cap_mps = min(cap_mps, lateral / peak_radps,
                      limits.turn_distance_m * peak_radps / (2.0 * turn))
    if rotation_radps != 0.0:
        cap_mps = min(cap_mps, lateral / abs(rotation_radps))
    forward = profile_speed(forward_mps, remaining_m, cap_mps, schema.max_accel, dt_s)
    cap_radps = limits.rotation_speed_radps
    if forward != 0.0:
        cap_radps = min(cap_radps, lateral / abs(forward))
    rotation = profile_speed(rotation_radps, remaining_rad, cap_radps,
                             limits.rotation_accel_radps2, dt_s)
    return forward, rotation


def _remaining(length: float, progress: float) -> float:
    """Signed length left; 0 once progress reached or passed the length (never reverse)."""
    remaining = length - progress
    if remaining * length <= 0.0:
        return 0.0
    return remaining
