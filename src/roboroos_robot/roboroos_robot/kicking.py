"""The kicking routine: get behind the ball and head-butt it toward the commanded point (no ROS).

Section 3.2.2, four cases:
  1. behind the ball in the kick zone and aligned: Traverse 36 cm at 3 m/s^2 and 3 m/s
     (robot_hardware.KICK_*), the "thump";
  2. in the kick zone but misaligned: Align by the heading error;
  3. the ball is moving and the robot is already in the kick zone the ball is carrying toward
     it: wait there, Aligning to aim ("ball velocity from the previous two reported values");
  4. otherwise: navigate to the predicted kick zone (general navigation does the path).

Kick zone geometry (ours; the paper gives none). With ball B, target T and kick direction
u = (T - B) / |T - B|, the kick point is K = B - kick_standoff_m * u, the robot's centre one
robot-half-length plus a ball radius plus a gap behind the ball. A robot at R is in the zone when
its distance behind the ball along u, b = (B - R) . u, lies in [contact_m, kick_standoff_m
+ along_tolerance_m] and its offset across the line |(R - B) x u| <= lateral_tolerance_m (the
ball then meets the middle third of its 120 mm front). Aligned: |heading - angle(u)| <=
kick_aligned_tolerance_rad (the paper observes kicks within +-10 deg).

Wall line (ours, beyond the paper; kick_wall_margin_m > 0): when the robot's footprint, facing
along u, would come within kick_wall_margin_m of a wall at K or where its front meets the ball
(a ball near a wall kicked toward the field's inside puts K in the wall), the kick line turns
the least that lets it fit; a ball on a wall, where no line fits, is kicked along the wall from
beside the line, the robot's centre ROBOT_WIDTH_M / 2 + kick_wall_margin_m off the wall, so the
ball meets its front off the middle and runs along the wall (wall_line). The paper's rule leaves
the robot at the kick point clamped inside the field, out of the zone, halted (two traced
matches, docs/results.md issue 15: a corner ball lay still 10-11 s).

Run-in (ours, beyond the paper; kick_run_in_m > 0): a robot already on the kick line and
aligned, up to kick_run_in_m behind the zone's back edge, with no other robot between it and the
ball, kicks from there (case 1) instead of driving on to K and stopping: the kick Traverse starts
from the set-point it was driving at (schemas.SchemaRunner.switch carries it over) and is
lengthened by the extra run-up, so the ball is met faster (docs/robot.md "Kick speed": from rest
at K the front meets it at about 0.67 m/s after 74 mm). A robot there not aimed drives on to K
(case 4), or with kick_run_in_align Aligns there (case 2) and kicks from rest with the longer
run-up.

Prediction (cases 3 and 4): the ball rolls on at its estimated velocity (no friction, clamped to
the field); K(t) follows it. Case 3 when the robot is in the zone of B(t) for some t in
(0, horizon]; case 4 heads for K(t*) with t* the fixed point of t = |K(t) - R| / approach speed.
Frame: field frame, metres, radians, seconds.
"""
import enum
import math
from dataclasses import dataclass
from typing import NamedTuple

from roboroos_common import field, robot_hardware
from roboroos_common.validation import field_errors

from . import navigation, schemas
from .path_integration import Pose

KICK_STOP_GAP_M = 0.02   # a kick stopped short ends this far from the robot in its path
KICK_PREDICTION_STEP_S = 0.05   # a moving robot's places for kick_stop_short, this far apart
# another robot's extent, any way it faces (its half diagonal), and the band round a kicker's
# path that such a robot's centre must keep out of (the kicker's half width plus that extent)
OTHER_EXTENT_M = math.hypot(field.ROBOT_LENGTH_M, field.ROBOT_WIDTH_M) / 2.0
PATH_CORRIDOR_M = field.ROBOT_WIDTH_M / 2.0 + OTHER_EXTENT_M
WALL_AHEAD_M = 0.25      # wall line: no push along a wall toward another wall this near the ball
WALL_TURN_STEP_RAD = math.radians(5.0)   # wall line: the turns tried, in steps of this
WALL_APPROACH_M = 0.25   # wall line: the final approach starts this far from the kick point
WALL_MIN_RUN_UP_M = 0.01  # wall line: a kick point moved up to the ball keeps this much run-up
WALL_RUN_UP_STEP_M = 0.01  # ... in steps of this


