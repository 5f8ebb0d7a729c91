"""Differential-drive robot model: DC motors with back-EMF, tyre traction limits, Teflon skids.

Pure maths (no pymunk, no ROS): drive_forces() turns a robot's body velocity, its wheel speeds and
the two PWM duties into the forces the floor exerts on the body, and the wheel speeds one step on.
The world applies those forces to the pymunk body. Body frame: x forward, y left, metres, radians.

Paper 2.5: "wheelchair" wheels on one axle, Teflon skids front and back, soft rubber tyres; field
robots reach 3.6 m/s^2 and 3.4 m/s, the four-motor goalkeeper 8.1 m/s^2 with weaker turns.

Motor (per motor, k = torque constant = back-EMF constant in SI units):
    V = pwm * V_supply,  i = (V - k G w) / R,  tau_wheel = n_motors * G * k * i
Wheel (rotor and wheel inertia J referred to the wheel):   J dw/dt = tau_wheel - r F
Tyre: the floor force F on the body at the contact (longitudinal F, lateral F_lat) is the force
that makes the tyre roll without slipping in this step, clamped to the friction circle
sqrt(F^2 + F_lat^2) <= mu N. When the clamp bites the wheel slips: encoders count wheel turns,
not body motion. With both wheels on the axle through the centre of mass at y = +-d, one step of
dt changes contact i's slip s_i = w_i r - (v_x - w_z y_i) by
    ds_i = dt * (r (tau_i - r F_i) / J - sum_j A_ij F_j),  A_ij = 1/m + y_i y_j / I,
so zero slip needs sum_j (A_ij + delta_ij r^2 / J) F_j = s_i / dt + r tau_i / J (a 2x2 solve).
Lateral: the two tyres together cancel the body's sideways velocity v_y in one step.
Skids: Coulomb friction mu_s N_s at (+-skid_offset, 0), regularised below SKID_SLIP_MPS.
Goalkeeper: four motors on four wheels (two per side, no skids); the extra wheels scrub when it
turns, modelled as a Coulomb yaw torque (the "weaker turning").

Design (design_spec): the tyre friction ratio mu is set so the goalkeeper, all its weight on its
wheels, is traction-limited at 8.1 m/s^2: mu = 8.1 / g. A field robot's wheel load ratio f then
makes it traction-limited at 3.6 m/s^2 net of skid drag: mu g f - mu_s g (1 - f) = 3.6. Motors stall
at STALL_MARGIN_RATIO times the traction limit (so a robot pushing a wall spins its wheels), and
their free speed is chosen so that PWM 1.0 settles at the top speed (motor force = skid drag).

The same model read backwards (SettledResponse): the speed and turn rate a PWM settles at, and the
PWM for a wanted speed and turn rate, the feed-forward of the opponents' controller
(roboroos_sim.opponents).
"""
import math
from dataclasses import dataclass
from math import copysign, hypot, sqrt

from roboroos_common import field, robot_hardware

GRAVITY_MPS2 = 9.81
TYRE_FRICTION_RATIO = robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2 / GRAVITY_MPS2   # 0.826
SKID_FRICTION_RATIO = 0.10          # Teflon on painted wood
SUPPLY_V = 7.2                      # six NiCd cells
GEAR_RATIO = 8.0
STALL_MARGIN_RATIO = 1.5            # motor stall force / traction limit
WHEEL_INERTIA_KGM2 = 2.0e-5         # rotor (x G^2) + wheel, referred to the wheel axle
SKID_SLIP_MPS = 0.01                # Coulomb friction regularised below this speed
YAW_SLIP_RADPS = 0.1
FIELD_ROBOT_MASS_KG = 0.80
GOALKEEPER_MASS_KG = 1.10
GOALKEEPER_SCRUB_RATIO = 0.75       # yaw scrub torque / (mu N d): the extra wheel pair resisting


