"""The opponent team: strategies that pick a target per robot, and a wheel-PWM controller (no ROS).

Field frame (REP 103): metres, radians, origin at the field centre. The opponents ("theirs")
defend the goal at +x and attack ours at -x. They are the simulator's own players, so they see
ground-truth poses (roboroos_sim.referee.WorldState) rather than vision.

Strategies (chosen by name, every random source seeded):
- static: each robot drives to its given pose and holds it (stationary obstacles).
- wander: each robot drives at wander_speed_mps to random waypoints drawn from its own seeded
  generator, inside a wall margin and outside both defence areas (moving obstacles); the keeper
  wanders in front of its own goal.
- chaser: a simple team. The field robot nearest the ball (with hysteresis) is the attacker: it
  gets behind the ball on the line from our goal through the ball, turns to face our goal and
  pushes through the ball. The keeper tracks the ball's y on its goal line. One field robot
  defends on the line from their goal to the ball; the rest hold home positions that shift with
  the ball.

Low level (DiffDriveController): a go-to-pose law on the pose error. With bearing error alpha to
the target point and distance d,
    v = min(v_target, max(v_min, min(k_p d, sqrt(2 a d)))) max(0, cos alpha)^2,
    omega = k_theta alpha,
driving backwards when the target is behind (|alpha| > pi/2, with hysteresis), then turning in
place to the target heading. Wheel speeds v -+ omega b/2 (track b) are scaled to the robot's
speed limit, rate-limited to accel_mps2 with the measured time step, and converted to PWM by
feed-forward: the simulator's motor model read backwards (roboroos_sim.drive_model.SettledResponse).
With back-EMF a motor settles at a speed linear in PWM above a deadband d that balances the
constant drag, PWM 1.0 settling at the top speed, so the common PWM is d + (1 - d) v / v_top and
the differential PWM (turning) likewise with its own deadband and top turn rate (the keeper's
extra wheels scrub: it needs PWM 0.5 to turn at all).
"""
import itertools
import math
import operator
from dataclasses import dataclass

import numpy as np

from roboroos_common import field, robot_hardware
from roboroos_common.validation import field_errors
from roboroos_common.vocabulary import RobotPose, Side, Stage, Team
from roboroos_sim import drive_model
from roboroos_sim.referee import RefereeState, WorldState

STRATEGIES = ('static', 'wander', 'chaser')
STOP_STAGES = (Stage.HALT, Stage.PLACEMENT, Stage.HALF_TIME, Stage.FULL_TIME)


class UnknownStrategyError(ValueError):
    """A strategy name that is not one of STRATEGIES."""


@dataclass(frozen=True)
class Target:
    """Where one robot should go: a point (m), an optional final heading (rad), a speed (m/s)."""

    x_m: float
    y_m: float
    heading_rad: float | None
    speed_mps: float


@dataclass(frozen=True)
class WheelPwm:
    """PWM duty per wheel, -1..1."""

    left: float
    right: float


STOPPED = WheelPwm(0.0, 0.0)


@dataclass(frozen=True)
class ControllerConfig:
    """Gains and limits of the go-to-pose controller."""

    position_gain: float = 3.0            # (1/s) speed per metre of distance
    heading_gain: float = 6.0             # (1/s) turn rate per radian of error
    max_turn_rate_radps: float = 8.0
    min_turn_rate_radps: float = 1.0      # turning in place never slower than this
    position_tolerance_m: float = 0.02    # arrived: stop driving, align heading
    resume_tolerance_m: float = 0.05      # holding: drive again when pushed this far
    heading_tolerance_rad: float = 0.08
    accel_mps2: float = 3.0               # wheel speed rate limit, below the traction limit
    min_speed_mps: float = 0.1            # creep speed for the last centimetres
    allow_reverse: bool = True
    reverse_hysteresis_rad: float = 0.3

    def validate(self) -> list[str]:
        errors = field_errors(self, positive=(
            'position_gain', 'heading_gain', 'max_turn_rate_radps', 'position_tolerance_m',
            'heading_tolerance_rad', 'accel_mps2'))
        if not self.resume_tolerance_m >= self.position_tolerance_m:
            errors.append(f'resume_tolerance_m {self.resume_tolerance_m} must be >= '
                          f'position_tolerance_m {self.position_tolerance_m}')
        return errors