class KickCase(enum.IntEnum):
    """Numbers as in roboroos_msgs/RobotStatus kick_case."""

    NONE = 0
    KICK = 1
    ALIGN = 2
    WAIT = 3
    NAVIGATE = 4


@dataclass(frozen=True)
class KickConfig:
    kick_standoff_m: float = 0.17
    contact_m: float = field.BALL_CONTACT_M
    along_tolerance_m: float = 0.06
    lateral_tolerance_m: float = 0.035
    kick_aligned_tolerance_rad: float = math.radians(8.0)
    moving_ball_speed_mps: float = 0.15
    horizon_s: float = 1.5
    approach_speed_mps: float = 0.8
    final_approach_m: float = 0.15
    kick_length_m: float = robot_hardware.KICK_TRAVERSE_M
    kick_accel_mps2: float = robot_hardware.KICK_ACCEL_MPS2
    kick_speed_mps: float = robot_hardware.KICK_SPEED_MPS
    kick_aim_for_ball_motion: bool = False  # ours, beyond the paper: see aimed_direction()
    kicked_ball_speed_mps: float = 0.9      # what a kick gives a ball at rest, along the kick
    kick_stop_short: bool = False           # ours, beyond the paper: see kick_length_m_for()
    kick_min_push_m: float = 0.05           # a kick stopped short still pushes this far
    kick_stop_short_horizon_s: float = 0.0  # ours: robots moved on by their velocity this far
    kick_wall_margin_m: float = 0.0         # ours, beyond the paper: see wall_line(); 0: off
    kick_ball_age_compensation: bool = False  # ours, beyond the paper: see ball_now()
    kick_contest_distance_m: float = 0.0    # ours: see aligned_tolerance_rad(); 0: off
    kick_contest_tolerance_rad: float = math.radians(8.0)
    kick_run_in_m: float = 0.0              # ours: see run_in_behind_m(); 0: off
    kick_run_in_align: bool = False         # ours: with kick_run_in_m, Align there if not aimed

    def validate(self) -> list[str]:
        errors = field_errors(self, positive=('kick_standoff_m', 'kick_min_push_m',
                                              'kick_accel_mps2', 'kick_speed_mps'),
                              non_negative=('kick_aligned_tolerance_rad',
                                            'kick_wall_margin_m', 'kick_stop_short_horizon_s',
                                            'kick_contest_distance_m',
                                            'kick_contest_tolerance_rad', 'kick_run_in_m'))
        # the ball's centre, a ball radius off the wall, must still meet the robot's front
        if self.kick_wall_margin_m > field.BALL_RADIUS_M:
            errors.append(f'kick_wall_margin_m {self.kick_wall_margin_m} must be at most the '
                          f'ball radius {field.BALL_RADIUS_M:.4f} m')
        # a kick faster than the field robot's datasheet would be a set-point the wheels lag
        # (robot_hardware, paper 2.5: 3.6 m/s^2, 3.4 m/s)
        if self.kick_accel_mps2 > robot_hardware.FIELD_MAX_ACCEL_MPS2:
            errors.append(f'kick_accel_mps2 {self.kick_accel_mps2} must be at most the '
                          f'robot\'s {robot_hardware.FIELD_MAX_ACCEL_MPS2} m/s^2')
        if self.kick_speed_mps > robot_hardware.FIELD_TOP_SPEED_MPS:
            errors.append(f'kick_speed_mps {self.kick_speed_mps} must be at most the '
                          f'robot\'s {robot_hardware.FIELD_TOP_SPEED_MPS} m/s')
        return errors


@dataclass(frozen=True)
class KickDecision:
    """case; schema to run (None: keep the running kick, or navigate to goal_xy_m)."""

    case: KickCase
    schema: schemas.Schema | None
    goal_xy_m: tuple[float, float] | None = None


