"""The goalkeeper's cognitive rule: guard the goal mouth from inside our defence area (no ROS).

Paper 2.5: the four-motor goalkeeper "offers greater linear acceleration (8.1 m/s^2) at the
expense of turning capabilities"; 3.2.1: the defence box is the goalkeeper's. Our rule:

- Guard: stand on the guard line x = -L/2 + guard_depth_m, facing along +-y (sideways, so that
  guarding is pure Traverse, forward or backward, and needs no turning), at the y where the ball
  would cross that line (from the last two ball reports when it comes toward the goal, else the
  ball's y), clamped to the goal mouth plus a margin.
- Off the line (e.g. after a clearance) or outside the defence area: go straight back to the
  guard point (Align, then Traverse).
- Clear: when the ball is within clear_distance_m of the keeper, in front of it (x larger) and
  inside or near the defence area, turn to it and Traverse through it at the keeper's own
  acceleration (GOALKEEPER_MAX_ACCEL_MPS2 by default), stopping at most clear_overrun_m beyond.

Options beyond that rule (issue 15; each off by default, so today's keeper is unchanged). Traced
own goals against the paper team (docs/results.md) came from the keeper away from its line: a
clear chased the ball 0.3-0.6 m out of the goal, and coming back it drove forward, turned round
and had to turn again to face +-y, 1-1.5 s in all; or it turned to clear a ball rolling at the
goal instead of standing in its way.
- keeper_clear_depth_m > 0: clear only a ball within that depth of our goal line, and end the
  clear's Traverse with the keeper's centre no further out.
- keeper_reverse_return: off the line, reach the guard point backing up when it lies behind the
  keeper (no half turn).
- keeper_block_speed_mps > 0: a ball coming at our goal faster than that is blocked from the
  guard line, not cleared.
Two more from the own goals against `chaser` (issue 15; tournament out/tour_s9, five own goals
in 40 matches, traced frame by frame: docs/results.md "Own goals against `chaser`, traced"):
- keeper_return_clearance_m > 0: a keeper off its line with the ball on its straight way back
  (the ball's centre within that of the path, ahead of the keeper) heads for the point that
  distance from the ball square to the path instead. Without it, a keeper that had cleared
  and stood on the field side of a slow ball drove back to its guard point, which lies behind
  the ball (the guard y is the ball's y), and pushed the ball into our goal (2 of the 5).
- keeper_spin_clearance_m > 0: a clear that needs an Align is not begun while the ball's centre
  is within that of the keeper's (the footprint's corners sweep SWEEP_RADIUS_M round it); the
  keeper guards from its line instead. Without it, a keeper on its line turned 140-170 degrees
  to clear a ball beside it and swept the ball over the goal line (2 of the 5).
One from the contacts ours drove into faster than 0.5 m/s (issue 15; docs/results.md, "The
keeper that stops short"): against the paper team 19 of 31 in 16 matches were the keeper's,
sliding along its line, going back to it or clearing, into robots at our goal.
- keeper_stop_short: each of its Traverses, either way along its heading, ends
  kicking.KICK_STOP_GAP_M before another robot in its path where it is now
  (kicking.room_ahead_m, the kick's own rule); a clear still runs clear_min_push_m past where
  its front meets the ball.
Frame: field frame, metres, radians.
"""
import dataclasses
import math
from dataclasses import dataclass

from roboroos_common import field, robot_hardware

from . import kicking, navigation, schemas
from .path_integration import Pose

GOAL_LINE_X_M = -field.HALF_LENGTH_M
# a clear may take the keeper up to a robot length beyond its defence area, no further
MAX_CLEAR_DEPTH_M = field.DEFENCE_AREA_DEPTH_M + field.ROBOT_LENGTH_M
# the footprint's corners turn on a circle of this radius round its centre
SWEEP_RADIUS_M = math.hypot(field.ROBOT_LENGTH_M / 2.0, field.ROBOT_WIDTH_M / 2.0)
# a detour round the ball wider than the defence area is deep is no longer a way back
MAX_RETURN_CLEARANCE_M = field.DEFENCE_AREA_DEPTH_M
# KeeperConfig's fields that robot_node has as parameters of the same names (parameters.py)
OPTIONS = ('keeper_clear_depth_m', 'keeper_reverse_return', 'keeper_block_speed_mps',
           'keeper_return_clearance_m', 'keeper_spin_clearance_m', 'keeper_stop_short')


