"""PI wheel servo (section 3) against a first-order DC-motor wheel model written here.

Model per wheel: dv/dt = (pwm * v_top - v) / tau with tau = v_top / a_max, so PWM 1.0 from rest
gives the datasheet's 3.6 m/s^2 and settles at its 3.4 m/s (robot_hardware); the encoder counts
the wheel's travel in METRES_PER_COUNT steps. A sticky friction term and a slightly weaker motor
than the datasheet check that the integral removes what feed-forward gets wrong.
"""
import math

import numpy as np
import pytest

from roboroos_common import robot_hardware
from roboroos_common.vocabulary import Team
from roboroos_robot import servo


class MotorWheel:
    def __init__(self, strength_ratio=1.0, friction_mps2=0.0):
        self.tau_s = robot_hardware.FIELD_TOP_SPEED_MPS / robot_hardware.FIELD_MAX_ACCEL_MPS2
        self.strength_ratio = strength_ratio
        self.friction_mps2 = friction_mps2
        self.speed_mps = 0.0
        self.position_m = 0.0

    def step(self, pwm, dt_s):
        drive = pwm * robot_hardware.FIELD_TOP_SPEED_MPS * self.strength_ratio
        accel = (drive - self.speed_mps) / self.tau_s
        accel -= math.copysign(self.friction_mps2, self.speed_mps) if self.speed_mps else 0.0
        self.speed_mps += accel * dt_s
        self.position_m += self.speed_mps * dt_s

    @property
    def counts(self):
        return math.floor(self.position_m / robot_hardware.METRES_PER_COUNT)


def simulate(targets, wheel, config=None, dt_s=0.001):
    config = config or servo.ServoConfig()
    pi = servo.WheelPi(config)
    odometry = servo.WheelOdometry(config.speed_window_s)
    speeds, pwms = [], []
    time_ns = 0
    for target in targets:
        odometry.update(wheel.counts, 0, time_ns)
        pwm = pi.step(target, odometry.left_mps, dt_s)
        assert -1.0 <= pwm <= 1.0
        wheel.step(pwm, dt_s)
        time_ns += int(dt_s * 1e9)
        speeds.append(wheel.speed_mps)
        pwms.append(pwm)
    return np.array(speeds), np.array(pwms)


@pytest.mark.parametrize('wheel', [MotorWheel(), MotorWheel(0.85, 0.2)],
                         ids=['datasheet', 'weaker-with-friction'])
def test_step_settles_without_overshoot(wheel):
    targets = np.full(1500, 1.0)
    speeds, _ = simulate(targets, wheel)
    assert speeds.max() <= 1.0 * 1.03
    assert np.abs(speeds[-500:] - 1.0).max() < 0.02
    first = np.argmax(speeds > 0.95)
    assert 0 < first < 500          # 0.3 s at the datasheet's 3.6 m/s^2 limit, plus slack
    # no oscillation: once within 5 %, it stays there
    assert np.all(np.abs(speeds[first:] - 1.0) < 0.05)


@pytest.mark.parametrize('wheel', [MotorWheel(), MotorWheel(0.85, 0.2)],
                         ids=['datasheet', 'weaker-with-friction'])
def test_ramp_is_tracked_with_small_lag(wheel):
    accel_mps2 = 2.0
    ramp = np.minimum(np.arange(2000) * 0.001 * accel_mps2, 1.0)
    speeds, _ = simulate(ramp, wheel)
    assert np.abs(speeds[100:500] - ramp[100:500]).max() < 0.05
    assert speeds.max() <= 1.03
    assert np.abs(speeds[-500:] - 1.0).max() < 0.02


def test_reverse_and_zero():
    wheel = MotorWheel()
    targets = np.concatenate([np.full(800, -0.5), np.zeros(800)])
    speeds, _ = simulate(targets, wheel)
    assert speeds[700] == pytest.approx(-0.5, abs=0.02)
    assert abs(speeds[-1]) < 0.01
    assert speeds.min() >= -0.5 * 1.03


def test_anti_windup_after_a_long_saturation():
    """A blocked wheel (against a wall) must not wind the integral up into a lurch."""
    config = servo.ServoConfig()
    pi = servo.WheelPi(config)
    for _ in range(3000):
        pwm = pi.step(1.0, 0.0, 0.001)
    assert pwm == 1.0
    pi.step(0.0, 0.0, 0.001)           # one tick of accel feed-forward for the target's drop
    released = pi.step(0.0, 0.0, 0.001)
    # the integral did not grow while saturated: no stored duty drives the wheel on
    assert abs(released) < 0.05


def test_wheel_odometry_turns_counts_into_motion():
    odometry = servo.WheelOdometry(0.004)
    per_m = 1.0 / robot_hardware.METRES_PER_COUNT
    for tick in range(20):
        t_ns = tick * 1_000_000
        # left 0.5 m/s, right 1.5 m/s
        odometry.update(round(0.5 * t_ns * 1e-9 * per_m), round(1.5 * t_ns * 1e-9 * per_m), t_ns)
    assert odometry.left_mps == pytest.approx(0.5, rel=0.05)
    assert odometry.right_mps == pytest.approx(1.5, rel=0.05)
    assert odometry.forward_mps == pytest.approx(1.0, rel=0.05)
    assert odometry.rotation_radps == pytest.approx(1.0 / robot_hardware.WHEEL_TRACK_M, rel=0.05)
    pose = odometry.odometry
    assert pose.forward_m == pytest.approx(1.0 * 0.019, rel=0.05)