class KickLine(NamedTuple):
    """The kick line's heading (rad), the kick point's offset across it (m, zone_offsets' lateral
    axis) and its distance behind the ball (m): (direction, 0, kick_standoff_m) but for
    wall_line."""

    direction_rad: float
    offset_m: float
    standoff_m: float


class BallVelocity:
    """Ball velocity from the previous two reported positions (paper 3.2.2)."""

    def __init__(self, max_gap_s: float = 0.5):
        self._last: tuple[float, float, int] | None = None
        self._max_gap_ns = int(max_gap_s * 1e9)
        self.vx_mps = 0.0
        self.vy_mps = 0.0

    def update(self, x_m: float, y_m: float, time_ns: int) -> tuple[float, float]:
        if self._last is not None:
            gap_ns = time_ns - self._last[2]
            if 0 < gap_ns <= self._max_gap_ns:
                self.vx_mps = (x_m - self._last[0]) / (gap_ns * 1e-9)
                self.vy_mps = (y_m - self._last[1]) / (gap_ns * 1e-9)
            elif gap_ns > self._max_gap_ns:
                self.vx_mps = self.vy_mps = 0.0
        self._last = (x_m, y_m, time_ns)
        return self.vx_mps, self.vy_mps


def kick_direction(ball_xy: tuple[float, float], target_xy: tuple[float, float]) -> float:
    """Heading (rad) of the kick line from the ball toward the target."""
    return math.atan2(target_xy[1] - ball_xy[1], target_xy[0] - ball_xy[0])


def aimed_direction(ball_xy: tuple[float, float], velocity: tuple[float, float],
                    target_xy: tuple[float, float], config: KickConfig) -> float:
    """The kick line's heading (rad): toward the target, or, with kick_aim_for_ball_motion,
    turned so that the ball's motion across the kick line, which a head-butt leaves it (only
    the component along the line changes, to about kicked_ball_speed_mps), plus the kick sends
    it at the target. The paper kicks straight at the target, so a ball rolling across leaves
    the robot bent by atan(across speed / kick speed).
    """
    wanted = kick_direction(ball_xy, target_xy)
    speed = config.kicked_ball_speed_mps
    vx, vy = velocity
    if (not config.kick_aim_for_ball_motion
            or math.hypot(vx, vy) < config.moving_ball_speed_mps):
        return wanted
    line = wanted
    for _ in range(8):
        ux, uy = math.cos(line), math.sin(line)
        along = vx * ux + vy * uy
        result = (speed * ux + vx - along * ux, speed * uy + vy - along * uy)
        line = field.wrap_angle(line - field.wrap_angle(math.atan2(result[1], result[0])
                                                        - wanted))
    return line


def kick_point(ball_xy: tuple[float, float], direction_rad: float,
               config: KickConfig, offset_m: float = 0.0,
               standoff_m: float | None = None) -> tuple[float, float]:
    """K = B - s * u + offset_m * l (m), s = kick_standoff_m, l = (u_y, -u_x) the lateral axis
    of zone_offsets (offset_m and a shorter s: wall_line's; 0 and None for the paper's kick)."""
    if standoff_m is None:
        standoff_m = config.kick_standoff_m
    ux, uy = math.cos(direction_rad), math.sin(direction_rad)
    x_m, y_m = ball_xy[0] - standoff_m * ux, ball_xy[1] - standoff_m * uy
    if offset_m:
        x_m, y_m = x_m + offset_m * uy, y_m - offset_m * ux
    return x_m, y_m


def _walls() -> tuple[tuple[tuple[float, float], float], ...]:
    """Every wall as (inward unit normal n, offset c), the wall at n . p = c (the goal mouths
    count as wall: the kick point stays on the field)."""
    half_x, half_y = field.HALF_LENGTH_M, field.HALF_WIDTH_M
    return (((0.0, -1.0), -half_y), ((0.0, 1.0), -half_y), ((-1.0, 0.0), -half_x),
            ((1.0, 0.0), -half_x))