@dataclass(frozen=True)
class KeeperConfig:
    guard_depth_m: float = 0.10
    mouth_margin_m: float = 0.04
    line_tolerance_m: float = 0.05
    position_tolerance_m: float = 0.01
    clear_distance_m: float = 0.25
    clear_overrun_m: float = 0.10
    clear_align_tolerance_rad: float = math.radians(20.0)
    accel_mps2: float = robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2
    speed_mps: float = 2.0
    align_speed_radps: float = 4.0
    align_accel_radps2: float = 15.0
    keeper_clear_depth_m: float = 0.0
    keeper_reverse_return: bool = False
    keeper_block_speed_mps: float = 0.0
    keeper_return_clearance_m: float = 0.0
    keeper_spin_clearance_m: float = 0.0
    keeper_stop_short: bool = False
    clear_min_push_m: float = kicking.KickConfig.kick_min_push_m   # with keeper_stop_short

    def validate(self) -> list[str]:
        """The options' bad values, each naming its field."""
        errors = []
        for name in ('keeper_clear_depth_m', 'keeper_block_speed_mps',
                     'keeper_return_clearance_m', 'keeper_spin_clearance_m'):
            value = getattr(self, name)
            if not math.isfinite(value) or value < 0.0:
                errors.append(f'{name}={value} must be finite and >= 0')
        if (not errors and self.keeper_clear_depth_m
                and not self.guard_depth_m <= self.keeper_clear_depth_m <= MAX_CLEAR_DEPTH_M):
            errors.append(f'keeper_clear_depth_m={self.keeper_clear_depth_m} must be 0 or in '
                          f'[guard_depth_m {self.guard_depth_m}, {MAX_CLEAR_DEPTH_M}] m')
        if not errors and self.keeper_return_clearance_m > MAX_RETURN_CLEARANCE_M:
            errors.append(f'keeper_return_clearance_m={self.keeper_return_clearance_m} must be '
                          f'at most {MAX_RETURN_CLEARANCE_M} m')
        spin_least = SWEEP_RADIUS_M + field.BALL_RADIUS_M
        if (not errors and self.keeper_spin_clearance_m
                and not spin_least <= self.keeper_spin_clearance_m <= self.clear_distance_m):
            errors.append(f'keeper_spin_clearance_m={self.keeper_spin_clearance_m} must be 0 or '
                          f'in [{spin_least:.3f} (the corners\' sweep plus a ball radius), '
                          f'clear_distance_m {self.clear_distance_m}] m')
        return errors


@dataclass(frozen=True)
class KeeperDecision:
    schema: schemas.Schema
    clearing: bool
    guard_xy_m: tuple[float, float]


def guard_point(ball_xy: tuple[float, float], ball_velocity: tuple[float, float],
                config: KeeperConfig) -> tuple[float, float]:
    """Where on the guard line the keeper should stand (m)."""
    guard_x = GOAL_LINE_X_M + config.guard_depth_m
    y = ball_xy[1]
    vx, vy = ball_velocity
    if vx < -0.05 and ball_xy[0] > guard_x:
        y = ball_xy[1] + vy * (guard_x - ball_xy[0]) / vx
    limit = field.GOAL_WIDTH_M / 2.0 + config.mouth_margin_m
    return guard_x, max(-limit, min(limit, y))