@dataclass(frozen=True)
class RobotSpec:
    """Mass, geometry, tyres and motors of one robot kind."""

    kind: str                        # 'field' or 'goalkeeper'
    mass_kg: float
    moment_kgm2: float
    wheel_load_ratio: float          # share of the weight on the two driven contacts
    tyre_friction_ratio: float
    skid_friction_ratio: float
    skid_offset_m: float             # skids at (+-offset, 0) in the body frame
    half_track_m: float              # wheels at (0, +-half_track)
    wheel_radius_m: float
    wheel_inertia_kgm2: float
    motors_per_wheel: int
    gear_ratio: float
    supply_v: float
    motor_constant_nm_per_a: float   # torque constant = back-EMF constant (V s / rad)
    winding_resistance_ohm: float
    yaw_scrub_torque_nm: float

    @property
    def wheel_normal_n(self) -> float:
        """Normal force on each of the two driven contacts."""
        return self.mass_kg * GRAVITY_MPS2 * self.wheel_load_ratio / 2.0

    @property
    def skid_normal_n(self) -> float:
        """Normal force on each of the two skids."""
        return self.mass_kg * GRAVITY_MPS2 * (1.0 - self.wheel_load_ratio) / 2.0

    @property
    def traction_limit_n(self) -> float:
        """Largest floor force one driven contact can transmit (N)."""
        return self.tyre_friction_ratio * self.wheel_normal_n

    @property
    def free_rim_speed_mps(self) -> float:
        """Wheel rim speed at PWM 1.0 with no load."""
        return (self.supply_v / (self.motor_constant_nm_per_a * self.gear_ratio)
                * self.wheel_radius_m)

    @property
    def stall_force_n(self) -> float:
        """Rim force of one wheel's motors at PWM 1.0 and standstill."""
        return (self.motors_per_wheel * self.gear_ratio * self.motor_constant_nm_per_a
                * self.supply_v / self.winding_resistance_ohm / self.wheel_radius_m)


def design_spec(kind: str, mass_kg: float, accel_mps2: float, top_speed_mps: float,
                motors_per_wheel: int, skids: bool) -> RobotSpec:
    """A robot whose traction limit gives accel_mps2 and whose PWM 1.0 settles at top_speed_mps.

    Raises:
        ValueError: the targets cannot be met with these tyres (accel above mu g).
    """
    mu, mu_s = TYRE_FRICTION_RATIO, (SKID_FRICTION_RATIO if skids else 0.0)
    load_ratio = (accel_mps2 / GRAVITY_MPS2 + mu_s) / (mu + mu_s)
    if not 0.0 < load_ratio <= 1.0 + 1e-9:
        raise ValueError(f'{kind}: {accel_mps2} m/s^2 needs wheel load ratio {load_ratio:.3f}')
    load_ratio = min(load_ratio, 1.0)
    weight_n = mass_kg * GRAVITY_MPS2
    traction_n = mu * weight_n * load_ratio / 2.0
    stall_n = STALL_MARGIN_RATIO * traction_n
    drag_n = mu_s * weight_n * (1.0 - load_ratio)   # both skids, at any speed
    # F_motor(v) = 2 stall (1 - v / v_free) = drag at v = top speed
    free_speed_mps = top_speed_mps / (1.0 - drag_n / (2.0 * stall_n))
    radius = robot_hardware.WHEEL_RADIUS_M
    constant = SUPPLY_V * radius / (GEAR_RATIO * free_speed_mps)
    resistance = motors_per_wheel * GEAR_RATIO * constant * SUPPLY_V / (stall_n * radius)
    half_track = robot_hardware.WHEEL_TRACK_M / 2.0
    scrub = GOALKEEPER_SCRUB_RATIO * mu * weight_n * half_track if kind == 'goalkeeper' else 0.0
    length, width = field.ROBOT_LENGTH_M, field.ROBOT_WIDTH_M
    return RobotSpec(
        kind=kind, mass_kg=mass_kg, moment_kgm2=mass_kg * (length ** 2 + width ** 2) / 12.0,
        wheel_load_ratio=load_ratio, tyre_friction_ratio=mu, skid_friction_ratio=mu_s,
        skid_offset_m=0.4 * length, half_track_m=half_track, wheel_radius_m=radius,
        wheel_inertia_kgm2=WHEEL_INERTIA_KGM2, motors_per_wheel=motors_per_wheel,
        gear_ratio=GEAR_RATIO, supply_v=SUPPLY_V, motor_constant_nm_per_a=constant,
        winding_resistance_ohm=resistance, yaw_scrub_torque_nm=scrub)