def _wall_clearance_m(point: tuple[float, float], normal: tuple[float, float],
                      offset: float) -> float:
    """Distance (m) of point inside the wall n . p = offset (negative: beyond it)."""
    return normal[0] * point[0] + normal[1] * point[1] - offset


def _footprint_clear(centre: tuple[float, float], heading_rad: float, margin_m: float) -> bool:
    """The robot's footprint at centre facing heading_rad keeps margin_m inside every wall."""
    ux, uy = math.cos(heading_rad), math.sin(heading_rad)
    for normal, offset in _walls():
        facing = abs(ux * normal[0] + uy * normal[1])
        extent_m = (field.ROBOT_LENGTH_M / 2.0 * facing
                    + field.ROBOT_WIDTH_M / 2.0 * math.sqrt(max(0.0, 1.0 - facing * facing)))
        if _wall_clearance_m(centre, normal, offset) < extent_m + margin_m:
            return False
    return True


def _wall_ahead(ball_xy: tuple[float, float], direction_rad: float) -> bool:
    """A wall within WALL_AHEAD_M of the ball along the line: the kick would run into it."""
    ahead = (ball_xy[0] + WALL_AHEAD_M * math.cos(direction_rad),
             ball_xy[1] + WALL_AHEAD_M * math.sin(direction_rad))
    return any(_wall_clearance_m(ahead, n, c) < 0.0 for n, c in _walls())


def _line_fits(ball_xy: tuple[float, float], direction_rad: float, config: KickConfig) -> bool:
    """A robot facing along the line fits at its kick point and where its front meets the ball."""
    ux, uy = math.cos(direction_rad), math.sin(direction_rad)
    contact = (ball_xy[0] - config.contact_m * ux, ball_xy[1] - config.contact_m * uy)
    return (_footprint_clear(kick_point(ball_xy, direction_rad, config), direction_rad,
                             config.kick_wall_margin_m)
            and _footprint_clear(contact, direction_rad, config.kick_wall_margin_m))


def wall_line(ball_xy: tuple[float, float], direction_rad: float,
              config: KickConfig) -> KickLine:
    """The kick line for a kick along direction_rad.

    The paper's (kick_wall_margin_m 0, or a line whose robot fits): direction_rad, offset 0,
    kick_standoff_m. Otherwise (ours) the least-turned line, in WALL_TURN_STEP_RAD steps, on
    which a robot fits at the kick point and at the ball, kick_wall_margin_m inside every
    wall, and which meets no wall within WALL_AHEAD_M of the ball (the kick would drive into
    it); with none (a ball on a wall), the line along a wall the ball is on, the sense nearest
    direction_rad that has no wall within WALL_AHEAD_M ahead of the ball and does not run along
    our end wall (our goal mouth), kicked from beside the line with the robot's centre
    ROBOT_WIDTH_M / 2 + kick_wall_margin_m off that wall (the offset), from the farthest kick
    point behind the ball, down to WALL_MIN_RUN_UP_M of run-up, that lies inside the other
    walls (a corner: a push more than a kick); with none of those, the paper's line.
    """
    paper = KickLine(direction_rad, 0.0, config.kick_standoff_m)
    margin_m = config.kick_wall_margin_m
    if margin_m <= 0.0 or _line_fits(ball_xy, direction_rad, config):
        return paper
    steps = int(math.pi / WALL_TURN_STEP_RAD)
    for step in range(1, steps + 1):
        for sign in (1.0, -1.0):
            turned = field.wrap_angle(direction_rad + sign * step * WALL_TURN_STEP_RAD)
            if _line_fits(ball_xy, turned, config) and not _wall_ahead(ball_xy, turned):
                return KickLine(turned, 0.0, config.kick_standoff_m)
    ux, uy = math.cos(direction_rad), math.sin(direction_rad)
    walls = _walls()
    shortest_m = config.contact_m + WALL_MIN_RUN_UP_M
    standoffs = [config.kick_standoff_m - i * WALL_RUN_UP_STEP_M for i in range(
        int((config.kick_standoff_m - shortest_m) / WALL_RUN_UP_STEP_M) + 1)]
    best = None
    for normal, offset in walls[:3]:       # not our end wall (x = -half length)
        inside_m = field.ROBOT_WIDTH_M / 2.0 + margin_m - _wall_clearance_m(ball_xy, normal,
                                                                            offset)
        if inside_m < 0.0:
            continue
        for sense in (1.0, -1.0):
            along = (-sense * normal[1], sense * normal[0])
            heading = math.atan2(along[1], along[0])
            score = along[0] * ux + along[1] * uy
            if _wall_ahead(ball_xy, heading) or (best is not None and score <= best[0]):
                continue
            # the offset on zone_offsets' lateral axis l = (u_y, -u_x), toward the inside
            offset_m = inside_m * (normal[0] * along[1] - normal[1] * along[0])
            standoff_m = next((s_m for s_m in standoffs if _footprint_clear(
                kick_point(ball_xy, heading, config, offset_m, s_m), heading, 0.0)), None)
            if standoff_m is not None:
                best = (score, KickLine(heading, offset_m, standoff_m))
    return paper if best is None else best[1]


