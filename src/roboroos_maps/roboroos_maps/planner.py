"""MAPS team planner: one command per robot of ours for each vision frame (paper section 2.3).

"MAPS evaluates the potential field to determine where the players should move to, who should
kick the ball, and where the ball should be kicked. The result is a parameterised command list for
the team. There are four commands [...] HALT, KICK, GOTO and KICKOFF. [...] At any one time there
is only one kicking player."

Field frame (REP 103), metres and radians; GOTO targets are 30x15 grid cells (col, row) of
roboroos_common.field; KICK targets are field points (m); KICKOFF carries the kick angle (rad).

Decisions, in order, for one frame (all deterministic, no randomness):
1. Referee: PRE_GAME, HALT, PLACEMENT, HALF_TIME, FULL_TIME -> HALT for everyone.
2. Robots without a pose fresher than stale_timeout_s -> HALT. No fresh ball -> field robots HALT,
   the keeper goes to the centre of our goal mouth.
3. Kicker (exactly one, or none): at a restart of ours, or in play, the field robot with the
   smallest estimated time to the ball's kick zone (the point kick_approach_m behind the ball on
   the kick line): travel at speed_mps plus turning at turn_rate_radps, plus a detour when it is
   not behind the ball. Ties go to the lowest id; the previous kicker keeps the role unless
   another is faster by kicker_hysteresis_s. In play, with the ball in our defence area, the
   keeper is the kicker (field robots may not enter it).
4. Kick target: the point of the opponent goal mouth with the widest clearance from opponents to
   the ball's path; if that clearance is under shot_clearance_m or the goal is further than
   shot_range_m, a pass to the forward-most teammate whose ball line is clear by
   pass_clearance_m, if any.
5. Every other field robot, in id order, descends the potential field (potential_field.py) plus
   its own travel cost, over cells inside the field, outside our defence area (grown by
   defence_margin_m), not occupied by another robot and not claimed by a teammate earlier in the
   order (a claimed target repels the next robot: cooperation emerges, no messages). At kick-offs
   the cells are further restricted to our half, outside the centre circle.
6. The keeper (our robot 0) gets GOTO to the cell holding the point keeper_standoff_m from our goal
   centre toward the ball, y clamped to the goal mouth; the robot's goalkeeper role refines it.
"""
import math
from dataclasses import dataclass, fields

import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Side, Stage, Team
from roboroos_maps import potential_field
from roboroos_maps.potential_field import FieldConfig
from roboroos_maps.world import TrackedRobot, WorldState

# A ball whose path keeps this far from a robot's centre rolls past it, whichever way it faces.
PASSES_ROBOT_M = field.BALL_CONTACT_M + 0.01
# the keeper's clear (roboroos_robot/goalkeeper.py) reaches a ball about this far beyond our area
MAX_KEEPER_KICK_MARGIN_M = 0.10
HALTING_STAGES = frozenset({Stage.PRE_GAME, Stage.HALT, Stage.PLACEMENT, Stage.HALF_TIME,
                            Stage.FULL_TIME})


@dataclass(frozen=True)
class RefereeView:
    """What the planner needs of the referee."""

    stage: Stage
    kickoff_side: Side = Side.NONE


@dataclass(frozen=True)
class Command:
    """One command: GOTO (x, y) = (col, row); KICK (x, y) in m; KICKOFF x = angle (rad)."""

    robot_id: int
    kind: CommandKind
    x: float = 0.0
    y: float = 0.0


@dataclass(frozen=True)
class Plan:
    """The commands for robots 0..4, the kicker (None if nobody kicks) and the kick target (m)."""

    commands: tuple[Command, ...]
    kicker_id: int | None
    kick_target_xy: tuple[float, float] | None
    reason: str