def test_a_new_counter_carries_the_odometry_on_instead_of_jumping():
    """A restarted simulator's counts start at 0 under a new counter id (and its clock may be
    anywhere): the odometry goes on from where it was, and the new counter's travel adds to it."""
    odometry = servo.WheelOdometry(0.004)
    for tick in range(1, 11):
        odometry.update(1000 * tick, 3000 * tick, tick * 1_000_000, 7)
    before = odometry.odometry
    odometry.update(0, 0, 5_000_000, 8)          # earlier than the old counter's last time
    assert odometry.odometry == pytest.approx(before)
    for tick in range(1, 6):
        odometry.update(100 * tick, 100 * tick, 5_000_000 + tick * 1_000_000, 8)
    assert odometry.odometry.forward_m == pytest.approx(
        before.forward_m + 500 * robot_hardware.METRES_PER_COUNT)
    assert odometry.odometry.rotation_rad == pytest.approx(before.rotation_rad)
    assert odometry.left_mps == pytest.approx(100 * robot_hardware.METRES_PER_COUNT / 1e-3)


def test_the_same_counter_across_a_gap_counts_the_jump_as_travel():
    """restart_speed() (stale encoders) keeps the counts' meaning: what the wheels turned
    across the gap is travel, so only a new counter id hides a jump."""
    odometry = servo.WheelOdometry(0.004)
    odometry.update(0, 0, 1_000_000)
    odometry.restart_speed()
    odometry.update(1000, 1000, 90_000_000)
    assert odometry.odometry.forward_m == pytest.approx(1000 * robot_hardware.METRES_PER_COUNT)


def test_wheel_targets_of_a_turn():
    left, right = servo.wheel_targets(1.0, 2.0)
    assert right - left == pytest.approx(2.0 * robot_hardware.WHEEL_TRACK_M)
    assert (left + right) / 2 == pytest.approx(1.0)


def _world_response(forward_targets, rotation_targets, config=None):
    """Drive robot 1 of ours in the simulator's World (open plane) with the servo."""
    world_module = pytest.importorskip('roboroos_sim.world')
    config = config or servo.ServoConfig()
    world = world_module.World(field_walls=False)
    for team, robot_id in world.robot_keys():
        world.place_far(team, robot_id)
    controller = servo.Servo(config)
    odometry = servo.WheelOdometry(config.speed_window_s)
    measured = []
    for tick, (forward, rotation) in enumerate(zip(forward_targets, rotation_targets,
                                                   strict=True)):
        left, right = world.encoder_counts(Team.OURS, 1)
        odometry.update(left, right, tick * 1_000_000)
        duties = controller.step(forward, rotation, odometry.left_mps, odometry.right_mps, 0.001)
        world.set_pwm(Team.OURS, 1, *duties)
        world.step(0.001)
        measured.append((odometry.forward_mps, odometry.rotation_radps))
    return np.array(measured)


def test_gains_against_the_simulator_motor_model():
    ticks = 1500
    step = _world_response(np.full(ticks, 1.0), np.zeros(ticks))
    assert step[:, 0].max() <= 1.03
    assert np.abs(step[-300:, 0] - 1.0).max() < 0.03
    ramp = np.minimum(np.arange(ticks) * 0.002, 1.0)
    tracked = _world_response(ramp, np.zeros(ticks))
    assert np.abs(tracked[100:500, 0] - ramp[100:500]).max() < 0.05
    turn = np.minimum(np.arange(ticks) * 0.04, 8.0)
    turned = _world_response(np.zeros(ticks), turn)
    assert turned[:, 1].max() <= 8.0 * 1.08
    assert np.abs(turned[-300:, 1] - 8.0).max() < 0.3


def test_reset_clears_the_integral_without_a_feed_forward_kick():
    """After reset() (stale encoders) the next step has no wound-up integral and no dr/dt term."""
    config = servo.ServoConfig()
    pi = servo.WheelPi(config)
    for _ in range(200):
        pi.step(0.5, 0.3, 0.001)         # a steady error winds the integral up
    pi.reset()
    fresh = servo.WheelPi(config)
    fresh.step(0.5, 0.5, 0.001)           # same target last tick: no ramp term either
    assert pi.step(0.5, 0.5, 0.001) == pytest.approx(fresh.step(0.5, 0.5, 0.001))


def test_encoder_timeout_must_be_positive_and_finite():
    for bad in (0.0, -0.01, math.inf, math.nan):
        errors = servo.ServoConfig(encoder_timeout_s=bad).validate()
        assert len(errors) == 1 and errors[0].startswith('encoder_timeout_s')
    assert servo.ServoConfig().validate() == []


def test_speed_is_not_measured_across_a_gap_after_restart_speed():
    odometry = servo.WheelOdometry(0.004)
    per_m = 1.0 / robot_hardware.METRES_PER_COUNT
    for tick in range(10):                         # 1 m/s on both wheels
        counts = round(tick * 0.001 * per_m)
        odometry.update(counts, counts, tick * 1_000_000)
    forward_m = odometry.odometry.forward_m
    odometry.restart_speed()
    # 3 s without samples, then 1 ms more of 1 m/s: not 0.0003 m/s across the gap
    for tick in range(3009, 3015):
        counts = round((tick - 3000) * 0.001 * per_m)
        odometry.update(counts, counts, tick * 1_000_000)
        assert odometry.left_mps == pytest.approx(1.0, rel=0.1)
    assert odometry.odometry.forward_m > forward_m           # the odometry carried on