def kick_line(ball_xy: tuple[float, float], velocity: tuple[float, float],
              target_xy: tuple[float, float], config: KickConfig) -> KickLine:
    """The kick's line: aimed_direction, then wall_line."""
    return wall_line(ball_xy, aimed_direction(ball_xy, velocity, target_xy, config), config)


def zone_offsets(robot: Pose, ball_xy: tuple[float, float],
                 direction_rad: float) -> tuple[float, float]:
    """(behind, lateral): distance behind the ball along the kick line and across it (m)."""
    ux, uy = math.cos(direction_rad), math.sin(direction_rad)
    dx, dy = robot.x_m - ball_xy[0], robot.y_m - ball_xy[1]
    return -(dx * ux + dy * uy), dx * uy - dy * ux


def in_kick_zone(robot: Pose, ball_xy: tuple[float, float], direction_rad: float,
                 config: KickConfig, offset_m: float = 0.0) -> bool:
    """The robot is behind the ball on the kick line (offset_m beside it: wall_line's)."""
    behind, lateral = zone_offsets(robot, ball_xy, direction_rad)
    return (config.contact_m <= behind <= config.kick_standoff_m + config.along_tolerance_m
            and abs(lateral - offset_m) <= config.lateral_tolerance_m)


def _clamp_to_field(x_m: float, y_m: float, margin_m: float) -> tuple[float, float]:
    half_x = field.HALF_LENGTH_M - margin_m
    half_y = field.HALF_WIDTH_M - margin_m
    return max(-half_x, min(half_x, x_m)), max(-half_y, min(half_y, y_m))


def predict_ball(ball_xy: tuple[float, float], velocity: tuple[float, float],
                 t_s: float) -> tuple[float, float]:
    return _clamp_to_field(ball_xy[0] + velocity[0] * t_s, ball_xy[1] + velocity[1] * t_s,
                           field.BALL_RADIUS_M)


def _segment_clear_of(point: tuple[float, float], a: tuple[float, float],
                      b: tuple[float, float], clearance_m: float) -> bool:
    ax, ay = a
    bx, by = b
    px, py = point
    length_sq = (bx - ax) ** 2 + (by - ay) ** 2
    t = 0.0 if length_sq == 0 else max(0.0, min(1.0, ((px - ax) * (bx - ax)
                                                     + (py - ay) * (by - ay)) / length_sq))
    return math.hypot(ax + t * (bx - ax) - px, ay + t * (by - ay) - py) >= clearance_m


class OtherRobot(NamedTuple):
    """Another robot as the kick takes it: centre (m), velocity (m/s; zero when not measured),
    and whether it is theirs. Plain tuples (x, y) and (x, y, vx, vy) read as robots of theirs."""

    x_m: float
    y_m: float
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    theirs: bool = True