@dataclass(frozen=True)
class PlannerConfig:
    """Planner settings; units in the names."""

    speed_mps: float = 1.0
    turn_rate_radps: float = 4.0
    kick_approach_m: float = 0.10
    kick_zone_radius_m: float = 0.05
    kicker_hysteresis_s: float = 0.15
    ball_lookahead_s: float = 0.2
    stale_timeout_s: float = 0.5
    travel_gain: float = 0.6
    target_hysteresis_gain: float = 0.02
    defence_margin_m: float = 0.03
    centre_circle_radius_m: float = 0.25
    kickoff_angle_rad: float = 0.0
    keeper_standoff_m: float = 0.10
    shot_margin_m: float = 0.04
    shot_clearance_m: float = 0.08
    pass_clearance_m: float = 0.15
    shot_range_m: float = 1.2
    shot_hysteresis_m: float = 0.0
    kick_turn_max_rad: float = 0.0
    kick_turn_step_rad: float = math.radians(15.0)
    kick_run_up_m: float = 0.17
    dribble_length_m: float = 0.40
    poke_depth_m: float = 0.0
    wall_push_angle_rad: float = 0.0
    wall_push_depth_m: float = 0.15
    wall_push_room_m: float = 0.10
    wall_bank_y_m: float = 0.0
    wall_push_corner: bool = False
    wall_push_corner_margin_m: float = 0.0
    corner_y_m: float = 0.0
    screen_depth_m: float = 0.0
    screen_beside: bool = False
    screen_release_m: float = 0.0
    keeper_kick_margin_m: float = 0.0
    shot_ball_speed_mps: float = 0.0
    shot_keeper_speed_mps: float = 1.5
    shot_keeper_block_m: float = 0.1
    rebound_depth_m: float = 0.0
    rebound_y_m: float = 0.2

    def validate(self) -> list[str]:
        errors = []
        for f in fields(self):
            value = getattr(self, f.name)
            if not math.isfinite(value):
                errors.append(f'{f.name}={value} is not finite')
        if errors:
            return errors
        positive = ('speed_mps', 'turn_rate_radps', 'kick_approach_m', 'stale_timeout_s',
                    'keeper_standoff_m', 'kick_turn_step_rad', 'dribble_length_m',
                    'wall_push_depth_m', 'wall_push_room_m', 'shot_keeper_speed_mps')
        errors += [f'{name}={getattr(self, name)} must be > 0' for name in positive
                   if getattr(self, name) <= 0.0]
        non_negative = ('kick_zone_radius_m', 'kicker_hysteresis_s', 'ball_lookahead_s',
                        'travel_gain', 'target_hysteresis_gain', 'defence_margin_m',
                        'centre_circle_radius_m', 'shot_clearance_m', 'pass_clearance_m',
                        'shot_range_m', 'kick_turn_max_rad', 'kick_run_up_m',
                        'shot_hysteresis_m', 'poke_depth_m', 'wall_push_angle_rad',
                        'wall_bank_y_m', 'wall_push_corner_margin_m', 'corner_y_m',
                        'screen_depth_m', 'keeper_kick_margin_m', 'shot_ball_speed_mps',
                        'shot_keeper_block_m', 'rebound_depth_m', 'rebound_y_m',
                        'screen_release_m')
        errors += [f'{name}={getattr(self, name)} must be >= 0' for name in non_negative
                   if getattr(self, name) < 0.0]
        if self.kick_turn_max_rad > math.pi:
            errors.append(f'kick_turn_max_rad={self.kick_turn_max_rad} must be <= pi')
        if self.wall_push_angle_rad > math.pi / 2.0:
            errors.append(f'wall_push_angle_rad={self.wall_push_angle_rad} must be <= pi/2')
        if self.corner_y_m and not (field.GOAL_WIDTH_M / 2.0 <= self.corner_y_m
                                    <= field.HALF_WIDTH_M - field.ROBOT_WIDTH_M):
            errors.append(f'corner_y_m={self.corner_y_m} must be 0 or in '
                          f'[{field.GOAL_WIDTH_M / 2.0}, '
                          f'{field.HALF_WIDTH_M - field.ROBOT_WIDTH_M:.4f}] m')
        if self.keeper_kick_margin_m > MAX_KEEPER_KICK_MARGIN_M:
            errors.append(f'keeper_kick_margin_m={self.keeper_kick_margin_m} must be <= '
                          f'{MAX_KEEPER_KICK_MARGIN_M} m (the keeper clears within 0.25 m)')
        if self.screen_depth_m > field.DEFENCE_AREA_DEPTH_M:
            errors.append(f'screen_depth_m={self.screen_depth_m} must be <= '
                          f'{field.DEFENCE_AREA_DEPTH_M} m (their defence area)')
        if self.rebound_depth_m > field.HALF_LENGTH_M:
            errors.append(f'rebound_depth_m={self.rebound_depth_m} must be <= '
                          f'{field.HALF_LENGTH_M} m (their half)')
        if self.rebound_y_m > field.HALF_WIDTH_M - field.ROBOT_WIDTH_M:
            errors.append(f'rebound_y_m={self.rebound_y_m} must be <= '
                          f'{field.HALF_WIDTH_M - field.ROBOT_WIDTH_M:.4f} m '
                          f'(a robot inside the side wall)')
        if not 0.0 <= self.shot_margin_m < field.GOAL_WIDTH_M / 2.0:
            errors.append(f'shot_margin_m={self.shot_margin_m} must be in '
                          f'[0, {field.GOAL_WIDTH_M / 2.0}) m')
        return errors


def time_to_kick_zone(robot: TrackedRobot, ball_xy, kick_direction_rad: float,
                      config: PlannerConfig) -> float:
    """Estimated time (s) for a robot to be behind the ball, aligned with the kick direction.

    The kick zone is the point kick_approach_m behind the ball on the kick line. Time = path
    length / speed_mps + (turn to the path + turn from the path to the kick line) /
    turn_rate_radps; a robot that is not behind the ball adds 2 * kick_approach_m of detour.
    """
    ux, uy = math.cos(kick_direction_rad), math.sin(kick_direction_rad)
    zone_x = ball_xy[0] - config.kick_approach_m * ux
    zone_y = ball_xy[1] - config.kick_approach_m * uy
    dx, dy = zone_x - robot.x_m, zone_y - robot.y_m
    distance = math.hypot(dx, dy)
    if distance <= config.kick_zone_radius_m:
        turn = abs(field.wrap_angle(kick_direction_rad - robot.heading_rad))
        return turn / config.turn_rate_radps
    path_rad = math.atan2(dy, dx)
    turning = (abs(field.wrap_angle(path_rad - robot.heading_rad))
               + abs(field.wrap_angle(kick_direction_rad - path_rad)))
    behind = (robot.x_m - ball_xy[0]) * ux + (robot.y_m - ball_xy[1]) * uy
    detour = 2.0 * config.kick_approach_m if behind > -0.5 * config.kick_approach_m else 0.0
    return (distance + detour) / config.speed_mps + turning / config.turn_rate_radps


def keeper_point(ball_xy, config: PlannerConfig) -> tuple[float, float]:
    """Point keeper_standoff_m from our goal centre toward the ball, y within the goal mouth (m)."""
    goal_x, goal_y = potential_field.OUR_GOAL_XY
    dx, dy = ball_xy[0] - goal_x, ball_xy[1] - goal_y
    distance = math.hypot(dx, dy)
    if distance < 1e-9:
        dx, dy, distance = 1.0, 0.0, 1.0
    standoff = min(config.keeper_standoff_m, distance)
    x = goal_x + standoff * dx / distance
    y = goal_y + standoff * dy / distance
    half_mouth = field.GOAL_WIDTH_M / 2.0
    x = max(x, -field.HALF_LENGTH_M + 1e-6)
    return x, min(max(y, -half_mouth), half_mouth)


