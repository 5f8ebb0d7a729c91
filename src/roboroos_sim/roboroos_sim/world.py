"""The simulated field: one pymunk.Space with walls, goals, the ball and ten robots (no ROS).

Field frame (REP 103, roboroos_common.field): origin at the centre, +x toward their goal, metres,
radians. Only the thread that owns a World may call it: pymunk is not thread-safe.

Walls are static segments whose inner faces lie on the table edges (thickness WALL_THICKNESS_M),
with the corner panels across the corners and open goal mouths leading into walled goal boxes
(GOAL_WIDTH_M x GOAL_DEPTH_M) so the ball can enter a goal. The ball (42.7 mm, 46 g) loses speed
at BALL_ROLLING_DECEL_MPS2 (rolling resistance as a constant deceleration) and bounces with
restitution e_ball * e_other (pymunk multiplies the shapes' elasticities). Each robot is a
pymunk box driven by roboroos_sim.drive_model: the floor forces at its wheels and skids are
summed into one force and torque about the centre of mass each step (the same physics as
applying them at the contact points). Encoders integrate the wheels' own rotation, so a
slipping wheel counts turns the body did not make.
"""
import array
import math
from dataclasses import dataclass

import pymunk
from pymunk import batch

from roboroos_common import field, robot_hardware
from roboroos_common.vocabulary import BallState, RobotPose, Team
from roboroos_sim import drive_model, scenario

BALL_ROLLING_DECEL_MPS2 = 0.20      # rolling resistance coefficient ~0.02 on a painted table
BALL_SLIP_MPS = 0.005               # rolling friction regularised below this speed
BALL_SPIN_DECAY_S = 0.1             # spin about the vertical axis dies out on the cloth
BALL_ELASTICITY = 0.85
WALL_ELASTICITY = 0.80              # ball-wall restitution 0.68
GOAL_WALL_ELASTICITY = 0.30         # the goal box is lined (net): ball-goal restitution 0.26
ROBOT_ELASTICITY = 0.35             # ball-robot 0.30, robot-wall 0.28, robot-robot 0.12
BALL_FRICTION = 0.2
WALL_FRICTION = 0.3
ROBOT_FRICTION = 0.4
MAX_STEP_S = 0.005
OPEN_FIELD_PARK_Y_M = 50.0          # where place_far() puts robots in a world without walls

# pymunk.batch record layouts of World.step: what is read of each body, what is written
_FIELDS = batch.BodyFields
_STATE_FIELDS = _FIELDS.ANGLE | _FIELDS.VELOCITY | _FIELDS.ANGULAR_VELOCITY
_FORCE_FIELDS = _FIELDS.FORCE | _FIELDS.TORQUE
_STATE_LAYOUT = batch.get_body_layout(_STATE_FIELDS)
_FORCE_LAYOUT = batch.get_body_layout(_FORCE_FIELDS)
_STATE_STRIDE = _STATE_LAYOUT.float_stride
_ANGLE_AT = _STATE_LAYOUT[_FIELDS.ANGLE][0]
_VELOCITY_AT = _STATE_LAYOUT[_FIELDS.VELOCITY][0]
_ANGULAR_VELOCITY_AT = _STATE_LAYOUT[_FIELDS.ANGULAR_VELOCITY][0]
_FORCE_STRIDE = _FORCE_LAYOUT.float_stride
_FORCE_AT = _FORCE_LAYOUT[_FIELDS.FORCE][0]
_TORQUE_AT = _FORCE_LAYOUT[_FIELDS.TORQUE][0]
_POSE_FIELDS = _FIELDS.POSITION | _STATE_FIELDS       # World.snapshot reads all four at once
_POSE_LAYOUT = batch.get_body_layout(_POSE_FIELDS)
_POSE_STRIDE = _POSE_LAYOUT.float_stride
_POSE_AT = {name: _POSE_LAYOUT[flag][0] for name, flag in (
    ('position', _FIELDS.POSITION), ('angle', _FIELDS.ANGLE), ('velocity', _FIELDS.VELOCITY),
    ('angular_velocity', _FIELDS.ANGULAR_VELOCITY))}


class WorldError(ValueError):
    """A request the world cannot carry out (unknown robot, bad step, non-finite pose)."""


@dataclass(frozen=True)
class RobotState:
    """One robot: pose and velocity (field frame), wheels and their commands."""

    team: Team
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float
    vx_mps: float
    vy_mps: float
    omega_radps: float
    left_wheel_rad: float
    right_wheel_rad: float
    left_wheel_radps: float
    right_wheel_radps: float
    left_pwm: float
    right_pwm: float
    left_counts: int
    right_counts: int