FIELD_ROBOT = design_spec('field', FIELD_ROBOT_MASS_KG, robot_hardware.FIELD_MAX_ACCEL_MPS2,
                          robot_hardware.FIELD_TOP_SPEED_MPS, motors_per_wheel=1, skids=True)
GOALKEEPER = design_spec('goalkeeper', GOALKEEPER_MASS_KG,
                         robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2,
                         robot_hardware.GOALKEEPER_TOP_SPEED_MPS, motors_per_wheel=2, skids=False)


@dataclass(frozen=True)
class DriveForces:
    """Floor forces on the body (body frame, resultant at the centre of mass), new wheel state."""

    force_x_n: float
    force_y_n: float
    torque_nm: float
    left_wheel_radps: float
    right_wheel_radps: float
    left_slipping: bool
    right_slipping: bool


def _clamp_pwm(pwm: float) -> float:
    if pwm != pwm:   # NaN
        return 0.0
    return -1.0 if pwm < -1.0 else (1.0 if pwm > 1.0 else pwm)


class DriveModel:
    """drive_forces() for one spec with its constants worked out once (the 1 kHz hot path)."""

    def __init__(self, spec: RobotSpec):
        self.spec = spec
        m, inertia = spec.mass_kg, spec.moment_kgm2
        r, j, d = spec.wheel_radius_m, spec.wheel_inertia_kgm2, spec.half_track_m
        self._m, self._r, self._j, self._d = m, r, j, d
        self._diag = 1.0 / m + d * d / inertia + r * r / j
        self._off = 1.0 / m - d * d / inertia
        self._det = self._diag * self._diag - self._off * self._off
        self._limit = spec.traction_limit_n
        # tau = n G k (pwm V - k G w) / R = volts_gain * pwm - emf_gain * w
        self._volts_gain = (spec.motors_per_wheel * spec.gear_ratio * spec.motor_constant_nm_per_a
                            * spec.supply_v / spec.winding_resistance_ohm)
        self._emf_gain = (spec.motors_per_wheel * (spec.gear_ratio
                                                   * spec.motor_constant_nm_per_a) ** 2
                          / spec.winding_resistance_ohm)
        self._skid_n = spec.skid_friction_ratio * spec.skid_normal_n
        self._skid_offset = spec.skid_offset_m
        self._scrub = spec.yaw_scrub_torque_nm

    def step(self, vx_mps: float, vy_mps: float, wz_radps: float, left_radps: float,
             right_radps: float, left_pwm: float, right_pwm: float, dt_s: float) -> tuple:
        """(force_x, force_y, torque, left_radps', right_radps', left_slips, right_slips).

        Written for its cost (ten robots at 1 kHz in sim_node and the arena): the constants
        bound to locals, the two skids unrolled, min/max as comparisons that give the same
        result as the calls (x if x < y else y is min(y, x) for every x, NaN included).
        """
        r, j, d, limit = self._r, self._j, self._d, self._limit
        diag, off, det = self._diag, self._off, self._det
        if not -1.0 <= left_pwm <= 1.0:
            left_pwm = _clamp_pwm(left_pwm)
        if not -1.0 <= right_pwm <= 1.0:
            right_pwm = _clamp_pwm(right_pwm)
        tau_l = self._volts_gain * left_pwm - self._emf_gain * left_radps
        tau_r = self._volts_gain * right_pwm - self._emf_gain * right_radps
        # Longitudinal: zero slip at both contacts after the step (left y=+d, right y=-d).
        rhs_l = (left_radps * r - (vx_mps - wz_radps * d)) / dt_s + r * tau_l / j
        rhs_r = (right_radps * r - (vx_mps + wz_radps * d)) / dt_s + r * tau_r / j
        f_l = (diag * rhs_l - off * rhs_r) / det
        f_r = (diag * rhs_r - off * rhs_l) / det
        slipping_l = abs(f_l) > limit
        slipping_r = abs(f_r) > limit
        if slipping_l:
            f_l = copysign(limit, f_l)
        if slipping_r:
            f_r = copysign(limit, f_r)
        # Lateral: cancel the sideways velocity, within what the friction circle leaves.
        lat_each = -self._m * vy_mps / (2.0 * dt_s)
        room_l = limit * limit - f_l * f_l
        room_l = sqrt(0.0 if 0.0 > room_l else room_l)
        room_r = limit * limit - f_r * f_r
        room_r = sqrt(0.0 if 0.0 > room_r else room_r)
        force_x = f_l + f_r
        lat_l = room_l if room_l < lat_each else lat_each
        lat_r = room_r if room_r < lat_each else lat_each
        force_y = (lat_l if lat_l > -room_l else -room_l) + (lat_r if lat_r > -room_r else -room_r)
        torque = d * (f_r - f_l)   # left at (0, +d): tau = -d f_l; right at (0, -d): +d f_r
        # Skids at (+s, 0) and (-s, 0): velocity (vx, vy +- wz s), Coulomb friction against it.
        skid_n = self._skid_n
        if skid_n > 0.0:
            s = self._skid_offset
            uy = vy_mps + wz_radps * s
            speed = hypot(vx_mps, uy)
            gain = skid_n / (SKID_SLIP_MPS if SKID_SLIP_MPS > speed else speed)
            force_x -= gain * vx_mps
            force_y -= gain * uy
            torque -= s * gain * uy
            uy = vy_mps - wz_radps * s
            speed = hypot(vx_mps, uy)
            gain = skid_n / (SKID_SLIP_MPS if SKID_SLIP_MPS > speed else speed)
            force_x -= gain * vx_mps
            force_y -= gain * uy
            torque += s * gain * uy
        scrub = self._scrub
        if scrub > 0.0:
            turn = abs(wz_radps)
            torque -= scrub * wz_radps / (YAW_SLIP_RADPS if YAW_SLIP_RADPS > turn else turn)
        return (force_x, force_y, torque,
                left_radps + dt_s * (tau_l - r * f_l) / j,
                right_radps + dt_s * (tau_r - r * f_r) / j,
                slipping_l, slipping_r)