def decide(robot: Pose, ball_xy: tuple[float, float], ball_velocity: tuple[float, float],
           config: KeeperConfig, nav: navigation.NavConfig, robots_xy=()) -> KeeperDecision:
    """The goalkeeper's schema for this packet; robots_xy: the other robots (kicking.OtherRobot
    or its fields), for keeper_stop_short."""
    decision = _decide(robot, ball_xy, ball_velocity, config, nav)
    if not config.keeper_stop_short or decision.schema.kind != schemas.SchemaKind.TRAVERSE:
        return decision
    least_m = 0.0
    if decision.clearing:
        ball_distance_m = math.hypot(ball_xy[0] - robot.x_m, ball_xy[1] - robot.y_m)
        least_m = ball_distance_m - field.BALL_CONTACT_M + config.clear_min_push_m
    return dataclasses.replace(decision, schema=stopped_short(decision.schema, robot,
                                                              robots_xy, config, least_m))


def stopped_short(schema: schemas.Schema, robot: Pose, robots_xy, config: KeeperConfig,
                  least_m: float = 0.0) -> schemas.Schema:
    """A Traverse (length negative: backwards) cut to end before the first robot in its
    path, but never shorter than least_m; a Halt when it may not move at all."""
    backwards = schema.length < 0.0
    direction_rad = robot.heading_rad + (math.pi if backwards else 0.0)
    room_m = kicking.room_ahead_m(robot.x_m, robot.y_m, direction_rad, robots_xy)
    length_m = min(abs(schema.length), max(room_m, least_m))
    if length_m == abs(schema.length):
        return schema
    if length_m <= 0.0:
        return schemas.halt(config.accel_mps2, 'keeper-stop')
    return dataclasses.replace(schema, length=-length_m if backwards else length_m)


def _decide(robot: Pose, ball_xy: tuple[float, float], ball_velocity: tuple[float, float],
            config: KeeperConfig, nav: navigation.NavConfig) -> KeeperDecision:
    """The keeper's rule without keeper_stop_short (module docstring)."""
    guard = guard_point(ball_xy, ball_velocity, config)
    dx, dy = ball_xy[0] - robot.x_m, ball_xy[1] - robot.y_m
    ball_distance = math.hypot(dx, dy)
    near_area = field.in_defence_area(ball_xy[0] - 0.1, ball_xy[1])
    if (ball_distance <= config.clear_distance_m and dx > 0.0 and near_area
            and _may_clear(ball_xy, ball_velocity, config)):
        turn = field.wrap_angle(math.atan2(dy, dx) - robot.heading_rad)
        if abs(turn) > config.clear_align_tolerance_rad:
            if not (config.keeper_spin_clearance_m
                    and ball_distance < config.keeper_spin_clearance_m):
                return KeeperDecision(schemas.align(turn, config.align_speed_radps,
                                                    config.align_accel_radps2, 'clear-align'),
                                      True, guard)
        else:
            return KeeperDecision(schemas.traverse(_clear_length(robot, ball_distance, config),
                                                   config.speed_mps, config.accel_mps2,
                                                   'clear'), True, guard)

    keeper_nav = navigation.NavConfig(
        align_threshold_rad=nav.align_threshold_rad, traverse_speed_mps=config.speed_mps,
        traverse_accel_mps2=config.accel_mps2, halt_decel_mps2=config.accel_mps2,
        align_speed_radps=config.align_speed_radps, align_accel_radps2=config.align_accel_radps2)
    if abs(robot.x_m - guard[0]) > config.line_tolerance_m:
        way = return_waypoint(robot, guard, ball_xy, config)
        return KeeperDecision(_return(robot, way, keeper_nav, config), False, guard)
    # on the line: face +y or -y, whichever is nearer, and slide along it
    facing = math.pi / 2 if math.sin(robot.heading_rad) >= 0.0 else -math.pi / 2
    turn = field.wrap_angle(facing - robot.heading_rad)
    if abs(turn) > nav.align_threshold_rad:
        schema = schemas.align(turn, config.align_speed_radps, config.align_accel_radps2, 'face')
    elif abs(guard[1] - robot.y_m) <= config.position_tolerance_m:
        schema = schemas.halt(config.accel_mps2, 'guard')
    else:
        schema = schemas.traverse((guard[1] - robot.y_m) * math.copysign(1.0, facing),
                                  config.speed_mps, config.accel_mps2, 'guard')
    return KeeperDecision(schema, False, guard)


