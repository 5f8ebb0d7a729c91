"""The cognitive thread's step: one accepted packet in, one schema decision out (no ROS).

Section 3.2: "When a robot is given a KICK command, a special purpose kicking routine takes over.
At any other time, when the robot is not halted, the spatial navigation system based on occupancy
grids is used." Order per packet: path integration of our own pose (3.3), the occupancy grid
(3.2.1), then navigation, kicking or the goalkeeper's rule.

Commands: HALT -> Halt; GOTO (col, row) -> navigation to that cell; KICK (x, y) -> kicking toward
(x, y) m; KICKOFF (x = direction, rad) -> kicking toward a point 1 m beyond the ball in that
direction. A goalkeeper runs its own rule (goalkeeper.py) for GOTO and KICK, and obeys HALT and
KICKOFF like a field robot. A packet without a command for us keeps the previous command.
Modes are the numbers of roboroos_msgs/RobotStatus MODE_*.

The ball played is the last valid one reported (packet_checks passed it: finite, on the table or
in a goal). The coordinates of a ball flagged invalid (not seen in that frame) are never used,
whatever they hold: the ball is then where it was last seen, moving at the last velocity
estimate, and is no obstacle; before any valid report it is at the field centre, where the PC
puts a ball it never saw (rf_link.PacketAssembler in src/roboroos_maps).
"""
import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field
from roboroos_common.validation import field_errors
from roboroos_common.vocabulary import CommandKind, Team

from . import flood_fill, goalkeeper, kicking, motion_check, navigation, occupancy_grid, schemas
from .packet_checks import Packet
from .path_integration import PathIntegrator, Pose, followed_shares
from .progress import ProgressChecker, ProgressConfig

MODE_HALTED, MODE_NAVIGATE, MODE_KICK, MODE_KICKOFF, MODE_GOALKEEPER, MODE_NO_LINK = range(6)
ROLES = ('field', 'goalkeeper')
KICKOFF_TARGET_DISTANCE_M = 1.0
MIN_PREDICTED_SPEED_MPS = 0.1     # slower robots are standing (vision noise is ~7 mm/s)
MAX_PREDICTED_SPEED_MPS = 3.5     # faster is a robot moved by hand, not driving
PREDICTION_STEP_M = 0.04          # spacing of the discs a predicted path is blocked with


@dataclass(frozen=True)
class CognitionConfig:
    robot_id: int = 1
    role: str = 'field'
    grid: occupancy_grid.GridConfig = occupancy_grid.GridConfig()
    nav: navigation.NavConfig = navigation.NavConfig()
    kick: kicking.KickConfig = kicking.KickConfig()
    keeper: goalkeeper.KeeperConfig = goalkeeper.KeeperConfig()
    obstacle_prediction_s: float = 0.0   # ours: see Cognition._obstacles (0: the paper's grid)
    # ours: the drive's speed checked against moving robots (motion_check; 0 s: off, the paper)
    path_check_horizon_s: float = 0.0
    path_check_clearance_m: float = 0.19     # centre to centre: two footprints' half-diagonals
    path_check_margin_s: float = 0.1         # added separation per m/s of the other's speed
    # ours: a moving robot drawn only where it will be when we would get there, at this speed
    # along a straight line (Cognition._obstacles; 0: its whole predicted path, as before)
    prediction_arrival_speed_mps: float = 0.0
    prediction_arrival_slack_s: float = 0.3  # early or late arrival still blocked (s)
    # with the arrival speed, a mover reported this near the ball is drawn along its whole
    # predicted path all the same (0 m: every mover where we meet it)
    prediction_arrival_ball_m: float = 0.0
    # with the arrival speed, the mover's place now blocks every cell as well (False: only
    # those we would reach about now)
    prediction_arrival_hold_now: bool = False
    prediction_margin_s: float = 0.0   # ours: a mover's clearance grown by this times its speed
    progress: ProgressConfig = ProgressConfig()   # ours: back off when stuck (0 s: off)
    # ours: path integration adds only the share of the encoders' motion vision saw us follow
    # when the two differ by more than these (wheels slipping; Cognition._followed; 0: off)
    slip_rotation_rad: float = 0.0
    slip_forward_m: float = 0.0
    slip_contact_m: float = 0.0      # > 0: only with another robot's centre this near ours

    def validate(self) -> list[str]:
        errors = []
        if not 0 <= self.robot_id < field.TEAM_SIZE:
            errors.append(f'robot_id {self.robot_id} is not 0..{field.TEAM_SIZE - 1}')
        if self.role not in ROLES:
            errors.append(f"role {self.role!r} is not 'field' or 'goalkeeper'")
        errors += field_errors(self, positive=('path_check_clearance_m',),
                               non_negative=('obstacle_prediction_s', 'path_check_horizon_s',
                                             'path_check_margin_s',
                                             'prediction_arrival_speed_mps',
                                             'prediction_arrival_slack_s',
                                             'prediction_arrival_ball_m',
                                             'prediction_margin_s', 'slip_rotation_rad',
                                             'slip_forward_m', 'slip_contact_m'))
        return (errors + self.grid.validate() + self.nav.validate() + self.kick.validate()
                + self.keeper.validate() + self.progress.validate())