def settled_response(robot_id: int) -> drive_model.SettledResponse:
    """The motor model's settled response of one of their robots (0 is the goalkeeper)."""
    return (drive_model.GOALKEEPER_RESPONSE if robot_id == field.GOALKEEPER_ID
            else drive_model.FIELD_ROBOT_RESPONSE)


class DiffDriveController:
    """Pose error -> wheel PWM for one robot; keeps its last wheel speeds for the rate limit."""

    def __init__(self, config: ControllerConfig, model: drive_model.SettledResponse,
                 track_m: float = robot_hardware.WHEEL_TRACK_M):
        self.config = config
        self.model = model
        self.track_m = track_m
        self._wheels_mps = (0.0, 0.0)
        self._reverse = False
        self._holding = False
        self._held_xy_m = (math.nan, math.nan)

    def reset(self) -> None:
        """Forget the last command (after a stop the robot starts from rest)."""
        self._wheels_mps = (0.0, 0.0)
        self._holding = False

    def wheel_speeds(self, pose: RobotPose, target: Target) -> tuple[float, float]:
        """Desired (left, right) wheel speeds (m/s) before the rate limit."""
        cfg = self.config
        dx, dy = target.x_m - pose.x_m, target.y_m - pose.y_m
        distance = math.hypot(dx, dy)
        if math.hypot(target.x_m - self._held_xy_m[0],
                      target.y_m - self._held_xy_m[1]) > cfg.position_tolerance_m:
            self._holding = False   # a new target: hold only once it is reached
        tolerance = cfg.resume_tolerance_m if self._holding else cfg.position_tolerance_m
        v = omega = 0.0
        if distance > tolerance:
            self._holding = False
            alpha = field.wrap_angle(math.atan2(dy, dx) - pose.heading_rad)
            if cfg.allow_reverse:
                limit = math.pi / 2.0 + (-cfg.reverse_hysteresis_rad if self._reverse
                                         else cfg.reverse_hysteresis_rad)
                self._reverse = abs(alpha) > limit
            direction = -1.0 if self._reverse else 1.0
            if self._reverse:
                alpha = field.wrap_angle(alpha - math.pi)
            speed = min(target.speed_mps, max(cfg.min_speed_mps, min(
                cfg.position_gain * distance, math.sqrt(2.0 * cfg.accel_mps2 * distance))))
            v = direction * speed * max(0.0, math.cos(alpha)) ** 2
            omega = cfg.heading_gain * alpha
        else:
            self._holding = True
            self._held_xy_m = (target.x_m, target.y_m)
            if target.heading_rad is not None:
                error = field.wrap_angle(target.heading_rad - pose.heading_rad)
                if abs(error) > cfg.heading_tolerance_rad:
                    omega = math.copysign(max(cfg.min_turn_rate_radps,
                                              cfg.heading_gain * abs(error)), error)
        omega = max(-cfg.max_turn_rate_radps, min(cfg.max_turn_rate_radps, omega))
        left = v - omega * self.track_m / 2.0
        right = v + omega * self.track_m / 2.0
        limit_mps = max(abs(target.speed_mps), cfg.max_turn_rate_radps * self.track_m / 2.0)
        largest = max(abs(left), abs(right))
        if largest > limit_mps:
            left, right = left * limit_mps / largest, right * limit_mps / largest
        return left, right

    def step(self, pose: RobotPose, target: Target | None, dt_s: float) -> WheelPwm:
        """PWM for this control period; target None stops the robot (ramped)."""
        if target is None:
            wanted = (0.0, 0.0)
        else:
            wanted = self.wheel_speeds(pose, target)
        max_change = self.config.accel_mps2 * max(0.0, dt_s)
        (last_left, last_right), (want_left, want_right) = self._wheels_mps, wanted
        left = last_left + max(-max_change, min(max_change, want_left - last_left))
        right = last_right + max(-max_change, min(max_change, want_right - last_right))
        self._wheels_mps = (left, right)
        return WheelPwm(*self.model.pwm_for((left + right) / 2.0, (right - left) / self.track_m))