def kick_length_m_for(robot: Pose, ball_xy: tuple[float, float], robots_xy,
                      config: KickConfig, extra_m: float = 0.0) -> float:
    """The kick's Traverse length (m): kick_length_m (36 cm, paper 3.2.2), or with
    kick_stop_short (ours) as far as the robot can go before it would reach another robot in
    its path, KICK_STOP_GAP_M short, but always kick_min_push_m beyond where its front meets
    the ball. The ball is hit as before, and the robot that kicked stops instead of ramming
    the one behind the ball (issue 15: most of the contacts ours drove into faster than
    0.5 m/s were kicks). Robots of theirs in their defence area do not count: a shot runs on
    through a keeper on its line, which is how the arena's goals against `chaser` go in (the
    ball squeezed past the keeper along the goal line; docs/results.md). Ours there do: a
    team-mate screening their keeper (maps screen_depth_m) was rammed at 0.9 m/s (docs/results.md,
    "Kicks into our own screen"). With kick_stop_short_horizon_s > 0 a moving robot counts at
    every place its reported velocity takes it within that time (the Traverse lasts about
    0.5 s): robots crossing into the kick's path were the rest of those contacts
    (docs/results.md, "Which hard contacts are left").

    robots_xy: the other robots, ours and theirs, each an OtherRobot or a tuple of its
    fields. extra_m: run-up beyond the kick point's (m, run_in_behind_m's kick), added to
    kick_length_m so the ball is met as far from the Traverse's end as from K.
    """
    full_m = config.kick_length_m + extra_m
    if not config.kick_stop_short:
        return full_m
    room_m = room_ahead_m(robot.x_m, robot.y_m, robot.heading_rad, robots_xy,
                          config.kick_stop_short_horizon_s, _their_keeper_place)
    to_ball_m = (ball_xy[0] - robot.x_m) * math.cos(robot.heading_rad) + (
        ball_xy[1] - robot.y_m) * math.sin(robot.heading_rad)
    return min(full_m, max(room_m, to_ball_m - config.contact_m + config.kick_min_push_m))


def _their_keeper_place(other: OtherRobot, x_m: float, y_m: float) -> bool:
    """A shot runs on through a robot of theirs in their defence area (kick_length_m_for)."""
    return other.theirs and field.in_defence_area(x_m, y_m, ours=False)


def room_ahead_m(x_m: float, y_m: float, direction_rad: float, robots_xy,
                 horizon_s: float = 0.0, let_through=None) -> float:
    """How far a robot at (x, y) may drive along direction_rad before its front comes within
    KICK_STOP_GAP_M of another robot in its path (m; inf when none; negative when it already
    has). Another robot is in the path when its centre lies ahead within PATH_CORRIDOR_M of the
    line; its reach is its half diagonal, whichever way it faces. With horizon_s > 0 a moving
    one counts at every place its velocity takes it within that time, KICK_PREDICTION_STEP_S
    apart. let_through(other, x, y) -> True skips a robot at one of its places.

    robots_xy: OtherRobot or a tuple of its fields, each."""
    ux, uy = math.cos(direction_rad), math.sin(direction_rad)
    reach_m = field.ROBOT_LENGTH_M / 2.0 + OTHER_EXTENT_M
    room_m = math.inf
    steps = max(1, math.ceil(horizon_s / KICK_PREDICTION_STEP_S))
    for entry in robots_xy:
        other = OtherRobot(*entry)
        moving = horizon_s > 0.0 and (other.vx_mps != 0.0 or other.vy_mps != 0.0)
        for index in range(steps + 1 if moving else 1):
            t_s = horizon_s * index / steps
            place_x_m = other.x_m + other.vx_mps * t_s
            place_y_m = other.y_m + other.vy_mps * t_s
            if let_through is not None and let_through(other, place_x_m, place_y_m):
                continue
            dx, dy = place_x_m - x_m, place_y_m - y_m
            along, across = dx * ux + dy * uy, abs(dx * uy - dy * ux)
            if along > 0.0 and across < PATH_CORRIDOR_M:
                room_m = min(room_m, along - reach_m - KICK_STOP_GAP_M)
    return room_m