def drive_forces(spec: RobotSpec, vx_mps: float, vy_mps: float, wz_radps: float,
                 left_radps: float, right_radps: float, left_pwm: float, right_pwm: float,
                 dt_s: float) -> DriveForces:
    """Floor forces for one step of dt_s (see the module docstring for the equations).

    Args:
        spec: the robot.
        vx_mps, vy_mps, wz_radps: body velocity in the body frame.
        left_radps, right_radps: wheel speeds (positive drives forward).
        left_pwm, right_pwm: duties in -1..1 (NaN counts as 0).
        dt_s: the step (s), > 0.
    """
    return DriveForces(*DriveModel(spec).step(vx_mps, vy_mps, wz_radps, left_radps, right_radps,
                                              left_pwm, right_pwm, dt_s))


@dataclass(frozen=True)
class SettledResponse:
    """How one robot kind's PWM maps to settled motion, and back (a controller's feed-forward).

    From the motor law above, a common PWM p (both wheels alike) settles where the motors' force
    2 F_stall (p - v / v_free) balances the skids' constant drag F_drag:
        v = v_top (p - d) / (1 - d),  d = F_drag / (2 F_stall),  v_top = v_free (1 - d);
    a differential PWM q (right +q, left -q) likewise settles at
        omega = omega_top (q - d_t) / (1 - d_t),
    d_t the skids' (and the goalkeeper's scrub) torque over the motors' at stall. Driving, the
    skids' friction points mostly along the path, so a field robot's d_t fades out with speed.
    The constants of FIELD_ROBOT_RESPONSE and GOALKEEPER_RESPONSE are measured on
    roboroos_sim.world (scripts/measure_opponent_drive.py, docs/referee_opponents.md);
    tests/unit/test_drive_model.py checks them against DriveModel's settled motion.
    """

    top_speed_mps: float
    deadband_ratio: float
    top_turn_radps: float
    turn_deadband_ratio: float
    turn_deadband_fade_mps: float   # the turn deadband fades out as the robot drives this fast

    def settled_speed_mps(self, pwm: float) -> float:
        """Linear speed at which a common PWM settles."""
        if abs(pwm) <= self.deadband_ratio:
            return 0.0
        return math.copysign(self.top_speed_mps * (abs(pwm) - self.deadband_ratio)
                             / (1.0 - self.deadband_ratio), pwm)

    def settled_turn_radps(self, pwm: float, speed_mps: float = 0.0) -> float:
        """Turn rate at which a differential PWM settles, driving at speed_mps."""
        deadband = self.turn_deadband_ratio * self._turn_fade(speed_mps)
        if abs(pwm) <= deadband:
            return 0.0
        return math.copysign(self.top_turn_radps * (abs(pwm) - deadband) / (1.0 - deadband),
                             pwm)

    def _turn_fade(self, speed_mps: float) -> float:
        return max(0.0, 1.0 - abs(speed_mps) / self.turn_deadband_fade_mps)

    def pwm_for(self, speed_mps: float, turn_radps: float) -> tuple[float, float]:
        """(left, right) PWM at which the robot settles at speed_mps and turn_radps.

        The deadbands are faded in over the first 1 cm/s (0.2 rad/s), where the skids' friction
        is regularised (SKID_SLIP_MPS), so that a zero command is a zero PWM.
        """
        common = (self.deadband_ratio * max(-1.0, min(1.0, speed_mps / 0.01))
                  + (1.0 - self.deadband_ratio) * speed_mps / self.top_speed_mps)
        turn_deadband = self.turn_deadband_ratio * self._turn_fade(speed_mps)
        differential = (turn_deadband * max(-1.0, min(1.0, turn_radps / 0.2))
                        + (1.0 - turn_deadband) * turn_radps / self.top_turn_radps)
        return (max(-1.0, min(1.0, common - differential)),
                max(-1.0, min(1.0, common + differential)))


# Measured with scripts/measure_opponent_drive.py on roboroos_sim.world (4 s settles): field
# robot 0.444 m/s at PWM 0.2, 0.813 at 0.3, 3.392 at 1.0; turning 7.68 rad/s at 0.2, 15.02 at 0.3,
# 66.4 at 1.0. Goalkeeper 2.5 m/s per PWM, no deadband; turning needs PWM 0.5 (the scrub of its
# extra wheel pair): 4.90 rad/s at 0.6, 9.90 at 0.7, 24.9 at 1.0.
FIELD_ROBOT_RESPONSE = SettledResponse(
    top_speed_mps=robot_hardware.FIELD_TOP_SPEED_MPS, deadband_ratio=0.08, top_turn_radps=66.4,
    turn_deadband_ratio=0.095, turn_deadband_fade_mps=0.3)
GOALKEEPER_RESPONSE = SettledResponse(
    top_speed_mps=robot_hardware.GOALKEEPER_TOP_SPEED_MPS, deadband_ratio=0.0,
    top_turn_radps=24.9, turn_deadband_ratio=0.50, turn_deadband_fade_mps=math.inf)