def avoid_point(pose: RobotPose, target: Target, point_xy: tuple[float, float],
                clearance_m: float) -> Target:
    """target, or a detour beside point_xy when the straight path passes closer than clearance_m.

    The detour is 1.2 clearance_m from the point, perpendicular to the path: on the side the
    path already passes, or, when it passes within clearance_m / 2 (nearly head-on), on the
    right of the direction of travel, so two robots meeting head-on both keep right and part.
    """
    sx, sy = pose.x_m, pose.y_m
    px, py = target.x_m - sx, target.y_m - sy
    length_sq = px * px + py * py
    if length_sq < 1e-12:
        return target
    t = ((point_xy[0] - sx) * px + (point_xy[1] - sy) * py) / length_sq
    if not 0.0 < t < 1.0:
        return target
    cx, cy = sx + t * px, sy + t * py                      # closest point of the path
    ox, oy = cx - point_xy[0], cy - point_xy[1]
    miss = math.hypot(ox, oy)
    if miss >= clearance_m:
        return target
    if miss < clearance_m / 2.0:                           # nearly head-on: keep right
        length = math.sqrt(length_sq)
        ox, oy, miss = py / length, -px / length, 1.0
    x, y = clamp_to_field(point_xy[0] + ox / miss * clearance_m * 1.2,
                          point_xy[1] + oy / miss * clearance_m * 1.2, field.ROBOT_WIDTH_M / 2.0)
    return Target(x, y, None, target.speed_mps)


def clamp_to_field(x_m: float, y_m: float, margin_m: float) -> tuple[float, float]:
    """The point moved inside the table by margin_m from every edge."""
    return (max(-field.HALF_LENGTH_M + margin_m, min(field.HALF_LENGTH_M - margin_m, x_m)),
            max(-field.HALF_WIDTH_M + margin_m, min(field.HALF_WIDTH_M - margin_m, y_m)))


# --- strategies -------------------------------------------------------------------------------

@dataclass(frozen=True)
class StrategyConfig:
    """Parameters of all strategies (only the chosen one's are used)."""

    seed: int = 0
    static_poses: tuple[float, ...] = (1.15, 0.0, math.pi / 2.0,
                                       0.6, 0.35, math.pi,
                                       0.6, -0.35, math.pi,
                                       0.2, 0.0, math.pi,
                                       -0.4, 0.4, math.pi)   # x, y, heading per robot 0-4
    static_speed_mps: float = 0.8
    wander_speed_mps: float = 0.5
    wall_margin_m: float = 0.15
    waypoint_tolerance_m: float = 0.08
    waypoint_timeout_s: float = 8.0
    approach_speed_mps: float = 1.0
    push_speed_mps: float = 1.2
    keeper_speed_mps: float = 1.5
    support_speed_mps: float = 0.8
    behind_gap_m: float = 0.04             # gap between robot front and ball before a push
    align_tolerance_rad: float = 0.35
    lateral_tolerance_m: float = 0.04
    switch_margin_m: float = 0.10          # a new attacker must be this much nearer the ball
    ball_lookahead_s: float = 0.2
    ball_clearance_m: float = 0.15         # non-attackers keep their paths this far from the ball
    defender_distance_m: float = 0.45      # from their goal centre toward the ball
    support_shift_ratio: float = 0.3       # home positions move this fraction of the ball's x
    support_homes: tuple[float, ...] = (-0.25, 0.45, -0.25, -0.45, 0.35, 0.0)  # x, y pairs

    def validate(self) -> list[str]:
        errors = []
        if len(self.static_poses) != 3 * field.TEAM_SIZE:
            errors.append(f'static_poses has {len(self.static_poses)} values, '
                          f'needs x, y, heading for {field.TEAM_SIZE} robots')
        else:
            for i in range(field.TEAM_SIZE):
                x, y, heading = self.static_poses[3 * i:3 * i + 3]
                if not (field.in_field(x, y, 0.05) and math.isfinite(heading)):
                    errors.append(f'static pose of robot {i} ({x}, {y}, {heading}) is not on '
                                  f'the field 5 cm inside the walls')
        if len(self.support_homes) % 2 or not self.support_homes:
            errors.append('support_homes needs x, y pairs')
        errors += field_errors(self, positive=(
            'static_speed_mps', 'wander_speed_mps', 'approach_speed_mps', 'push_speed_mps',
            'keeper_speed_mps', 'support_speed_mps', 'waypoint_tolerance_m',
            'waypoint_timeout_s'))
        if not 0.05 <= self.wall_margin_m < field.HALF_WIDTH_M / 2.0:
            errors.append(f'wall_margin_m {self.wall_margin_m} must be in [0.05, '
                          f'{field.HALF_WIDTH_M / 2.0:.2f}) m')
        return errors