def run_in_behind_m(robot: Pose, ball_xy: tuple[float, float], direction_rad: float,
                    robots_xy, config: KickConfig, offset_m: float = 0.0) -> float | None:
    """How far behind the zone's back edge the robot is (m) when it may kick from there, else
    None: with kick_run_in_m > 0 (ours), a robot across the line as the zone allows, at most
    kick_run_in_m behind the zone (kick_standoff_m + along_tolerance_m behind the ball), with
    no other robot between it and the ball (a centre nearer along its heading than where its
    own centre meets the ball, and within its half width plus the other's half diagonal, any
    way that one faces, of its path; robots beside or beyond the ball are kick_stop_short's).
    Aimed, it then need not stop at K first: a robot driving along the line keeps its speed
    into the kick (module docstring); the caller checks the aim."""
    if config.kick_run_in_m <= 0.0:
        return None
    behind, lateral = zone_offsets(robot, ball_xy, direction_rad)
    extra_m = behind - (config.kick_standoff_m + config.along_tolerance_m)
    if not 0.0 < extra_m <= config.kick_run_in_m or abs(lateral - offset_m) > \
            config.lateral_tolerance_m:
        return None
    ux, uy = math.cos(direction_rad), math.sin(direction_rad)
    for entry in robots_xy:
        dx, dy = entry[0] - robot.x_m, entry[1] - robot.y_m
        if 0.0 < dx * ux + dy * uy < behind - config.contact_m and abs(
                dx * uy - dy * ux) < PATH_CORRIDOR_M:
            return None
    return extra_m


def ball_now(ball_xy: tuple[float, float], velocity: tuple[float, float], age_s: float,
             config: KickConfig) -> tuple[float, float]:
    """Where the ball is when the robot decides (m): with kick_ball_age_compensation (ours)
    and a ball rolling at moving_ball_speed_mps or more, its reported position moved on by its
    velocity over the frame age age_s, as path integration moves the robot's own pose (paper
    3.3); else as reported (the paper: a ball at 0.3 m/s is 3 cm behind at a 100 ms frame
    age, more than the zone's lateral 3.5 cm allow for a kick across it)."""
    if (not config.kick_ball_age_compensation or age_s <= 0.0
            or math.hypot(*velocity) < config.moving_ball_speed_mps):
        return ball_xy
    return predict_ball(ball_xy, velocity, age_s)


def aligned_tolerance_rad(ball_xy: tuple[float, float], robots_xy, config: KickConfig) -> float:
    """How well the robot must be aimed to kick (rad): kick_aligned_tolerance_rad, or with
    kick_contest_distance_m > 0 (ours) kick_contest_tolerance_rad while another robot's centre
    is within that of the ball: a contested ball is kicked before the other robot takes it
    rather than aimed finer (docs/results.md, issue 15: half the kicks in matches against
    `chaser` had another robot touching the ball within 0.12 s)."""
    reach_m = config.kick_contest_distance_m
    if reach_m > 0.0 and any(math.hypot(entry[0] - ball_xy[0], entry[1] - ball_xy[1]) <= reach_m
                             for entry in robots_xy):
        return config.kick_contest_tolerance_rad
    return config.kick_aligned_tolerance_rad