@dataclass(frozen=True)
class WorldSnapshot:
    """Everything needed to publish or render one instant; time_s is simulated time."""

    time_s: float
    robots: tuple[RobotState, ...]
    ball: BallState


_COUNTS_PER_WHEEL_REV = robot_hardware.COUNTS_PER_WHEEL_REV
_TWO_PI = 2.0 * math.pi


def counts_of(wheel_rad: float) -> int:
    """Cumulative encoder counts of a wheel turned by wheel_rad (rounded toward -inf)."""
    return math.floor(wheel_rad * _COUNTS_PER_WHEEL_REV / _TWO_PI)


def plan_substeps(pending_s: float, step_s: float, max_substeps: int) -> tuple[int, float, float]:
    """Fixed-step accumulator: how many steps of step_s to take for pending_s of measured time.

    The remainder (< step_s) is carried to the next call. After a long stall at most
    max_substeps are taken and the excess is dropped (the world falls behind the wall clock
    instead of spiralling). Returns (count, remainder_s, dropped_s).
    """
    if not pending_s > 0.0:
        return 0, 0.0, 0.0
    count = math.floor(pending_s / step_s + 1e-9)
    dropped_s = 0.0
    if count > max_substeps:
        dropped_s = (count - max_substeps) * step_s
        count = max_substeps
    remainder_s = max(0.0, pending_s - count * step_s - dropped_s)
    return count, remainder_s, dropped_s


class _Robot:
    """Body, shape, drive spec and wheel state of one robot."""

    def __init__(self, team: Team, robot_id: int, spec: drive_model.RobotSpec):
        self.team = team
        self.robot_id = robot_id
        self.spec = spec
        self.model = drive_model.DriveModel(spec)
        self.body = pymunk.Body(spec.mass_kg, spec.moment_kgm2)
        self.shape = pymunk.Poly.create_box(self.body, (field.ROBOT_LENGTH_M, field.ROBOT_WIDTH_M),
                                            radius=0.002)
        self.shape.elasticity = ROBOT_ELASTICITY
        self.shape.friction = ROBOT_FRICTION
        self.left_radps = 0.0
        self.right_radps = 0.0
        self.left_rad = 0.0
        self.right_rad = 0.0
        self.left_pwm = 0.0
        self.right_pwm = 0.0
        self.row = -1                  # its record in pymunk.batch's buffers (World sets it)
        self.state_at = -1             # where its record starts in the state values
        self.force_at = -1             # where its force starts in the force values

    def set_pwm(self, left_pwm: float, right_pwm: float) -> None:
        """PWM duties (-1..1, NaN counts as 0) held until the next call."""
        left_pwm, right_pwm = float(left_pwm), float(right_pwm)
        self.left_pwm = left_pwm if -1.0 <= left_pwm <= 1.0 else drive_model._clamp_pwm(left_pwm)
        self.right_pwm = (right_pwm if -1.0 <= right_pwm <= 1.0
                          else drive_model._clamp_pwm(right_pwm))

    def encoder_counts(self) -> tuple[int, int]:
        """Cumulative (left, right) encoder counts."""
        return counts_of(self.left_rad), counts_of(self.right_rad)