class Strategy:
    """Picks a target (or None: stop) for each of their robots from the ground truth."""

    def decide(self, world: WorldState) -> dict[int, Target | None]:
        raise NotImplementedError

    def kickoff_takers(self, world: WorldState) -> set[int]:
        """Robots allowed to move while their side takes a kickoff (default: none)."""
        return set()


class StaticStrategy(Strategy):
    """Drive to fixed poses and hold them."""

    def __init__(self, config: StrategyConfig):
        poses = config.static_poses
        self._targets = {i: Target(poses[3 * i], poses[3 * i + 1], poses[3 * i + 2],
                                   config.static_speed_mps) for i in range(field.TEAM_SIZE)}

    def decide(self, world: WorldState) -> dict[int, Target | None]:
        return dict(self._targets)


class WanderStrategy(Strategy):
    """Seeded random waypoints at a constant speed; new waypoint when reached or timed out."""

    def __init__(self, config: StrategyConfig):
        self.config = config
        self._rngs = {i: np.random.default_rng([config.seed, i]) for i in range(field.TEAM_SIZE)}
        self._waypoints: dict[int, tuple[float, float, float]] = {}   # id -> (x, y, since_s)

    def _draw(self, robot_id: int) -> tuple[float, float]:
        rng, margin = self._rngs[robot_id], self.config.wall_margin_m
        if robot_id == field.GOALKEEPER_ID:
            depth = field.DEFENCE_AREA_DEPTH_M
            x = rng.uniform(field.HALF_LENGTH_M - depth, field.HALF_LENGTH_M - margin)
            y = rng.uniform(-field.DEFENCE_AREA_WIDTH_M / 2.0, field.DEFENCE_AREA_WIDTH_M / 2.0)
            return float(x), float(y)
        while True:
            x = float(rng.uniform(-field.HALF_LENGTH_M + margin, field.HALF_LENGTH_M - margin))
            y = float(rng.uniform(-field.HALF_WIDTH_M + margin, field.HALF_WIDTH_M - margin))
            if not (field.in_defence_area(x, y, ours=True)
                    or field.in_defence_area(x, y, ours=False)):
                return x, y

    def decide(self, world: WorldState) -> dict[int, Target | None]:
        targets = {}
        for robot_id in range(field.TEAM_SIZE):
            pose = world.robot(Team.THEIRS, robot_id)
            if pose is None:
                targets[robot_id] = None
                continue
            waypoint = self._waypoints.get(robot_id)
            if waypoint is not None:
                reached = math.hypot(waypoint[0] - pose.x_m, waypoint[1] - pose.y_m) \
                    < self.config.waypoint_tolerance_m
                expired = world.time_s - waypoint[2] > self.config.waypoint_timeout_s
            if waypoint is None or reached or expired:
                waypoint = (*self._draw(robot_id), world.time_s)
                self._waypoints[robot_id] = waypoint
            targets[robot_id] = Target(waypoint[0], waypoint[1], None,
                                       self.config.wander_speed_mps)
        return targets