def decide(robot: Pose, ball_xy: tuple[float, float], ball_velocity: tuple[float, float],
           target_xy: tuple[float, float], kick_running: bool, config: KickConfig,
           nav: navigation.NavConfig, robots_xy=(), ball_age_s: float = 0.0) -> KickDecision:
    """Which of the four cases applies and what to run.

    Args:
        robot: compensated pose (m, rad). ball_xy, ball_velocity: m, m/s (last two reports).
        target_xy: where the ball should go (m). kick_running: the case-1 Traverse started
            earlier is still running (it is left to finish its 36 cm).
        robots_xy: the other robots (OtherRobot or its fields as a tuple), for
            kick_stop_short, the run-in and kick_contest_distance_m.
        ball_age_s: the frame age of ball_xy (s), for kick_ball_age_compensation.
    """
    if kick_running:
        return KickDecision(KickCase.KICK, None)
    ball_xy = ball_now(ball_xy, ball_velocity, ball_age_s, config)
    aimed = aimed_direction(ball_xy, ball_velocity, target_xy, config)
    line = wall_line(ball_xy, aimed, config)
    direction, offset_m = line.direction_rad, line.offset_m
    # run_in_m: behind the zone, where a robot not aimed drives on to K (case 4) unless
    # kick_run_in_align has it Align there as in the zone
    run_in_m = run_in_behind_m(robot, ball_xy, direction, robots_xy, config, offset_m)
    in_zone = in_kick_zone(robot, ball_xy, direction, config, offset_m)
    if in_zone or run_in_m is not None:
        error = field.wrap_angle(direction - robot.heading_rad)
        if abs(error) <= aligned_tolerance_rad(ball_xy, robots_xy, config):
            extra_m = 0.0 if run_in_m is None else run_in_m + config.along_tolerance_m
            return KickDecision(KickCase.KICK, schemas.traverse(
                kick_length_m_for(robot, ball_xy, robots_xy, config, extra_m),
                config.kick_speed_mps, config.kick_accel_mps2, 'kick'))
        if in_zone or config.kick_run_in_align:
            return KickDecision(KickCase.ALIGN, schemas.align(
                error, nav.align_speed_radps, nav.align_accel_radps2, 'kick-align'))

    speed = math.hypot(*ball_velocity)
    if speed >= config.moving_ball_speed_mps:
        steps = 30
        for index in range(1, steps + 1):
            t_s = config.horizon_s * index / steps
            future = predict_ball(ball_xy, ball_velocity, t_s)
            future_direction, future_offset_m, _ = kick_line(future, ball_velocity, target_xy,
                                                             config)
            if in_kick_zone(robot, future, future_direction, config, future_offset_m):
                error = field.wrap_angle(future_direction - robot.heading_rad)
                if abs(error) <= config.kick_aligned_tolerance_rad:
                    return KickDecision(KickCase.WAIT, schemas.halt(nav.halt_decel_mps2, 'wait'))
                return KickDecision(KickCase.WAIT, schemas.align(
                    error, nav.align_speed_radps, nav.align_accel_radps2, 'wait-align'))

    t_s = 0.0
    goal = kick_point(ball_xy, direction, config, offset_m, line.standoff_m)
    if speed >= config.moving_ball_speed_mps:
        for _ in range(6):
            future = predict_ball(ball_xy, ball_velocity, t_s)
            future_line = kick_line(future, ball_velocity, target_xy, config)
            goal = kick_point(future, future_line.direction_rad, config, future_line.offset_m,
                              future_line.standoff_m)
            t_s = min(config.horizon_s,
                      math.hypot(goal[0] - robot.x_m, goal[1] - robot.y_m)
                      / config.approach_speed_mps)
        ball_then = predict_ball(ball_xy, ball_velocity, t_s)
    else:
        ball_then = ball_xy
    goal = _clamp_to_field(*goal, margin_m=field.ROBOT_WIDTH_M / 2.0)
    distance = math.hypot(goal[0] - robot.x_m, goal[1] - robot.y_m)
    # a kick point on a wall line lies in the grid's blocked wall cells: the nearest free cell
    # can be WALL_APPROACH_M from it, and the robot would halt there
    reach_m = (config.final_approach_m if line == (aimed, 0.0, config.kick_standoff_m)
               else max(config.final_approach_m, WALL_APPROACH_M))
    if distance <= reach_m and _segment_clear_of(
            ball_then, (robot.x_m, robot.y_m), goal, config.contact_m + 0.01):
        schema = navigation.go_direct(robot.x_m, robot.y_m, robot.heading_rad, goal[0], goal[1],
                                      nav, speed_mps=0.5, tag='kick-approach')
        return KickDecision(KickCase.NAVIGATE, schema, goal)
    return KickDecision(KickCase.NAVIGATE, None, goal)
