"""Motion control: wheel speeds from encoder counts and a PI controller per wheel (no ROS).

Section 3: "a servo control loop that is responsible for maintaining the forward and rotational
velocity of the robot at the levels specified by the active schema ... implemented using linear
PI control algorithms ... uses the encoder feedback to maintain the robot's velocity ... calibrated
to obtain a stable but fast response time to step and ramp inputs."

Differential drive (wheel track b = robot_hardware.WHEEL_TRACK_M):
    v_left = v - w b / 2,   v_right = v + w b / 2,
    v = (d_left + d_right) / 2 / dt,   w = (d_right - d_left) / b / dt.

Per wheel, with target speed r (m/s) and measured speed y (m/s):
    pwm = r / v_top  +  k_ff_a * dr/dt / a_max  +  k_p (r - y)  +  k_i * integral(r - y) dt
clamped to -1..1; the first term is the datasheet's "PWM 1.0 settles at the top speed", the
second (optional) supplies the extra duty a ramp needs. Anti-windup: the integral stops growing
while the output is saturated in the direction the error pushes, and is bounded to -1..1.
reset() (schema_loop.py, when the encoders go stale) clears the integral, and the first step
after it has no dr/dt term (there is no previous target to differentiate).
Wheel speed is measured over a short window of encoder samples (counts are 77 um each, so a
single 1 ms difference at 1 m/s would be 13 +/- 1 counts, 8 % quantisation).
"""
import collections
from dataclasses import dataclass

from roboroos_common import robot_hardware
from roboroos_common.validation import field_errors

from .schemas import Odometry

_METRES_PER_COUNT = robot_hardware.METRES_PER_COUNT
_WHEEL_TRACK_M = robot_hardware.WHEEL_TRACK_M


@dataclass(frozen=True)
class ServoConfig:
    """PI gains (duty per m/s, duty per m), feed-forward limits, speed window, and the age of the
    newest encoder sample past which the servo stops driving (schema_loop.py)."""

    kp_gain: float = 8.0
    ki_gain: float = 20.0
    top_speed_mps: float = robot_hardware.FIELD_TOP_SPEED_MPS
    max_accel_mps2: float = robot_hardware.FIELD_MAX_ACCEL_MPS2
    accel_ff_gain: float = 1.0
    speed_window_s: float = 0.004
    # The simulator writes encoders every 1 ms over shm and 100 times a second over topics
    # (hardware_topics.TopicSimSide), but on a loaded 2-core machine its physics thread has
    # gaps of 60-80 ms in a normal match (sim.log "worst gap"), after which it catches up at
    # most max_catchup_s = 0.1 s: 0.1 s stops a robot only when the simulator really stalls.
    encoder_timeout_s: float = 0.1

    def validate(self) -> list[str]:
        return field_errors(self, positive=('top_speed_mps', 'max_accel_mps2', 'speed_window_s',
                                            'encoder_timeout_s'),
                            non_negative=('kp_gain', 'ki_gain', 'accel_ff_gain'))


class WheelPi:
    """PI speed controller of one wheel with feed-forward and anti-windup."""

    def __init__(self, config: ServoConfig):
        self._config = config
        # the config's numbers bound once (step runs 1000 times a second per wheel)
        self._gains = (config.top_speed_mps, config.accel_ff_gain, config.max_accel_mps2,
                       config.kp_gain, config.ki_gain)
        self._integral = 0.0
        self._last_target: float | None = 0.0

    def reset(self) -> None:
        """Forget the integral and the last target (the next step has no dr/dt term)."""
        self._integral = 0.0
        self._last_target = None

    def step(self, target_mps: float, measured_mps: float, dt_s: float) -> float:
        """PWM duty (-1..1) for this tick (dt_s: measured tick length, s)."""
        top_speed_mps, accel_ff_gain, max_accel_mps2, kp_gain, ki_gain = self._gains
        last_target = self._last_target
        if last_target is None:
            last_target = target_mps
        target_rate = (target_mps - last_target) / dt_s if dt_s > 0.0 else 0.0
        self._last_target = target_mps
        feed_forward = target_mps / top_speed_mps + accel_ff_gain * target_rate / max_accel_mps2
        error = target_mps - measured_mps
        integral = self._integral
        output = feed_forward + kp_gain * error + integral
        saturated_up = output >= 1.0 and error > 0.0
        saturated_down = output <= -1.0 and error < 0.0
        if not (saturated_up or saturated_down) and dt_s > 0.0:
            integral = _clamp_unit(integral + ki_gain * error * dt_s)
            self._integral = integral
            output = feed_forward + kp_gain * error + integral
        return _clamp_unit(output)


def _clamp_unit(value: float) -> float:
    """max(-1.0, min(1.0, value)) as two comparisons, without the calls (the same result for
    every value: NaN gives 1.0 as there)."""
    value = value if value < 1.0 else 1.0
    return value if value > -1.0 else -1.0