class ChaserStrategy(Strategy):
    """Attacker pushes the ball toward our goal (-x), keeper tracks it, the rest hold."""

    def __init__(self, config: StrategyConfig):
        self.config = config
        self.attacker_id: int | None = None
        self.pushing = False
        self._push_direction: tuple[float, float] | None = None
        self.behind_distance_m = (field.ROBOT_LENGTH_M / 2.0 + field.BALL_RADIUS_M
                                  + config.behind_gap_m)

    def _predicted_ball(self, world: WorldState) -> tuple[float, float]:
        ball, lookahead = world.ball, self.config.ball_lookahead_s
        return clamp_to_field(ball.x_m + ball.vx_mps * lookahead,
                              ball.y_m + ball.vy_mps * lookahead, field.BALL_RADIUS_M)

    def _choose_attacker(self, world: WorldState, ball_xy) -> int | None:
        distances = {}
        for robot_id in range(field.TEAM_SIZE):
            pose = world.robot(Team.THEIRS, robot_id)
            if robot_id != field.GOALKEEPER_ID and pose is not None:
                distances[robot_id] = math.hypot(pose.x_m - ball_xy[0], pose.y_m - ball_xy[1])
        if not distances:
            return None
        nearest = min(distances, key=lambda i: (distances[i], i))
        current = self.attacker_id
        if current in distances and \
                distances[current] <= distances[nearest] + self.config.switch_margin_m:
            return current
        return nearest

    def attack_target(self, pose: RobotPose, ball_xy,
                      obstacles: tuple[tuple[float, float], ...] = ()) -> Target:
        """Get behind the ball on the line from our goal through it, then push through it.

        obstacles: the other robots' positions (m). When the spot behind the ball or the push
        line is blocked by one, the push turns by 30-degree steps (up to 90) to a free line;
        the direction is kept while pushing.
        """
        cfg = self.config
        bx, by = ball_xy
        behind = self.behind_distance_m
        if self.pushing and self._push_direction is not None:
            dx, dy = self._push_direction
        else:
            dx, dy = self._choose_push_direction(bx, by, obstacles)
        self._push_direction = (dx, dy)
        nx, ny = -dy, dx
        rx, ry = pose.x_m - bx, pose.y_m - by
        along, lateral = rx * dx + ry * dy, rx * nx + ry * ny       # along < 0: behind the ball
        push_heading = math.atan2(dy, dx)
        heading_error = abs(field.wrap_angle(push_heading - pose.heading_rad))
        slack = 2.0 if self.pushing else 1.0   # once pushing, keep at it through small errors
        self.pushing = (along < -0.5 * behind and along > -2.0 * behind
                        and abs(lateral) < slack * cfg.lateral_tolerance_m
                        and heading_error < slack * cfg.align_tolerance_rad)
        if self.pushing:
            x, y = clamp_to_field(bx + 0.3 * dx, by + 0.3 * dy, field.ROBOT_WIDTH_M / 2.0)
            return Target(x, y, None, cfg.push_speed_mps)
        if along > -0.5 * behind:
            # beside or in front of the ball: go round it on the side the robot is on
            side = 1.0 if lateral >= 0.0 else -1.0
            x, y = clamp_to_field(bx + side * nx * (behind + 0.05) - dx * behind,
                                  by + side * ny * (behind + 0.05) - dy * behind,
                                  field.ROBOT_WIDTH_M / 2.0)
            return Target(x, y, None, cfg.approach_speed_mps)
        x, y = clamp_to_field(bx - dx * behind, by - dy * behind, field.ROBOT_WIDTH_M / 2.0)
        return Target(x, y, push_heading, cfg.approach_speed_mps)

    def _choose_push_direction(self, bx: float, by: float,
                               obstacles: tuple[tuple[float, float], ...]) -> tuple[float, float]:
        aim_x, aim_y = -field.HALF_LENGTH_M, 0.0
        norm = math.hypot(aim_x - bx, aim_y - by) or 1.0
        direct = self._fit_push_direction(bx, by, (aim_x - bx) / norm, (aim_y - by) / norm)
        base = math.atan2(direct[1], direct[0])
        for offset_deg in (0, 30, -30, 60, -60, 90, -90):
            angle = base + math.radians(offset_deg)
            candidate = self._fit_push_direction(bx, by, math.cos(angle), math.sin(angle))
            if not self._blocked(bx, by, candidate, obstacles):
                return candidate
        return direct

    def _blocked(self, bx: float, by: float, direction: tuple[float, float],
                 obstacles: tuple[tuple[float, float], ...]) -> bool:
        """True when the spot behind the ball is off the table or taken by a robot, or the next
        0.3 m of push run into a wall (not the goal mouth) or a robot."""
        dx, dy = direction
        spot_x, spot_y = bx - dx * self.behind_distance_m, by - dy * self.behind_distance_m
        # the spot may be a little inside the wall margin (the target is clamped, the robot
        # then pushes within lateral_tolerance_m); the push must not run into a wall
        spot_margin_m = field.ROBOT_WIDTH_M / 2.0 - self.config.lateral_tolerance_m
        if not field.in_field(spot_x, spot_y, margin_m=spot_margin_m):
            return True
        if not field.in_field(bx + 0.3 * dx, by + 0.3 * dy, margin_m=field.BALL_RADIUS_M):
            if (abs(bx + 0.3 * dx) <= field.HALF_LENGTH_M
                    or not field.in_goal_mouth_y(by + 0.3 * dy)):
                return True
        for ox, oy in obstacles:
            if math.hypot(ox - spot_x, oy - spot_y) < field.ROBOT_LENGTH_M:
                return True
            along = (ox - bx) * dx + (oy - by) * dy
            lateral = abs(-(ox - bx) * dy + (oy - by) * dx)
            if 0.0 < along < 0.3 and lateral < field.ROBOT_LENGTH_M * 0.8:
                return True
        return False

    def _fit_push_direction(self, bx: float, by: float, dx: float,
                            dy: float) -> tuple[float, float]:
        """The push direction, turned along a wall when the robot cannot get behind the ball.

        Near a side wall the robot pushes along it toward our end; near an end wall it pushes
        along that wall toward the middle. In a corner nothing fits: the referee's drop ball
        (ball stuck) sorts that out.
        """
        behind, half_robot = self.behind_distance_m, field.ROBOT_WIDTH_M / 2.0 + 0.01
        if abs(by - dy * behind) > field.HALF_WIDTH_M - half_robot:      # behind point in the wall
            dx, dy = -1.0, 0.0
        if abs(bx - dx * behind) > field.HALF_LENGTH_M - half_robot:
            dx, dy = 0.0, (-1.0 if by > 0.0 else 1.0)
        return dx, dy

    def keeper_target(self, world: WorldState) -> Target:
        """On their goal line, at the ball's y limited to the goal mouth, facing along the line."""
        ball = world.ball
        lookahead = self.config.ball_lookahead_s
        y = ball.y_m + ball.vy_mps * lookahead
        limit = field.GOAL_WIDTH_M / 2.0 - field.ROBOT_WIDTH_M / 4.0
        x = field.HALF_LENGTH_M - field.ROBOT_LENGTH_M / 2.0 - 0.02
        return Target(x, max(-limit, min(limit, y)), math.pi / 2.0, self.config.keeper_speed_mps)

    def decide(self, world: WorldState) -> dict[int, Target | None]:
        cfg = self.config
        ball_xy = self._predicted_ball(world)
        self.attacker_id = self._choose_attacker(world, ball_xy)
        targets: dict[int, Target | None] = {field.GOALKEEPER_ID: self.keeper_target(world)}
        if self.attacker_id is not None:
            pose = world.robot(Team.THEIRS, self.attacker_id)
            obstacles = tuple((r.x_m, r.y_m) for r in world.robots
                              if (r.team, r.robot_id) != (Team.THEIRS, self.attacker_id))
            targets[self.attacker_id] = self.attack_target(pose, ball_xy, obstacles)
        others = [i for i in range(field.TEAM_SIZE)
                  if i not in targets and world.robot(Team.THEIRS, i) is not None]
        # defender: on the line from their goal centre to the ball, outside the defence area
        gx = field.HALF_LENGTH_M
        norm = math.hypot(ball_xy[0] - gx, ball_xy[1]) or 1.0
        reach = min(cfg.defender_distance_m, norm)
        spot = clamp_to_field(gx + (ball_xy[0] - gx) / norm * reach,
                              ball_xy[1] / norm * reach, cfg.wall_margin_m)
        spot = (min(spot[0], field.HALF_LENGTH_M - field.DEFENCE_AREA_DEPTH_M - 0.1), spot[1])
        if others:
            defender = min(others, key=lambda i: (math.hypot(
                world.robot(Team.THEIRS, i).x_m - spot[0],
                world.robot(Team.THEIRS, i).y_m - spot[1]), i))
            facing = math.atan2(ball_xy[1] - spot[1], ball_xy[0] - spot[0])
            targets[defender] = Target(spot[0], spot[1], facing, cfg.support_speed_mps)
            others.remove(defender)
        homes = [clamp_to_field(cfg.support_homes[k] + cfg.support_shift_ratio * ball_xy[0],
                                cfg.support_homes[k + 1], cfg.wall_margin_m)
                 for k in range(0, len(cfg.support_homes), 2)]
        for robot_id, (x, y) in self._assign_homes(world, sorted(others), homes).items():
            targets[robot_id] = Target(x, y, math.pi, cfg.support_speed_mps)
        for robot_id, target in targets.items():
            if robot_id != self.attacker_id and target is not None:
                targets[robot_id] = avoid_point(world.robot(Team.THEIRS, robot_id), target,
                                                ball_xy, cfg.ball_clearance_m)
        return targets

    @staticmethod
    def _assign_homes(world: WorldState, robot_ids: list[int],
                      homes: list[tuple[float, float]]) -> dict[int, tuple[float, float]]:
        # the assignment with the least total travel (at most 3 robots: 3! orders)
        best, best_cost = {}, math.inf
        count = min(len(robot_ids), len(homes))
        for order in itertools.permutations(range(len(homes)), count):
            cost = 0.0
            for robot_id, home in zip(robot_ids, order, strict=False):
                pose = world.robot(Team.THEIRS, robot_id)
                cost += math.hypot(pose.x_m - homes[home][0], pose.y_m - homes[home][1])
            if cost < best_cost - 1e-9:
                best_cost = cost
                best = {robot_id: homes[home]
                        for robot_id, home in zip(robot_ids, order, strict=False)}
        return best

    def kickoff_takers(self, world: WorldState) -> set[int]:
        ball_xy = (world.ball.x_m, world.ball.y_m)
        attacker = self._choose_attacker(world, ball_xy)
        return set() if attacker is None else {attacker}