@dataclass(frozen=True)
class Decision:
    """The cognitive step's output.

    schema: to hand to the 1 kHz thread, or None to leave the running one alone (a kick in
        progress). goal_cell/next_cell: navigation's goal and chosen cell (None if none).
    values: flood-fill values (cells, inf = obstacle/unreachable) or None; obstacles: the mask.
    problem: why navigation could not plan (goal blocked, unreachable), else ''.
    recovery: why this decision backs off instead (progress.py), else ''.
    """

    mode: int
    schema: schemas.Schema | None
    pose: Pose
    goal_cell: field.Cell | None = None
    next_cell: field.Cell | None = None
    kick_case: int = 0
    values: np.ndarray | None = None
    obstacles: np.ndarray | None = None
    problem: str = ''
    recovery: str = ''


class Cognition:
    """State carried from packet to packet: last pose, command, ball velocity estimate."""

    def __init__(self, config: CognitionConfig, integrator: PathIntegrator):
        self._progress = ProgressChecker(config.progress)
        self.config = config
        self._integrator = integrator
        self._command = None
        self._ball_velocity = kicking.BallVelocity()
        self._ball_xy = (0.0, 0.0)            # the last valid ball (m); see the module docstring
        self._last_pose: Pose | None = None
        self._last_capture_ns = 0
        self._robot_velocity: dict[tuple[int, int], kicking.BallVelocity] = {}
        self._own_velocity = kicking.BallVelocity()
        self._moving: list[motion_check.MovingRobot] = []   # of this packet (_obstacles)
        # of this packet (_obstacles): the others' velocities (m/s), 0 for one standing or jumping
        self._velocities: dict[tuple[int, int], tuple[float, float]] = {}
        self._seen_pose: Pose | None = None     # vision's own report in this packet, if seen
        self._seen_before: tuple[Pose, int] | None = None    # the last one seen, its capture

    @property
    def config(self) -> CognitionConfig:
        return self._config

    @config.setter
    def config(self, config: CognitionConfig) -> None:
        """A runtime update (robot_core.RobotCore.configure) reaches the progress check too."""
        self._config = config
        self._progress.config = config.progress

    @property
    def _grid_config(self) -> occupancy_grid.GridConfig:
        """The grid as this role sees it: the goalkeeper's defence area is not an obstacle."""
        grid = self.config.grid
        if self.config.role == 'field':
            return grid
        return occupancy_grid.GridConfig(grid.robot_clearance_m, grid.ball_clearance_m, False,
                                         grid.block_wall_cells)

    def no_link(self) -> Decision:
        """No packet for too long: stop (section 3.1, the schemas' reason for a length)."""
        pose = self._last_pose or Pose(0.0, 0.0, 0.0)
        return Decision(MODE_NO_LINK, schemas.halt(self.config.nav.halt_decel_mps2, 'no-link'),
                        pose)

    def step(self, packet: Packet, now_ns: int, kick_running: bool,
             capture_ns: int | None = None) -> Decision:
        """Decide on an accepted packet (packet_checks passed).

        Args:
            now_ns: the robot's clock (that of its encoder samples), when the decision is used.
            kick_running: a kick Traverse started earlier is still running (left alone).
            capture_ns: when the packet's vision data was captured, on the robot's clock
                (robot_core.RobotCore passes the frame age it applied); None: by the packet's
                own fields, stamp_ns - frame_age_s.
        """
        decision = self._decide(packet, now_ns, kick_running, capture_ns)
        if not self._progress.enabled:
            return decision
        return self._reviewed(decision, packet, now_ns)

    def _decide(self, packet: Packet, now_ns: int, kick_running: bool,
                capture_ns: int | None) -> Decision:
        config = self.config
        if capture_ns is None:
            capture_ns = packet.capture_ns(now_ns)
        pose = self._own_pose(packet, capture_ns)
        if config.path_check_horizon_s > 0.0:
            self._own_velocity.update(pose.x_m, pose.y_m, now_ns)
        if packet.ball.valid:
            self._ball_xy = (packet.ball.x_m, packet.ball.y_m)
            velocity = self._ball_velocity.update(*self._ball_xy, capture_ns)
        else:
            velocity = (self._ball_velocity.vx_mps, self._ball_velocity.vy_mps)
        ball = self._ball_xy
        command = packet.command_for(config.robot_id)
        if command is not None:
            self._command = command
        command = self._command
        age_s = max(now_ns - capture_ns, 0) * 1e-9    # how old the packet's vision data is
        obstacles = self._obstacles(packet, capture_ns, age_s, pose)
        nav = config.nav
        if command is None or command.command == CommandKind.HALT:
            return Decision(MODE_HALTED, schemas.halt(nav.halt_decel_mps2, 'halt'), pose,
                            obstacles=obstacles)
        if command.command == CommandKind.KICKOFF:
            target = (ball[0] + KICKOFF_TARGET_DISTANCE_M * math.cos(command.x),
                      ball[1] + KICKOFF_TARGET_DISTANCE_M * math.sin(command.x))
            return self._kick(MODE_KICKOFF, pose, ball, velocity, target, kick_running,
                              obstacles, packet, age_s)
        if config.role == 'goalkeeper':
            others = (tuple(self._with_velocity(r) for r in self._others_seen(packet))
                      if config.keeper.keeper_stop_short else ())
            decision = goalkeeper.decide(pose, ball, velocity, config.keeper, nav, others)
            return Decision(MODE_GOALKEEPER, decision.schema, pose,
                            kick_case=int(kicking.KickCase.KICK) if decision.clearing else 0,
                            obstacles=obstacles)
        if command.command == CommandKind.KICK:
            return self._kick(MODE_KICK, pose, ball, velocity, (command.x, command.y),
                              kick_running, obstacles, packet, age_s)
        if command.command == CommandKind.GOTO:
            return self._navigate(MODE_NAVIGATE, pose, field.Cell(int(command.x), int(command.y)),
                                  obstacles)
        raise ValueError(f'command {command.command} is unknown')  # packet_checks stops these

    def _own_pose(self, packet: Packet, capture_ns: int) -> Pose:
        report = packet.robot(Team.OURS, self.config.robot_id)
        self._seen_pose = None
        if report is not None and all(math.isfinite(v) for v in (report.x_m, report.y_m,
                                                                  report.heading_rad)):
            vision = Pose(report.x_m, report.y_m, report.heading_rad)
            self._last_capture_ns = capture_ns
            if report.valid:
                self._seen_pose = vision
        elif self._last_pose is not None:
            vision, capture_ns = self._last_pose, self._last_capture_ns
        else:
            vision = Pose(0.0, 0.0, 0.0)
        forward_scale, rotation_scale = self._followed(self._seen_pose, capture_ns, packet)
        pose = self._integrator.compensate(vision, capture_ns, forward_scale, rotation_scale)
        self._last_pose = vision
        return pose

    def _followed(self, seen: Pose | None, capture_ns: int,
                  packet: Packet) -> tuple[float, float]:
        """The shares (forward, rotation; 0-1) of the encoders' motion path integration adds.

        1 (all of it, the paper's section 3.3), except where vision's motion of us between our
        last two reports seen differs from the encoders' over the same time by more than
        slip_rotation_rad or slip_forward_m: the wheels turned and the robot did not follow
        (pushed against a robot or a wall), and the share it followed there, vision's motion
        over the encoders' (clipped to 0-1), is taken for the motion since the capture too.
        With slip_contact_m > 0 only while another robot's reported centre is that near ours
        (a robot's own hard turns skid a little too, and briefly: those keep all the motion).
        Beyond the paper; docs/robot.md, "Slipping wheels"."""
        config = self.config
        if seen is None or (config.slip_rotation_rad <= 0.0 and config.slip_forward_m <= 0.0):
            return 1.0, 1.0
        before, self._seen_before = self._seen_before, (seen, capture_ns)
        if before is None or (config.slip_contact_m > 0.0 and not any(
                math.hypot(r.x_m - seen.x_m, r.y_m - seen.y_m) < config.slip_contact_m
                for r in self._others_seen(packet))):
            return 1.0, 1.0
        last, last_ns = before
        motion = self._integrator.motion_between(last_ns, capture_ns)
        if motion is None:
            return 1.0, 1.0
        return followed_shares(last, seen, motion, config.slip_forward_m,
                               config.slip_rotation_rad)

    def _obstacles(self, packet: Packet, capture_ns: int, age_s: float,
                   pose: Pose) -> np.ndarray:
        """The grid of section 3.2.1. With obstacle_prediction_s > 0 (ours, beyond the paper)
        a moving robot blocks the cells along its path from where it is now (its reported
        position moved on by its velocity over the frame age) to where it will be
        obstacle_prediction_s later: path integration for the others, whose reported
        positions are as old as ours. With prediction_arrival_speed_mps v > 0 too, each place
        on that path (its reported one included) blocks only the cells we, at v in a straight
        line from pose, would reach within prediction_arrival_slack_s of the time it is there,
        and its last place every cell from then on: a mover drawn where it will be when we get
        there, not as a wall along its whole path (issue 15; the moving suite's oracle passes
        behind a mover, roboroos_eval/moving_reference.py). With prediction_arrival_ball_m > 0
        a mover reported that near the ball is drawn along its whole path all the same: robots
        jostling for the ball turn and stop, and ours, drawn past where they were going, drove
        into them (docs/results.md, "A mover drawn where we meet it": 4.5 more contacts ours
        drove into a match). With prediction_arrival_hold_now its place now (the report moved
        on over the frame age) blocks every cell too: a robot that has stopped, still
        measured moving, is then not left out of the grid where it stands."""
        grid = self._grid_config
        horizon_s = self.config.obstacle_prediction_s
        checking = self.config.path_check_horizon_s > 0.0
        # the others' velocities are measured for the prediction, the path check and the kick
        measuring = checking or self.config.kick.kick_stop_short_horizon_s > 0.0
        items = []
        self._moving = []
        self._velocities = {}
        ball = packet.ball if packet.ball.valid else None
        ball_near_m = self.config.prediction_arrival_ball_m
        for r in self._others_seen(packet):
            items.append(occupancy_grid.Obstacle(r.x_m, r.y_m, grid.robot_clearance_m))
            if horizon_s <= 0.0 and not measuring:
                continue
            tracker = self._robot_velocity.setdefault((r.team, r.id), kicking.BallVelocity())
            vx, vy = tracker.update(r.x_m, r.y_m, capture_ns)
            speed = math.hypot(vx, vy)
            if not MIN_PREDICTED_SPEED_MPS <= speed <= MAX_PREDICTED_SPEED_MPS:
                self._velocities[(r.team, r.id)] = (0.0, 0.0)
                continue          # standing (vision noise) or a jump (moved by hand)
            self._velocities[(r.team, r.id)] = (vx, vy)
            if checking:
                self._moving.append(motion_check.MovingRobot(r.x_m + vx * age_s,
                                                             r.y_m + vy * age_s, vx, vy))
            if horizon_s <= 0.0:
                continue
            by_ball = (ball_near_m > 0.0 and ball is not None
                       and math.hypot(r.x_m - ball.x_m, r.y_m - ball.y_m) < ball_near_m)
            items[-1:] = self._predicted(r.x_m, r.y_m, vx, vy, age_s, grid.robot_clearance_m,
                                         whole_path=by_ball)
        if packet.ball.valid:
            items.append(occupancy_grid.Obstacle(packet.ball.x_m, packet.ball.y_m,
                                                 grid.ball_clearance_m))
        return occupancy_grid.build_obstacles(items, grid, (pose.x_m, pose.y_m))

    def _predicted(self, x_m: float, y_m: float, vx_mps: float, vy_mps: float, age_s: float,
                   clearance_m: float, whole_path: bool = False) -> list[occupancy_grid.Obstacle]:
        """A robot reported at (x, y) moving at (vx, vy) as the discs of _obstacles, its reported
        place first, every PREDICTION_STEP_M along its path to obstacle_prediction_s after now
        (age_s after the capture); with prediction_margin_s each disc's clearance grown by
        that times its speed (the SSL planners' speed-dependent margin). whole_path: every
        disc blocks every cell, with prediction_arrival_speed_mps too."""
        config = self.config
        speed = math.hypot(vx_mps, vy_mps)
        clearance_m += config.prediction_margin_s * speed
        horizon_s = age_s + config.obstacle_prediction_s
        times_s = np.linspace(0.0, horizon_s, max(1, int(speed * horizon_s / PREDICTION_STEP_M))
                              + 1)
        if config.prediction_arrival_speed_mps > 0.0 and not whole_path:
            discs = _arrival_discs(x_m, y_m, vx_mps, vy_mps, times_s, age_s,
                                   config.prediction_arrival_speed_mps,
                                   config.prediction_arrival_slack_s, clearance_m)
            if config.prediction_arrival_hold_now:
                discs.append(occupancy_grid.Obstacle(x_m + vx_mps * age_s, y_m + vy_mps * age_s,
                                                     clearance_m))
            return discs
        return [occupancy_grid.Obstacle(x_m, y_m, clearance_m)] + [
            occupancy_grid.Obstacle(x_m + vx_mps * t, y_m + vy_mps * t, clearance_m)
            for t in times_s[1:]]

    def _reviewed(self, decision: Decision, packet: Packet, now_ns: int) -> Decision:
        """decision under the no-progress check (progress.py): a navigation drive is replaced
        by a backup when vision saw us stay put, and by None (leave it running) while a backup
        has its time; any other decision resets the check."""
        checker = self._progress
        if (decision.values is None or decision.schema is None
                or decision.schema.kind == schemas.SchemaKind.HALT):
            checker.reset()
            return decision
        if checker.backing_up(now_ns):
            return dataclasses.replace(decision, schema=None)
        others_xy = tuple((r.x_m, r.y_m) for r in self._others_seen(packet))
        backup = checker.observe(self._seen_pose, now_ns, others_xy)
        if backup is None:
            return decision
        return dataclasses.replace(
            decision, schema=backup,
            recovery=f'no progress for {checker.config.progress_time_s:.1f} s: backing off '
                     f'{backup.length:+.2f} m')

    def _navigate(self, mode: int, pose: Pose, goal: field.Cell, obstacles: np.ndarray,
                  kick_case: int = 0) -> Decision:
        nav = self.config.nav
        try:
            decision = navigation.navigate(pose.x_m, pose.y_m, pose.heading_rad, goal,
                                           obstacles, nav)
        except flood_fill.NavigationError as error:
            return Decision(mode, schemas.halt(nav.halt_decel_mps2, 'no-path'), pose, goal, None,
                            kick_case, None, obstacles, str(error))
        schema = decision.schema
        if self.config.path_check_horizon_s > 0.0 and self._moving:
            schema = self._checked_speed(schema, pose)
        return Decision(mode, schema, pose, goal, decision.next_cell, kick_case,
                        decision.values, obstacles)

    def _checked_speed(self, schema: schemas.Schema, pose: Pose) -> schemas.Schema:
        """schema at the speed motion_check allows against the moving robots of this packet:
        as it is, slower (tag 'slow') or a Halt (tag 'yield'). Only drives are checked, along
        the heading a Traverse keeps or the one a Curve turns to."""
        if schema.kind == schemas.SchemaKind.TRAVERSE:
            direction_rad = pose.heading_rad
        elif schema.kind == schemas.SchemaKind.CURVE:
            direction_rad = pose.heading_rad + schema.curve.turn_rad
        else:
            return schema
        config, nav = self.config, self.config.nav
        velocity = (self._own_velocity.vx_mps, self._own_velocity.vy_mps)
        forward_mps = velocity[0] * math.cos(direction_rad) + velocity[1] * math.sin(
            direction_rad)
        motion = motion_check.Motion(pose.x_m, pose.y_m, direction_rad, schema.length,
                                     max(forward_mps, 0.0), schema.max_speed, schema.max_accel,
                                     nav.halt_decel_mps2)
        scale = motion_check.speed_scale(motion, self._moving, config.path_check_horizon_s,
                                         config.path_check_clearance_m,
                                         config.path_check_margin_s)
        if scale >= 1.0:
            return schema
        if scale <= 0.0:
            return schemas.halt(nav.halt_decel_mps2, 'yield')
        return dataclasses.replace(schema, max_speed=scale * schema.max_speed, tag='slow')

    def _kick(self, mode: int, pose: Pose, ball: tuple[float, float],
              velocity: tuple[float, float], target: tuple[float, float], kick_running: bool,
              obstacles: np.ndarray, packet: Packet, age_s: float) -> Decision:
        others_xy = tuple(self._with_velocity(r) for r in self._others_seen(packet))
        decision = kicking.decide(pose, ball, velocity, target, kick_running, self.config.kick,
                                  self.config.nav, others_xy, ball_age_s=age_s)
        case = int(decision.case)
        if decision.schema is not None or decision.goal_xy_m is None:
            return Decision(mode, decision.schema, pose, kick_case=case, obstacles=obstacles)
        goal = flood_fill.nearest_free_cell(obstacles, field.world_to_cell(*decision.goal_xy_m))
        if goal is None:
            return Decision(mode, schemas.halt(self.config.nav.halt_decel_mps2, 'no-path'), pose,
                            kick_case=case, obstacles=obstacles, problem='no free cell')
        return self._navigate(mode, pose, goal, obstacles, case)

    def _others_seen(self, packet: Packet) -> list:
        """The packet's reports of every other robot, both teams, seen in its frame."""
        robot_id = self.config.robot_id
        return [r for r in packet.robots
                if r.valid and not (r.team == Team.OURS and r.id == robot_id)]

    def _with_velocity(self, r) -> kicking.OtherRobot:
        """A robot as the kick takes it, with kick_stop_short_horizon_s > 0 moving at the
        velocity _obstacles measured."""
        vx_mps, vy_mps = ((0.0, 0.0) if self.config.kick.kick_stop_short_horizon_s <= 0.0
                          else self._velocities.get((r.team, r.id), (0.0, 0.0)))
        return kicking.OtherRobot(r.x_m, r.y_m, vx_mps, vy_mps, theirs=r.team != Team.OURS)