class WheelOdometry:
    """Turns cumulative encoder counts into wheel speeds and robot odometry.

    Speeds come from the oldest sample in a window of about speed_window_s, using the encoder
    sample times (ns), so a sample the simulator has not refreshed yet changes nothing. After
    restart_speed() (stale encoders, schema_loop.py) the next sample starts a new window: a
    difference across the gap would be a speed of the counts the gap did not record. A sample
    of another counter (EncoderSample.counter_id: a restarted simulator's, counting from 0
    again) starts a new window too, and the odometry carries on from the old counter's last
    sample: a jump to the new counts would be travel that never happened, for the schema and
    for path integration alike.
    """

    def __init__(self, window_s: float = 0.004):
        self._window_ns = int(window_s * 1e9)
        self._samples: collections.deque[tuple[int, int, int]] = collections.deque()
        self._origin: tuple[int, int] | None = None
        self._counter_id: int | None = None
        self.left_mps = 0.0
        self.right_mps = 0.0
        self._restart = False

    def restart_speed(self) -> None:
        """Measure speeds from the next sample on (the odometry carries on)."""
        self._restart = True

    def update(self, left_counts: int, right_counts: int, sample_time_ns: int,
               counter_id: int = 0) -> None:
        if counter_id != self._counter_id:
            self._follow_counter(left_counts, right_counts, counter_id)
        samples = self._samples
        if samples and sample_time_ns <= samples[-1][2]:
            return
        if self._restart:
            samples.clear()
            self._restart = False
        samples.append((left_counts, right_counts, sample_time_ns))
        window_ns = self._window_ns
        while len(samples) > 2 and sample_time_ns - samples[1][2] >= window_ns:
            samples.popleft()
        oldest_left, oldest_right, oldest_ns = samples[0]
        span_s = (sample_time_ns - oldest_ns) * 1e-9
        if span_s > 0.0:
            self.left_mps = (left_counts - oldest_left) * _METRES_PER_COUNT / span_s
            self.right_mps = (right_counts - oldest_right) * _METRES_PER_COUNT / span_s

    def _follow_counter(self, left_counts: int, right_counts: int, counter_id: int) -> None:
        """The first sample, or one of a new counter: no travel from the old counter's last
        sample to it, and no speed across them."""
        samples = self._samples
        if self._origin is None:
            self._origin = (left_counts, right_counts)
        elif samples:
            last_left, last_right, _ = samples[-1]
            origin = self._origin
            self._origin = (origin[0] + left_counts - last_left,
                            origin[1] + right_counts - last_right)
        samples.clear()
        self._counter_id = counter_id

    @property
    def odometry(self) -> Odometry:
        """Forward travel (m) and rotation (rad) since the first sample."""
        samples, origin = self._samples, self._origin
        if not samples or origin is None:
            return Odometry(0.0, 0.0)
        left, right, _ = samples[-1]
        left_m = (left - origin[0]) * _METRES_PER_COUNT
        right_m = (right - origin[1]) * _METRES_PER_COUNT
        # Odometry(...) without the NamedTuple's Python-level __new__ (every tick)
        return tuple.__new__(Odometry, ((left_m + right_m) / 2.0,
                                        (right_m - left_m) / _WHEEL_TRACK_M))

    @property
    def forward_mps(self) -> float:
        return robot_speeds(self.left_mps, self.right_mps)[0]

    @property
    def rotation_radps(self) -> float:
        return robot_speeds(self.left_mps, self.right_mps)[1]


def robot_speeds(left_mps: float, right_mps: float) -> tuple[float, float]:
    """(forward m/s, rotation rad/s) of the robot for its wheel speeds (the inverse of
    wheel_targets)."""
    return (left_mps + right_mps) / 2.0, (right_mps - left_mps) / _WHEEL_TRACK_M


def wheel_targets(forward_mps: float, rotation_radps: float) -> tuple[float, float]:
    """(left, right) wheel speeds (m/s) for a robot velocity (m/s, rad/s)."""
    half = rotation_radps * _WHEEL_TRACK_M / 2.0
    return forward_mps - half, forward_mps + half


class Servo:
    """Both wheels' PI controllers: robot set-point + encoder speeds -> PWM pair."""

    def __init__(self, config: ServoConfig):
        self.left = WheelPi(config)
        self.right = WheelPi(config)

    def reset(self) -> None:
        self.left.reset()
        self.right.reset()

    def step(self, forward_mps: float, rotation_radps: float, left_measured_mps: float,
             right_measured_mps: float, dt_s: float) -> tuple[float, float]:
        left_target, right_target = wheel_targets(forward_mps, rotation_radps)
        return (self.left.step(left_target, left_measured_mps, dt_s),
                self.right.step(right_target, right_measured_mps, dt_s))