def make_strategy(name: str, config: StrategyConfig) -> Strategy:
    """The strategy called name.

    Raises:
        UnknownStrategyError: name is not one of STRATEGIES.
    """
    kinds = {'static': StaticStrategy, 'wander': WanderStrategy, 'chaser': ChaserStrategy}
    if name not in kinds:
        raise UnknownStrategyError(f'strategy {name!r} is not one of {", ".join(STRATEGIES)}')
    return kinds[name](config)


_distance_of = operator.itemgetter(0)


def avoid_robots(world: WorldState, pose: RobotPose, target: Target,
                 clearance_m: float) -> Target:
    """target, or a detour round the first other robot that lies on the straight path to it."""
    x_m, y_m, hypot = pose.x_m, pose.y_m, math.hypot
    path_m = hypot(target.x_m - x_m, target.y_m - y_m)
    own = (pose.team, pose.robot_id)
    blockers = sorted(
        [(hypot(other.x_m - x_m, other.y_m - y_m), other)
         for other in world.robots if (other.team, other.robot_id) != own],
        key=_distance_of)
    for distance, other in blockers:
        if distance > path_m + clearance_m:
            break
        detour = avoid_point(pose, target, (other.x_m, other.y_m), clearance_m)
        if detour is not target:
            return detour
    return target