class World:
    """The field and everything on it; step(dt_s) advances it.

    Args:
        start: where robots and ball begin (default: the 'kickoff' scenario).
        field_walls: False for an open plane (tests of top speed need more than 2.74 m).
    """

    def __init__(self, start: scenario.Scenario | None = None, field_walls: bool = True):
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.space.damping = 1.0
        self._time_s = 0.0
        self._robots: dict[tuple[Team, int], _Robot] = {}
        if field_walls:
            self._add_walls()
        self.ball = pymunk.Body(field.BALL_MASS_KG,
                                pymunk.moment_for_circle(field.BALL_MASS_KG, 0.0,
                                                         field.BALL_RADIUS_M))
        ball_shape = pymunk.Circle(self.ball, field.BALL_RADIUS_M)
        ball_shape.elasticity = BALL_ELASTICITY
        ball_shape.friction = BALL_FRICTION
        self.space.add(self.ball, ball_shape)
        for team in Team:
            for robot_id in range(field.TEAM_SIZE):
                spec = (drive_model.GOALKEEPER if robot_id == field.GOALKEEPER_ID
                        else drive_model.FIELD_ROBOT)
                robot = _Robot(team, robot_id, spec)
                self._robots[(team, robot_id)] = robot
                self.space.add(robot.body, robot.shape)
        self._index_bodies()
        self.reset(start if start is not None else scenario.load_scenario('kickoff'))

    # --- construction -------------------------------------------------------------------------
    def _index_bodies(self) -> None:
        """Each body's row in pymunk.batch's records (the space's own order; no body is added
        or removed after construction, so the rows hold)."""
        ids = batch.Buffer()
        batch.get_space_bodies(self.space, _FIELDS.BODY_ID, ids)
        rows = {body_id: row for row, body_id in enumerate(memoryview(ids.int_buf()).cast('P'))}
        for robot in self._robots.values():
            robot.row = rows[robot.body.id]
            robot.state_at = robot.row * _STATE_STRIDE
            robot.force_at = robot.row * _FORCE_STRIDE + _FORCE_AT
        self._robot_list = tuple(self._robots.values())
        self._ball_row = rows[self.ball.id]
        self._force_values = len(rows) * _FORCE_STRIDE
        self._state_buffer = batch.Buffer()
        self._pose_buffer = batch.Buffer()
        self._force_buffer = batch.Buffer()

    def _add_walls(self) -> None:
        radius = field.WALL_THICKNESS_M / 2.0
        hl, hw = field.HALF_LENGTH_M, field.HALF_WIDTH_M
        gw, depth, leg = field.GOAL_WIDTH_M / 2.0, field.GOAL_DEPTH_M, field.CORNER_PANEL_LEG_M
        r = radius
        diag = r / math.sqrt(2.0)
        segments = []   # (a, b, elasticity)
        for sy in (-1.0, 1.0):   # long walls, between the corner panels
            segments.append(((-hl + leg, sy * (hw + r)), (hl - leg, sy * (hw + r)),
                             WALL_ELASTICITY))
        for sx in (-1.0, 1.0):
            for sy in (-1.0, 1.0):
                # end wall from the goal post to the corner panel
                segments.append(((sx * (hl + r), sy * (gw + r)),
                                 (sx * (hl + r), sy * (hw - leg)), WALL_ELASTICITY))
                # corner panel, inner face on the line from (hl, hw-leg) to (hl-leg, hw)
                segments.append(((sx * (hl + diag), sy * (hw - leg + diag)),
                                 (sx * (hl - leg + diag), sy * (hw + diag)), WALL_ELASTICITY))
                # goal box side wall
                segments.append(((sx * hl, sy * (gw + r)), (sx * (hl + depth + r), sy * (gw + r)),
                                 GOAL_WALL_ELASTICITY))
            segments.append(((sx * (hl + depth + r), -gw - r), (sx * (hl + depth + r), gw + r),
                             GOAL_WALL_ELASTICITY))
        for a, b, elasticity in segments:
            shape = pymunk.Segment(self.space.static_body, a, b, radius)
            shape.elasticity = elasticity
            shape.friction = WALL_FRICTION
            self.space.add(shape)

    # --- placing ------------------------------------------------------------------------------
    def reset(self, start: scenario.Scenario) -> None:
        """Put every robot and the ball where the scenario says, at rest (wheels too)."""
        for placed in start.robots:
            self.place_robot(placed.team, placed.robot_id, placed.x_m, placed.y_m,
                             placed.heading_rad)
        self.place_ball(start.ball_x_m, start.ball_y_m, start.ball_vx_mps, start.ball_vy_mps)

    def _robot(self, team: Team, robot_id: int) -> _Robot:
        try:
            return self._robots[(team, int(robot_id))]
        except (KeyError, ValueError, TypeError) as error:
            raise WorldError(f'no robot {team!r} {robot_id!r}') from error

    def place_robot(self, team: Team, robot_id: int, x_m: float, y_m: float,
                    heading_rad: float) -> None:
        """Move a robot by hand: new pose, body and wheels at rest (encoder counts kept).

        Raises:
            WorldError: unknown robot or non-finite pose.
        """
        robot = self._robot(team, robot_id)
        if not all(math.isfinite(v) for v in (x_m, y_m, heading_rad)):
            raise WorldError(f'{robot.team.label} {robot_id}: non-finite pose '
                             f'({x_m}, {y_m}, {heading_rad})')
        robot.body.position = (x_m, y_m)
        robot.body.angle = heading_rad
        robot.body.velocity = (0.0, 0.0)
        robot.body.angular_velocity = 0.0
        robot.left_radps = robot.right_radps = 0.0
        self.space.reindex_shapes_for_body(robot.body)

    def place(self, robots: tuple[RobotPose, ...] | list = (),
              ball_xy_m: tuple[float, float] | None = None,
              ball_velocity_mps: tuple[float, float] = (0.0, 0.0)) -> None:
        """Move any robots (at rest) and, if given, the ball (rolling at ball_velocity_mps).

        Raises:
            WorldError: unknown robot or non-finite value (nothing after it is moved).
        """
        for robot in robots:
            self.place_robot(robot.team, robot.robot_id, robot.x_m, robot.y_m, robot.heading_rad)
        if ball_xy_m is not None:
            self.place_ball(float(ball_xy_m[0]), float(ball_xy_m[1]),
                            float(ball_velocity_mps[0]), float(ball_velocity_mps[1]))

    def place_far(self, team: Team, robot_id: int) -> None:
        """Park a robot far from everything (for open-plane tests)."""
        index = int(self._robot(team, robot_id).team) * field.TEAM_SIZE + int(robot_id)
        self.place_robot(team, robot_id, 2.0 * index, OPEN_FIELD_PARK_Y_M, 0.0)

    def place_ball(self, x_m: float, y_m: float, vx_mps: float = 0.0, vy_mps: float = 0.0) -> None:
        """Move the ball by hand (velocity as given, default at rest).

        Raises:
            WorldError: a non-finite value.
        """
        if not all(math.isfinite(v) for v in (x_m, y_m, vx_mps, vy_mps)):
            raise WorldError(f'ball: non-finite state ({x_m}, {y_m}, {vx_mps}, {vy_mps})')
        self.ball.position = (x_m, y_m)
        self.ball.velocity = (vx_mps, vy_mps)
        self.ball.angular_velocity = 0.0
        self.space.reindex_shapes_for_body(self.ball)

    # --- the hardware -------------------------------------------------------------------------
    def set_pwm(self, team: Team, robot_id: int, left_pwm: float, right_pwm: float) -> None:
        """PWM duties (-1..1, NaN counts as 0) held until the next call."""
        self._robot(team, robot_id).set_pwm(left_pwm, right_pwm)

    def encoder_counts(self, team: Team, robot_id: int) -> tuple[int, int]:
        """Cumulative (left, right) encoder counts."""
        return self._robot(team, robot_id).encoder_counts()

    def hardware_handle(self, team: Team, robot_id: int) -> _Robot:
        """One robot's set_pwm(left, right) and encoder_counts() without the (team, id) lookup
        (hardware_server.HardwareServer calls them for every robot every step).

        Raises:
            WorldError: no such robot.
        """
        return self._robot(team, robot_id)

    def robot_spec(self, team: Team, robot_id: int) -> drive_model.RobotSpec:
        """The drive spec of one robot (goalkeepers: id 0 of each team)."""
        return self._robot(team, robot_id).spec

    def robot_keys(self) -> list[tuple[Team, int]]:
        """(team, id) of every robot, ours first."""
        return list(self._robots)

    # --- time ---------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        """Simulated time since construction (s)."""
        return self._time_s

    def step(self, dt_s: float) -> None:
        """Advance by dt_s (0 < dt_s <= MAX_STEP_S): drive forces, ball friction, pymunk step.

        The bodies' velocities are read and their forces written in one batch each
        (pymunk.batch) rather than attribute by attribute: at 1 kHz with eleven bodies the
        per-attribute cffi calls cost ten times the drive model's arithmetic.

        Raises:
            WorldError: dt_s out of range.
        """
        if not 0.0 < dt_s <= MAX_STEP_S:
            raise WorldError(f'step {dt_s} s outside (0, {MAX_STEP_S}] s')
        state = self._state_buffer
        state.clear()
        batch.get_space_bodies(self.space, _STATE_FIELDS, state)
        values = memoryview(state.float_buf()).cast('d').tolist()
        forces = [0.0] * self._force_values
        cos, sin = math.cos, math.sin
        for robot in self._robot_list:
            # the drive model's force and torque on each robot into its row of forces, and its
            # wheels advanced (inline: a call per robot costs as much as a tenth of the model)
            at = robot.state_at
            wx, wy = values[at + _VELOCITY_AT], values[at + _VELOCITY_AT + 1]
            omega = values[at + _ANGULAR_VELOCITY_AT]
            left_pwm, right_pwm = robot.left_pwm, robot.right_pwm
            left_radps, right_radps = robot.left_radps, robot.right_radps
            if (left_pwm == 0.0 and right_pwm == 0.0 and left_radps == 0.0
                    and right_radps == 0.0 and wx == 0.0 and wy == 0.0 and omega == 0.0):
                # at rest and unpowered: every force of the drive model is exactly 0 and the
                # wheels keep still (pymunk clears forces after each step: the row stays 0)
                continue
            angle = values[at + _ANGLE_AT]
            c, s = cos(angle), sin(angle)
            fx, fy, torque, new_left_radps, new_right_radps, _, _ = robot.model.step(
                c * wx + s * wy, -s * wx + c * wy, omega,
                left_radps, right_radps, left_pwm, right_pwm, dt_s)
            force_at = robot.force_at
            forces[force_at] = c * fx - s * fy
            forces[force_at + 1] = s * fx + c * fy
            forces[force_at - _FORCE_AT + _TORQUE_AT] = torque
            # the wheel angle advances with the mean speed over the step (trapezoid)
            robot.left_rad += 0.5 * (left_radps + new_left_radps) * dt_s
            robot.right_rad += 0.5 * (right_radps + new_right_radps) * dt_s
            robot.left_radps = new_left_radps
            robot.right_radps = new_right_radps
        ball_at = self._ball_row * _STATE_STRIDE
        vx, vy = values[ball_at + _VELOCITY_AT], values[ball_at + _VELOCITY_AT + 1]
        speed = math.hypot(vx, vy)
        if speed > 0.0:
            gain = field.BALL_MASS_KG * BALL_ROLLING_DECEL_MPS2 / max(speed, BALL_SLIP_MPS)
            force_at = self._ball_row * _FORCE_STRIDE + _FORCE_AT
            forces[force_at] = -gain * vx
            forces[force_at + 1] = -gain * vy
        self._force_buffer.set_float_buf(array.array('d', forces))
        batch.set_space_bodies(self.space, _FORCE_FIELDS, self._force_buffer)
        spin = values[ball_at + _ANGULAR_VELOCITY_AT]
        if spin != 0.0:   # a spin of 0 stays 0: not set (each pymunk attribute is a cffi call)
            self.ball.angular_velocity = spin * max(0.0, 1.0 - dt_s / BALL_SPIN_DECAY_S)
        self.space.step(dt_s)
        self._time_s += dt_s

    # --- reading ------------------------------------------------------------------------------
    def robot_state(self, team: Team, robot_id: int) -> RobotState:
        """The current state of one robot."""
        robot = self._robot(team, robot_id)
        body = robot.body
        x, y = body.position
        vx, vy = body.velocity
        return self._state_of(robot, x, y, body.angle, vx, vy, body.angular_velocity)

    @staticmethod
    def _state_of(robot: _Robot, x: float, y: float, angle: float, vx: float, vy: float,
                  omega: float) -> RobotState:
        return RobotState(
            team=robot.team, robot_id=robot.robot_id, x_m=x, y_m=y,
            heading_rad=field.wrap_angle(angle), vx_mps=vx, vy_mps=vy,
            omega_radps=omega, left_wheel_rad=robot.left_rad,
            right_wheel_rad=robot.right_rad, left_wheel_radps=robot.left_radps,
            right_wheel_radps=robot.right_radps, left_pwm=robot.left_pwm,
            right_pwm=robot.right_pwm, left_counts=counts_of(robot.left_rad),
            right_counts=counts_of(robot.right_rad))

    def ball_state(self) -> BallState:
        """The ball's current state."""
        x, y = self.ball.position
        vx, vy = self.ball.velocity
        return BallState(x, y, vx, vy)

    def snapshot(self) -> WorldSnapshot:
        """Plain-data copy of the whole world now (safe to hand to another thread).

        The bodies are read in one pymunk.batch call (the same doubles robot_state reads
        attribute by attribute, one cffi call each)."""
        buffer = self._pose_buffer
        buffer.clear()
        batch.get_space_bodies(self.space, _POSE_FIELDS, buffer)
        values = memoryview(buffer.float_buf()).cast('d').tolist()
        position, angle = _POSE_AT['position'], _POSE_AT['angle']
        velocity, spin = _POSE_AT['velocity'], _POSE_AT['angular_velocity']
        robots = []
        for robot in self._robot_list:
            at = robot.row * _POSE_STRIDE
            robots.append(self._state_of(
                robot, values[at + position], values[at + position + 1], values[at + angle],
                values[at + velocity], values[at + velocity + 1], values[at + spin]))
        at = self._ball_row * _POSE_STRIDE
        return WorldSnapshot(
            time_s=self._time_s, robots=tuple(robots),
            ball=BallState(values[at + position], values[at + position + 1],
                           values[at + velocity], values[at + velocity + 1]))