def _nearest_other(ours: dict[int, TrackedRobot], ids: list[int], kicker_id,
                   point) -> int | None:
    """Of ids other than the kicker, the robot nearest point (m), ties to the lower id (the
    distance rounded to a micrometre, so noise cannot reorder equals); None if none is left."""
    free = [i for i in ids if i != kicker_id]
    if not free:
        return None
    return min(free, key=lambda i: (round(math.hypot(ours[i].x_m - point[0],
                                                     ours[i].y_m - point[1]), 6), i))


class Planner:
    """Builds the field and the command list each frame; remembers the last kicker and targets."""

    def __init__(self, config: PlannerConfig | None = None,
                 field_config: FieldConfig | None = None):
        self.config = config or PlannerConfig()
        self.field_config = field_config or FieldConfig()
        self._centres = potential_field.grid_centres()          # (rows, cols, 2)
        self._static_terms: potential_field.StaticTerms | None = None   # kept between frames
        self._defence = self._defence_mask(self.config.defence_margin_m)
        self._previous_kicker: int | None = None
        self._previous_shot: int | None = None      # index of the last frame's shot point
        self._previous_targets: dict[int, tuple[int, int]] = {}

    def reconfigure(self, config: PlannerConfig, field_config: FieldConfig) -> None:
        """Take new settings (already validated)."""
        self.config = config
        self.field_config = field_config
        self._defence = self._defence_mask(config.defence_margin_m)

    def _defence_mask(self, margin_m: float) -> np.ndarray:
        """Cells whose centre is in our defence area grown by margin_m, shape (rows, cols)."""
        x = self._centres[..., 0]
        y = self._centres[..., 1]
        return ((x + field.HALF_LENGTH_M <= field.DEFENCE_AREA_DEPTH_M + margin_m)
                & (np.abs(y) <= field.DEFENCE_AREA_WIDTH_M / 2.0 + margin_m))

    # ---------------------------------------------------------------- the frame

    def plan(self, world: WorldState | None, referee: RefereeView | None) -> Plan:
        """The command list for one frame; referee None means no referee (play)."""
        stage = Stage(referee.stage) if referee is not None else Stage.PLAY
        side = Side(referee.kickoff_side) if referee is not None else Side.NONE
        if world is None:
            return self._all_halt('no vision frame yet')
        if stage in HALTING_STAGES:
            return self._all_halt(f'referee stage {stage.name}')
        ours = {r.robot_id: r for r in world.ours if self._fresh(r)}
        opponents = np.array([(r.x_m, r.y_m) for r in world.theirs if self._fresh(r)],
                             dtype=float).reshape(-1, 2)
        ball = world.ball if world.ball is not None and \
            world.ball.age_s <= self.config.stale_timeout_s else None
        commands: dict[int, Command] = {}
        occupied = self._occupied_cells(world)
        if ball is None:
            if field.GOALKEEPER_ID in ours:
                cell = self._keeper_cell((0.0, 0.0), occupied)
                commands[field.GOALKEEPER_ID] = Command(field.GOALKEEPER_ID, CommandKind.GOTO,
                                                        *cell)
            self._previous_kicker = None
            self._previous_shot = None
            return self._finish(commands, None, None, 'no fresh ball: field robots halt')
        ball_xy = (ball.x_m, ball.y_m)
        kickoff = stage == Stage.KICKOFF
        field_ids = [i for i in sorted(ours) if i != field.GOALKEEPER_ID]

        kicker_id = None
        kick_target = None
        screen_xy = None
        rebound_xy = None
        if kickoff and side == Side.OURS:
            kicker_id = self._choose_kicker(ours, field_ids, ball_xy, self.config.kickoff_angle_rad)
            if kicker_id is not None:
                commands[kicker_id] = Command(kicker_id, CommandKind.KICKOFF,
                                              self.config.kickoff_angle_rad, 0.0)
        elif not kickoff:
            predicted = self._predicted_ball(ball)
            screen_xy = self._screen_point(predicted)
            rebound_xy = self._rebound_point(predicted)
            shot = self._shot_target(predicted, self._shot_blockers(opponents, ours, screen_xy),
                                     self._their_keeper(opponents, ours))
            wall_push = self._wall_push_target(predicted) or self._poke_target(predicted)
            aim = shot[0] if wall_push is None else wall_push
            if self._keepers_ball(predicted) and field.GOALKEEPER_ID in ours:
                kicker_id = field.GOALKEEPER_ID
            else:
                direction = math.atan2(aim[1] - predicted[1], aim[0] - predicted[0])
                kicker_id = self._choose_kicker(ours, field_ids, predicted, direction)
            if kicker_id is not None:
                kick_target = (self._kick_target(predicted, shot, ours, kicker_id, opponents)
                               if wall_push is None or kicker_id == field.GOALKEEPER_ID
                               else wall_push)
                commands[kicker_id] = Command(kicker_id, CommandKind.KICK, *kick_target)
        self._previous_kicker = kicker_id

        claimed: set[tuple[int, int]] = set()
        if field.GOALKEEPER_ID in ours and kicker_id != field.GOALKEEPER_ID:
            cell = self._keeper_cell(ball_xy, occupied)
            claimed.add(cell)
            commands[field.GOALKEEPER_ID] = Command(field.GOALKEEPER_ID, CommandKind.GOTO, *cell)
        claimed_xy = [ball_xy] if kicker_id is not None else []

        def station(placed) -> None:
            """A (robot, cell) of the screen or the rebound: sent there, its cell claimed."""
            if placed is not None:
                robot_id, cell = placed
                claimed.add(cell)
                claimed_xy.append(field.cell_centre(field.Cell(*cell)))
                commands[robot_id] = Command(robot_id, CommandKind.GOTO, *cell)

        if not kickoff and screen_xy is not None:
            station(self._screen_cell(ours, field_ids, kicker_id, screen_xy, ball_xy[1],
                                      occupied))
        if rebound_xy is not None:
            station(self._rebound_cell(ours, [i for i in field_ids if i not in commands],
                                       kicker_id, rebound_xy, occupied))
        allowed_zone = self._zone_mask(kickoff)
        frame_field = potential_field.FrameField(self._centres, ball_xy, opponents,
                                                 self.field_config, self._static_terms)
        self._static_terms = frame_field.static
        for robot_id in field_ids:
            if robot_id == kicker_id or robot_id in commands:
                continue
            others = [(r.x_m, r.y_m) for i, r in ours.items()
                      if i not in (robot_id, field.GOALKEEPER_ID, kicker_id)
                      and i not in commands]
            cell = self._best_cell(ours[robot_id], frame_field, claimed_xy + others,
                                   occupied, claimed, allowed_zone)
            if cell is None:
                commands[robot_id] = Command(robot_id, CommandKind.HALT)
                continue
            claimed.add(cell)
            claimed_xy.append(field.cell_centre(field.Cell(*cell)))
            commands[robot_id] = Command(robot_id, CommandKind.GOTO, *cell)
        reason = 'kickoff ' + side.name.lower() if kickoff else 'play'
        return self._finish(commands, kicker_id, kick_target, reason)

    # ---------------------------------------------------------------- the field for display

    def team_field(self, world: WorldState, points: np.ndarray) -> np.ndarray | None:
        """The team potential U at points (..., 2) with spacing from all our fresh field robots.

        Returns None when there is no fresh ball (the field is then undefined).
        """
        ball = world.ball
        if ball is None or ball.age_s > self.config.stale_timeout_s:
            return None
        opponents = [(r.x_m, r.y_m) for r in world.theirs if self._fresh(r)]
        mates = [(r.x_m, r.y_m) for r in world.ours
                 if self._fresh(r) and r.robot_id != field.GOALKEEPER_ID]
        return potential_field.evaluate(points, (ball.x_m, ball.y_m), opponents, mates,
                                        self.field_config)

    # ---------------------------------------------------------------- pieces

    def _fresh(self, robot: TrackedRobot | None) -> bool:
        return robot is not None and robot.age_s <= self.config.stale_timeout_s

    def _all_halt(self, reason: str) -> Plan:
        self._previous_kicker = None
        self._previous_shot = None
        return self._finish({}, None, None, reason)

    def _finish(self, commands: dict[int, Command], kicker_id, kick_target, reason) -> Plan:
        ordered = tuple(commands.get(i, Command(i, CommandKind.HALT))
                        for i in range(field.TEAM_SIZE))
        self._previous_targets = {c.robot_id: (int(c.x), int(c.y)) for c in ordered
                                  if c.kind == CommandKind.GOTO}
        return Plan(ordered, kicker_id, kick_target, reason)

    def _occupied_cells(self, world: WorldState) -> dict[tuple[int, int], set]:
        """Cell -> the robots (team, id) whose centre is in it (fresh robots only)."""
        occupied: dict[tuple[int, int], set] = {}
        for robot in world.ours + world.theirs:
            if not self._fresh(robot) or not field.in_field(robot.x_m, robot.y_m):
                continue
            cell = field.world_to_cell(robot.x_m, robot.y_m)
            occupied.setdefault((cell.col, cell.row), set()).add((robot.team, robot.robot_id))
        return occupied

    def _keepers_ball(self, ball_xy) -> bool:
        """The ball in our defence area, or with keeper_kick_margin_m > 0 (ours, beyond the
        paper) within that of it: the keeper's to clear, so no field robot is sent at it (in
        traced own goals against the paper team a kicker ran into the keeper's clear, docs/
        results.md)."""
        return field.in_defence_area(*ball_xy, ours=True,
                                     margin_m=self.config.keeper_kick_margin_m)

    def _predicted_ball(self, ball) -> tuple[float, float]:
        """Ball position ball_lookahead_s ahead at its reported velocity, kept on the table (m)."""
        half_length = field.HALF_LENGTH_M - field.BALL_RADIUS_M
        half_width = field.HALF_WIDTH_M - field.BALL_RADIUS_M
        x = ball.x_m + ball.vx_mps * self.config.ball_lookahead_s
        y = ball.y_m + ball.vy_mps * self.config.ball_lookahead_s
        return min(max(x, -half_length), half_length), min(max(y, -half_width), half_width)

    def _choose_kicker(self, ours: dict[int, TrackedRobot], candidates: list[int], ball_xy,
                       direction_rad: float) -> int | None:
        """The candidate with the least time to the kick zone; ties -> lowest id; hysteresis."""
        if not candidates:
            return None
        times = {i: time_to_kick_zone(ours[i], ball_xy, direction_rad, self.config)
                 for i in candidates}
        best = min(candidates, key=lambda i: (round(times[i], 6), i))
        previous = self._previous_kicker
        if (previous is not None and previous != best and previous in times
                and times[previous] <= times[best] + self.config.kicker_hysteresis_s):
            return previous
        return best

    def _their_keeper(self, opponents: np.ndarray, ours: dict[int, TrackedRobot]):
        """(their keeper's position, every other robot's position) (m) for the keeper-late
        shot (shot_ball_speed_mps > 0): their keeper is the opponent in their defence area
        nearest their goal centre; None when off or nobody is there."""
        if self.config.shot_ball_speed_mps <= 0.0 or not len(opponents):
            return None
        goal = np.array(potential_field.OPPONENT_GOAL_XY)
        inside = [i for i, (x, y) in enumerate(opponents)
                  if field.in_defence_area(float(x), float(y), ours=False)]
        if not inside:
            return None
        keeper = min(inside, key=lambda i: (round(float(np.linalg.norm(opponents[i] - goal)), 6),
                                            i))
        others = [opponents[i] for i in range(len(opponents)) if i != keeper]
        others += [(r.x_m, r.y_m) for _, r in sorted(ours.items())]
        return opponents[keeper], np.array(others, dtype=float).reshape(-1, 2)

    def _keeper_lateness(self, ball_xy, targets: np.ndarray, keeper) -> np.ndarray:
        """For each goal-mouth target, how much later (s) than the ball their keeper can be
        where the ball crosses its line: the ball at shot_ball_speed_mps, the keeper along its
        line at shot_keeper_speed_mps until a robot's reach (half its length and a ball radius)
        covers the crossing; -inf for a ball already at its line. A keeper with another robot's
        centre beside its way to the crossing, within shot_keeper_block_m of its line, is held
        (+inf): chaser's keeper steers round robots on its path (roboroos_sim/opponents.py
        avoid_robots, avoid_point: one within half its 0.2 m clearance is met head-on, and the
        keeper keeps right, 0.24 m into the field or into it along the goal line) and, free,
        stands on the ball's y leading it by 0.2 s at up to 1.5 m/s, so it reaches every
        0.85 m/s shot (docs/maps_rf.md, "Keeper-late shot"); only a held one is late."""
        config = self.config
        (keeper_x, keeper_y), others = keeper
        bx, by = ball_xy
        reach = field.ROBOT_LENGTH_M / 2.0 + field.BALL_RADIUS_M
        lateness = np.full(len(targets), -np.inf)
        if bx >= keeper_x - field.ROBOT_WIDTH_M / 2.0 - field.BALL_RADIUS_M:
            return lateness
        for k, (gx, gy) in enumerate(targets):
            share = (keeper_x - bx) / (gx - bx)
            cross_y = by + share * (gy - by)
            ball_s = share * math.hypot(gx - bx, gy - by) / config.shot_ball_speed_mps
            move_m = abs(cross_y - keeper_y) - reach
            if move_m <= 0.0:
                lateness[k] = -ball_s
                continue
            # a robot beside the way there, not behind the keeper or beyond the crossing
            ahead = (others[:, 1] - keeper_y) * math.copysign(1.0, cross_y - keeper_y)
            held = np.any((ahead > 0.0) & (ahead < abs(cross_y - keeper_y))
                          & (np.abs(others[:, 0] - keeper_x) < config.shot_keeper_block_m))
            lateness[k] = math.inf if held else move_m / config.shot_keeper_speed_mps - ball_s
        return lateness

    def _shot_target(self, ball_xy, opponents: np.ndarray,
                     keeper=None) -> tuple[tuple[float, float], float]:
        """The goal-mouth point with the widest opponent clearance (m) and that clearance (m).

        With keeper (_their_keeper's view, shot_ball_speed_mps > 0) the point, of those clear
        by shot_clearance_m, that their keeper reaches latest after the ball
        (_keeper_lateness), when it reaches one late; the widest otherwise.

        With shot_hysteresis_m > 0 the last frame's point, while still clear by
        shot_clearance_m, stays unless another is clearer by that much: a kick line that
        swings with every step of their keeper moves the kick point round the ball, and the
        robot re-plans its approach instead of kicking (in a traced match the target crossed
        the mouth five times in 1.5 s)."""
        half = field.GOAL_WIDTH_M / 2.0 - self.config.shot_margin_m
        ys = np.linspace(-half, half, 21)
        targets = np.stack([np.full_like(ys, field.HALF_LENGTH_M), ys], axis=-1)
        clearance = self._clearance(ball_xy, targets, opponents)
        order = np.lexsort((np.abs(ys), -np.round(clearance, 6)))
        best = int(order[0])
        if keeper is not None:
            late = self._keeper_lateness(ball_xy, targets, keeper)
            late = np.where(clearance >= self.config.shot_clearance_m, late, -np.inf)
            if np.max(late) > 0.0:
                best = int(np.lexsort((np.abs(ys), -np.round(clearance, 6),
                                       -np.round(late, 6)))[0])
                self._previous_shot = best
                return (float(targets[best, 0]), float(targets[best, 1])), float(clearance[best])
        previous = self._previous_shot
        if (self.config.shot_hysteresis_m > 0.0 and previous is not None
                and clearance[previous] >= self.config.shot_clearance_m
                and clearance[best] < clearance[previous] + self.config.shot_hysteresis_m):
            best = previous
        self._previous_shot = best
        return (float(targets[best, 0]), float(targets[best, 1])), float(clearance[best])

    @staticmethod
    def _clearance(ball_xy, targets: np.ndarray, opponents: np.ndarray) -> np.ndarray:
        """For each target, the least distance (m) of an opponent to the ball->target segment."""
        if len(opponents) == 0:
            return np.full(len(targets), np.inf)
        # (opponents, targets): the ball and the targets broadcast against the opponents
        lines = potential_field.Segments(np.asarray(ball_xy, dtype=float), targets)
        return np.min(lines.distance(opponents[:, None, :]), axis=0)

    def _kick_target(self, ball_xy, shot, ours: dict[int, TrackedRobot], kicker_id: int,
                     opponents: np.ndarray) -> tuple[float, float]:
        """Shoot at the open goal, or pass when the shot is blocked or too long; failing both,
        the paper shoots anyway, and with kick_turn_max_rad > 0 the kick turns (m)."""
        (shot_xy, clearance) = shot
        distance = math.hypot(shot_xy[0] - ball_xy[0], shot_xy[1] - ball_xy[1])
        if clearance >= self.config.shot_clearance_m and distance <= self.config.shot_range_m \
                and self._playable(ball_xy, shot_xy, opponents):
            return shot_xy
        passed = self._pass_target(ball_xy, ours, kicker_id, opponents)
        if passed is not None:
            return passed
        if self.config.corner_y_m > 0.0 and ball_xy[0] > 0.0:
            return self._corner_target(ball_xy)
        if self.config.kick_turn_max_rad <= 0.0:
            return shot_xy
        return self._turned_kick(ball_xy, shot_xy, opponents)

    def _corner_target(self, ball_xy) -> tuple[float, float]:
        """Their end wall corner_y_m beside the goal centre on the ball's side (m): a blocked
        shot from their half goes where the wall push (_wall_push_target) can take it on,
        instead of into their defender (docs/results.md, issue 15: 4 of 25 kicks pinned
        against it, none from range scored past their keeper)."""
        side = 1.0 if ball_xy[1] >= 0.0 else -1.0
        return field.HALF_LENGTH_M, side * self.config.corner_y_m

    def _poke_target(self, ball_xy) -> tuple[float, float] | None:
        """For a ball within poke_depth_m of their goal line in front of the mouth, the
        goal-line point straight ahead of it, inside the posts by shot_margin_m (m); None when
        off (depth 0) or elsewhere. Their keeper stands on the ball's y, so every shot from
        there meets it (docs/results.md, issue 15); a kick straight on runs its Traverse on
        through the ball and the keeper behind it (kick_stop_short spares robots in their
        defence area, docs/robot.md) and shoves both back into the goal."""
        half_length = field.HALF_LENGTH_M
        if (self.config.poke_depth_m <= 0.0 or ball_xy[0] < half_length - self.config.poke_depth_m
                or not field.in_goal_mouth_y(ball_xy[1])):
            return None
        half_mouth = field.GOAL_WIDTH_M / 2.0 - self.config.shot_margin_m
        return half_length, min(max(ball_xy[1], -half_mouth), half_mouth)

    def _wall_push_target(self, ball_xy) -> tuple[float, float] | None:
        """For a ball within wall_push_depth_m of their end wall beside the goal (outside the
        posts), the goal-line point the ball reaches along a line turned into the end wall
        (toward the goal mouth) by at least wall_push_angle_rad, steep enough that the robot's
        kick point kick_run_up_m behind the ball keeps its centre wall_push_room_m off the end
        wall (m). None when off (angle 0), when the ball is elsewhere, or when that kick point
        is not half a robot width inside the side wall (with wall_push_corner the line turns
        steeper until it is, up to straight at the end wall: a ball in the corner otherwise
        lies there with our kicker unable to get behind it until the referee drops it, 10 s in
        one traced match).

        Their keeper stands on its goal line at the ball's y but 3.5 cm in front of it
        (roboroos_sim/opponents.py keeper_target): a ball running along the end wall passes
        behind it into the goal, the way two of the three goals of a traced match went
        (docs/results.md, issue 15), where a shot along the wall at the posts needs the robot
        inside the wall and is never kicked. With wall_bank_y_m > 0 a ball further out than
        that beside the post is aimed at the end wall there instead (at least as steep as the
        room needs): it comes off the wall (restitution 0.68, roboroos_sim/world.py) running
        along it behind their keeper, whose path along its line then meets the ball and steers
        round it, off the line (opponents.py avoid_point)."""
        config = self.config
        if config.wall_push_angle_rad <= 0.0:
            return None
        half_length = field.HALF_LENGTH_M
        bx, by = ball_xy
        if bx < half_length - config.wall_push_depth_m or field.in_goal_mouth_y(by):
            return None
        side = 1.0 if by > 0.0 else -1.0
        least = math.sin(config.wall_push_angle_rad)
        bank_y = field.GOAL_WIDTH_M / 2.0 + config.wall_bank_y_m
        if config.wall_bank_y_m > 0.0 and abs(by) > bank_y:
            least = (half_length - bx) / math.hypot(half_length - bx, abs(by) - bank_y)
        sin_angle = min(1.0, max(least, (bx - (half_length - config.wall_push_room_m))
                                 / config.kick_run_up_m))
        cos_angle = math.sqrt(1.0 - sin_angle * sin_angle)
        # room for the kick point beside the side wall: in a corner, a steeper line
        # (and with wall_push_corner_margin_m > 0 that much further from the side wall, the
        # line turning on past straight at the end wall into the corner when it must)
        room_y = (field.HALF_WIDTH_M - field.ROBOT_WIDTH_M / 2.0
                  - config.wall_push_corner_margin_m - abs(by))
        if config.kick_run_up_m * cos_angle > room_y:
            if not config.wall_push_corner or (room_y < 0.0
                                               and config.wall_push_corner_margin_m <= 0.0):
                return None
            cos_angle = max(-1.0, room_y / config.kick_run_up_m)
            sin_angle = math.sqrt(1.0 - cos_angle * cos_angle)
        if sin_angle >= 1.0 - 1e-9:
            return half_length, by
        run_m = max(half_length - bx, 0.0) / sin_angle
        if cos_angle < 0.0:       # into the corner: the goal line or the side wall first
            run_m = min(run_m, (field.HALF_WIDTH_M - abs(by)) / -cos_angle)
            return bx + sin_angle * run_m, by - side * cos_angle * run_m
        return half_length, by - side * cos_angle * run_m

    def _screen_point(self, ball_xy) -> tuple[float, float] | None:
        """The point screen_depth_m in front of their goal centre (m) while the ball is in
        their half, None otherwise or when off (depth 0). With screen_release_m > 0, also None
        while the ball is within that of the point: a ball that reaches the screener is pinned
        between it, their keeper and our kicker (in 10 matches against chaser 31 of 189 shots
        stopped at one of ours, most at the screen, and the ball lay still in front of their
        goal 11.7 s a match: docs/results.md, "Where the improved team's kicks end")."""
        if self.config.screen_depth_m <= 0.0 or ball_xy[0] <= 0.0:
            return None
        point = field.HALF_LENGTH_M - self.config.screen_depth_m, 0.0
        if math.hypot(ball_xy[0] - point[0], ball_xy[1] - point[1]) < \
                self.config.screen_release_m:
            return None
        return point

    def _rebound_point(self, ball_xy) -> tuple[float, float] | None:
        """The point rebound_depth_m in front of their goal line, rebound_y_m from the middle
        on the far side from the ball (m), while the ball is in their half; None otherwise or
        when off (depth 0)."""
        if self.config.rebound_depth_m <= 0.0 or ball_xy[0] <= 0.0:
            return None
        side = 1.0 if ball_xy[1] >= 0.0 else -1.0
        return (field.HALF_LENGTH_M - self.config.rebound_depth_m,
                -side * self.config.rebound_y_m)

    def _rebound_cell(self, ours: dict[int, TrackedRobot], free: list[int], kicker_id,
                      point, occupied: dict) -> tuple[int, tuple[int, int]] | None:
        """(robot, cell): of the field robots in free other than the kicker, the nearest to
        the rebound point goes to its cell, to shoot a ball that comes out of the crowd at
        their near post to the far side, where their keeper, following the ball's y, is held
        by the screen (roboroos_sim/opponents.py avoid_robots); None when nobody is free or
        another robot is in that cell."""
        robot_id = _nearest_other(ours, free, kicker_id, point)
        if robot_id is None:
            return None
        cell = field.world_to_cell(*point)
        if occupied.get((cell.col, cell.row), set()) - {(Team.OURS, robot_id)}:
            return None
        return robot_id, (cell.col, cell.row)

    def _shot_blockers(self, opponents: np.ndarray, ours: dict[int, TrackedRobot],
                       screen_xy) -> np.ndarray:
        """The robots a shot must clear (m): the opponents, and with a screen our field robots
        within a cell of the screen point (the screener stands in the goal mouth)."""
        if screen_xy is None:
            return opponents
        near = [(r.x_m, r.y_m) for i, r in sorted(ours.items()) if i != field.GOALKEEPER_ID
                and math.hypot(r.x_m - screen_xy[0], r.y_m - screen_xy[1]) < field.CELL_WIDTH_M]
        return np.concatenate([opponents, np.array(near, dtype=float).reshape(-1, 2)])

    def _screen_cell(self, ours: dict[int, TrackedRobot], field_ids: list[int], kicker_id,
                     screen_xy, ball_y_m: float,
                     occupied: dict) -> tuple[int, tuple[int, int]] | None:
        """(robot, cell): the field robot other than the kicker nearest the screen point goes
        to its cell, so their keeper, which tracks the ball's y along its goal line and steers
        round robots (roboroos_sim/opponents.py avoid_robots), cannot cross the goal mouth
        behind a shot to the far side. When another robot (their keeper) is in the cell, with
        screen_beside the free one of the cells beside it, the far side from the ball first;
        None when nobody is free or no cell is."""
        robot_id = _nearest_other(ours, field_ids, kicker_id, screen_xy)
        if robot_id is None:
            return None
        cell = field.world_to_cell(*screen_xy)
        me = {(Team.OURS, robot_id)}
        if not occupied.get((cell.col, cell.row), set()) - me:
            return robot_id, (cell.col, cell.row)
        if not self.config.screen_beside:
            return None
        away = -1 if ball_y_m >= 0.0 else 1          # the row on the far side from the ball
        for row in (cell.row + away, cell.row - away):
            if 0 <= row < field.GRID_ROWS and not occupied.get((cell.col, row), set()) - me:
                return robot_id, (cell.col, row)
        return None

    def _pass_target(self, ball_xy, ours: dict[int, TrackedRobot], kicker_id: int,
                     opponents: np.ndarray) -> tuple[float, float] | None:
        """The forward-most teammate ahead of the ball whose ball line is clear by
        pass_clearance_m (m), or None."""
        mates = [r for i, r in sorted(ours.items())
                 if i not in (kicker_id, field.GOALKEEPER_ID) and r.x_m > ball_xy[0]]
        if not mates:
            return None
        positions = np.array([(r.x_m, r.y_m) for r in mates])
        open_by = self._clearance(ball_xy, positions, opponents)
        receivers = [(r.x_m, -r.robot_id, r) for r, c in zip(mates, open_by, strict=True)
                     if c >= self.config.pass_clearance_m]
        if not receivers:
            return None
        receiver = max(receivers, key=lambda entry: entry[:2])[2]
        return (min(max(receiver.x_m, -field.HALF_LENGTH_M), field.HALF_LENGTH_M),
                min(max(receiver.y_m, -field.HALF_WIDTH_M), field.HALF_WIDTH_M))

    def _playable(self, ball_xy, target_xy, opponents: np.ndarray) -> bool:
        """Whether a robot can run up to the ball along the kick line: the run-up from
        kick_run_up_m behind the ball to contact stays half a robot width inside the walls and
        no opponent stands on its start. Always, with kick_turn_max_rad 0 (the paper's kick)."""
        if self.config.kick_turn_max_rad <= 0.0:
            return True
        angle = math.atan2(target_xy[1] - ball_xy[1], target_xy[0] - ball_xy[0])
        ux, uy = math.cos(angle), math.sin(angle)
        margin_m = field.ROBOT_WIDTH_M / 2.0 + 0.005
        run_up_m = self.config.kick_run_up_m
        start = (ball_xy[0] - run_up_m * ux, ball_xy[1] - run_up_m * uy)
        contact = (ball_xy[0] - field.BALL_CONTACT_M * ux, ball_xy[1] - field.BALL_CONTACT_M * uy)
        if not (field.in_field(*start, margin_m) and field.in_field(*contact, margin_m)):
            return False
        start = np.array(start)
        return not (len(opponents) and float(np.min(np.linalg.norm(opponents - start, axis=1)))
                    < field.ROBOT_LENGTH_M)

    def _turned_kick(self, ball_xy, shot_xy, opponents: np.ndarray) -> tuple[float, float]:
        """The playable line within kick_turn_max_rad of the shot that turns least among those
        whose first dribble_length_m passes every opponent (else the clearest),
        aimed dribble_length_m along it, on
        the table; the shot itself when no line is playable. A ball pinned by a defender or
        against a wall so moves to where a shot or a pass can open, as the chaser turns its
        push (roboroos_sim/opponents.py); the paper kept shooting into the block."""
        config = self.config
        base = math.atan2(shot_xy[1] - ball_xy[1], shot_xy[0] - ball_xy[0])
        steps = int(config.kick_turn_max_rad / config.kick_turn_step_rad + 1e-9)
        half_x = field.HALF_LENGTH_M - field.BALL_RADIUS_M
        half_y = field.HALF_WIDTH_M - field.BALL_RADIUS_M
        best, best_key = shot_xy, None
        for k in sorted(range(-steps, steps + 1), key=lambda k: (abs(k), k)):
            angle = base + k * config.kick_turn_step_rad
            ahead = (ball_xy[0] + config.dribble_length_m * math.cos(angle),
                     ball_xy[1] + config.dribble_length_m * math.sin(angle))
            target = shot_xy if k == 0 else (min(max(ahead[0], -half_x), half_x),
                                             min(max(ahead[1], -half_y), half_y))
            if not self._playable(ball_xy, target, opponents):
                continue
            clearance = float(self._clearance(ball_xy, np.array([ahead]), opponents)[0])
            key = ((0, abs(k), 0.0) if clearance >= PASSES_ROBOT_M
                   else (1, -round(clearance, 3), abs(k)))
            if best_key is None or key < best_key:
                best, best_key = target, key
        return best

    def _zone_mask(self, kickoff: bool) -> np.ndarray:
        """Cells a field robot may be sent to (besides occupancy), shape (rows, cols)."""
        allowed = ~self._defence
        if kickoff:
            x = self._centres[..., 0]
            radius = np.linalg.norm(self._centres, axis=-1)
            margin = field.ROBOT_LENGTH_M / 2.0
            allowed &= (x < -margin) & (radius > self.config.centre_circle_radius_m + margin)
        return allowed

    def _best_cell(self, robot: TrackedRobot, frame_field: potential_field.FrameField,
                   mates_xy, occupied: dict, claimed: set,
                   allowed_zone: np.ndarray) -> tuple[int, int] | None:
        """argmin over allowed cells of U + travel cost - hysteresis; None if no cell is allowed.

        frame_field: this frame's U at the grid centres (the ball's and opponents' terms)."""
        value = frame_field.value(mates_xy)
        robot_xy = np.array([robot.x_m, robot.y_m])
        value = value + (self.config.travel_gain
                         * potential_field.norms(self._centres - robot_xy)
                         / field.FIELD_LENGTH_M)
        previous = self._previous_targets.get(robot.robot_id)
        if previous is not None:
            value[previous[1], previous[0]] -= self.config.target_hysteresis_gain
        allowed = allowed_zone.copy()
        me = (robot.team, robot.robot_id)
        for (col, row), occupants in occupied.items():
            if occupants - {me}:
                allowed[row, col] = False
        for col, row in claimed:
            allowed[row, col] = False
        if not np.any(allowed):
            return None
        value = np.where(allowed, value, np.inf)
        row, col = np.unravel_index(int(np.argmin(value)), value.shape)
        return int(col), int(row)

    def _keeper_cell(self, ball_xy, occupied: dict) -> tuple[int, int]:
        """Cell of keeper_point(); if another robot is in it, the nearest free defence cell."""
        x, y = keeper_point(ball_xy, self.config)
        cell = field.world_to_cell(x, y)
        me = (Team.OURS, field.GOALKEEPER_ID)
        if not (occupied.get((cell.col, cell.row), set()) - {me}):
            return cell.col, cell.row
        distance = np.linalg.norm(self._centres - np.array([x, y]), axis=-1)
        candidates = self._defence_mask(0.0).copy()
        for (col, row), occupants in occupied.items():
            if occupants - {me}:
                candidates[row, col] = False
        if not np.any(candidates):
            return cell.col, cell.row
        row, col = np.unravel_index(int(np.argmin(np.where(candidates, distance, np.inf))),
                                    distance.shape)
        return int(col), int(row)