class OpponentTeam:
    """Strategy + five controllers + the referee's rules: world in, PWM per robot out.

    Every target is checked against the other robots (both teams): a path that would run into
    one gets a detour beside it (robot_clearance_m between centres).
    """

    def __init__(self, strategy: Strategy, controller_config: ControllerConfig,
                 robot_clearance_m: float = 0.2):
        self.robot_clearance_m = robot_clearance_m
        self.strategy = strategy
        self.controllers = {
            i: DiffDriveController(controller_config, settled_response(i))
            for i in range(field.TEAM_SIZE)}
        self.last_targets: dict[int, Target | None] = {}

    def step(self, world: WorldState, referee: RefereeState | None,
             dt_s: float) -> dict[int, WheelPwm]:
        """PWM for each of their robots; referee None means play freely (no referee running)."""
        stage = referee.stage if referee is not None else Stage.PLAY
        if stage in STOP_STAGES:
            for controller in self.controllers.values():
                controller.reset()
            self.last_targets = {}
            return {i: STOPPED for i in self.controllers}
        targets = self.strategy.decide(world)
        if stage == Stage.KICKOFF:
            movers = (self.strategy.kickoff_takers(world)
                      if referee.kickoff_side == Side.THEIRS else set())
            targets = {i: (target if i in movers else None) for i, target in targets.items()}
        self.last_targets = targets
        commands = {}
        for robot_id, controller in self.controllers.items():
            pose = world.robot(Team.THEIRS, robot_id)
            target = targets.get(robot_id)
            if pose is not None and target is not None:
                target = avoid_robots(world, pose, target, self.robot_clearance_m)
            if pose is None:
                controller.reset()
                commands[robot_id] = STOPPED
            else:
                commands[robot_id] = controller.step(pose, target, dt_s)
        return commands