def _arrival_discs(x_m: float, y_m: float, vx_mps: float, vy_mps: float, times_s: np.ndarray,
                   age_s: float, arrival_mps: float, slack_s: float,
                   clearance_m: float) -> list[occupancy_grid.Obstacle]:
    """A mover reported at (x, y) moving at (vx, vy), drawn at times_s after the capture (now is
    age_s after it): each place blocks the cells at the distances we would cover at arrival_mps
    within slack_s of the time it is there, the last place every cell from then on
    (Cognition._obstacles)."""
    last = len(times_s) - 1
    return [occupancy_grid.Obstacle(
        x_m + vx_mps * t, y_m + vy_mps * t, clearance_m,
        max(arrival_mps * (t - age_s - slack_s), 0.0),
        math.inf if k == last else arrival_mps * (t - age_s + slack_s))
        for k, t in enumerate(times_s.tolist())]


class AlignTally:
    """Counts Align decisions (section 3.3's twitching): every Align chosen after a non-Align
    decision, and of those the ones while the direction to drive in was unchanged (the same
    grid step from the robot's cell to the next cell as the decision before), which only a
    pose estimate drifting away from the truth (latency, heading noise) can cause."""

    def __init__(self):
        self.started = 0
        self.same_target = 0
        self._last_kind: schemas.SchemaKind | None = None
        self._last_step: tuple[int, int] | None = None

    @staticmethod
    def _step(decision: Decision) -> tuple[int, int] | None:
        if decision.next_cell is None:
            return None
        here = navigation.clamped_cell(decision.pose.x_m, decision.pose.y_m)
        return decision.next_cell.col - here.col, decision.next_cell.row - here.row

    def observe(self, decision: Decision) -> None:
        """One cognitive decision; decisions that leave the running schema alone are skipped."""
        if decision.schema is None:
            return
        kind = decision.schema.kind
        step = self._step(decision)
        if kind == schemas.SchemaKind.ALIGN and self._last_kind != schemas.SchemaKind.ALIGN:
            self.started += 1
            driving = self._last_kind in (schemas.SchemaKind.TRAVERSE, schemas.SchemaKind.CURVE)
            if driving and step is not None and step == self._last_step:
                self.same_target += 1
        self._last_kind = kind
        self._last_step = step