def _may_clear(ball_xy, ball_velocity, config: KeeperConfig) -> bool:
    """The options' limits on clearing: the ball near enough to our goal line, and not coming
    at the goal faster than keeper_block_speed_mps (blocked from the line instead)."""
    if config.keeper_clear_depth_m and ball_xy[0] > GOAL_LINE_X_M + config.keeper_clear_depth_m:
        return False
    return not (config.keeper_block_speed_mps
                and ball_velocity[0] < -config.keeper_block_speed_mps)


def return_waypoint(robot: Pose, guard: tuple[float, float], ball_xy: tuple[float, float],
                    config: KeeperConfig) -> tuple[float, float]:
    """Where the keeper heads on its way back to guard: the guard point, or with
    keeper_return_clearance_m = c, when the ball's centre is within c of the straight path and
    ahead of the keeper on it, the point c from the ball square to the path on the side the
    ball is not (a ball on the path itself: the side nearer the goal's centre line), so the
    keeper goes round the ball instead of driving it back into our goal (m)."""
    clearance = config.keeper_return_clearance_m
    path_x, path_y = guard[0] - robot.x_m, guard[1] - robot.y_m
    length = math.hypot(path_x, path_y)
    if not clearance or length < 1e-9:
        return guard
    ux, uy = path_x / length, path_y / length
    bx, by = ball_xy[0] - robot.x_m, ball_xy[1] - robot.y_m
    along, across = bx * ux + by * uy, ux * by - uy * bx    # across > 0: the ball on the left
    if not 0.0 < along < length or abs(across) >= clearance:
        return guard
    left = (ball_xy[0] - uy * clearance, ball_xy[1] + ux * clearance)
    right = (ball_xy[0] + uy * clearance, ball_xy[1] - ux * clearance)
    if across > 0.0:
        return right
    if across < 0.0:
        return left
    return min(left, right, key=lambda point: abs(point[1]))


def _clear_length(robot: Pose, ball_distance_m: float, config: KeeperConfig) -> float:
    """Traverse through the ball plus clear_overrun_m; with keeper_clear_depth_m, cut where the
    keeper's centre would pass that depth (m)."""
    length = ball_distance_m + config.clear_overrun_m
    outward = math.cos(robot.heading_rad)
    if config.keeper_clear_depth_m and outward > 1e-6:
        room = GOAL_LINE_X_M + config.keeper_clear_depth_m - robot.x_m
        length = min(length, max(room, 0.0) / outward)
    return length


def _return(robot: Pose, guard, nav: navigation.NavConfig,
            config: KeeperConfig) -> schemas.Schema:
    """Straight back to the guard point: facing it (Align, Traverse); with
    keeper_reverse_return, backing up when it lies behind (more than a right angle off the
    heading), so a keeper that cleared forward needs no half turn."""
    dx, dy = guard[0] - robot.x_m, guard[1] - robot.y_m
    behind = abs(field.wrap_angle(math.atan2(dy, dx) - robot.heading_rad)) > math.pi / 2.0
    if not (config.keeper_reverse_return and behind):
        return navigation.go_direct(robot.x_m, robot.y_m, robot.heading_rad, guard[0], guard[1],
                                    nav, tag='return')
    # the robot's back is its front turned by pi: drive to the point with it, length negative
    backwards = navigation.go_direct(robot.x_m, robot.y_m,
                                     field.wrap_angle(robot.heading_rad + math.pi),
                                     guard[0], guard[1], nav, tag='return')
    if backwards.kind == schemas.SchemaKind.TRAVERSE:
        return schemas.traverse(-backwards.length, backwards.max_speed, backwards.max_accel,
                                'return')
    return backwards
