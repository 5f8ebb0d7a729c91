"""The 1 kHz schema/servo thread: encoders in, active schema, PI servo, PWM out (no ROS).

Section 3: "The schema thread is processed at 1kHz along with the servo control subsystem." A
plain Python thread sleeping to absolute deadlines (roboroos_common.deadline: late ticks caught
up, stalls given up), not an rclpy timer (docs/robot.md has the measured difference). Each tick
uses the measured time since the last one, capped at max_dt_s, so a machine stall does not
become a lurch. The cognitive thread hands
schemas over through SchemaSlot; the loop never waits on it or on ROS.

The hardware is anything with read_encoders() -> EncoderSample and write_pwm(left, right,
write_time_ns): roboroos_common.hardware_interface.SharedHardwareBlock, InProcessBlock or
roboroos_common.hardware_topics.TopicRobotSide; the write time comes from clock_ns (the robot's
clock: time.time_ns in robot_node; the simulated clock in the arena, which calls tick() itself
instead of start()). connect() returns one, or raises while the
simulator has not made it yet; the loop retries every retry_s and sends nothing meanwhile.
Hardware that can be replaced under the robot (hardware_interface.ReattachingBlock: a simulator
that stopped cleanly and started again made a new file) has refresh(now_ns), which the loop
calls every tick (it looks at the file once a second) and whose changes it reports.

Stale encoders: the loop notes, on its own clock (the tick's now_ns), when the encoder sample
time last changed. Once that is more than servo_config.encoder_timeout_s ago (a stopped or hung
simulator, a lost topic, reads failing), every tick writes zero duty and resets the PI instead
of driving blind on the old counts (freshly stamped PWM would pass the simulator's own PWM
timeout); the schema is not stepped, and wheel speeds are measured afresh from the next sample.
The first fresh sample resumes normal ticks. Judging by the loop's clock, not the sample's
stamp, works whether or not the simulator's clock agrees with ours (topic backend on another
host; hardware_server.command_age_ns does the same on the simulator's side). LoopState reports
it (encoders_stale, stale_ticks, encoder_age_s); the node logs it.
"""
import collections
import math
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass

from roboroos_common import hardware_interface
from roboroos_common.deadline import DeadlinePacer

from . import schemas, servo
from .path_integration import PathIntegrator


class SchemaSlot:
    """A one-place mailbox from the cognitive thread to the 1 kHz thread (newest wins)."""

    def __init__(self):
        self._lock = threading.Lock()
        self._pending: schemas.Schema | None = None

    def put(self, schema: schemas.Schema) -> None:
        with self._lock:
            self._pending = schema

    def take(self) -> schemas.Schema | None:
        if self._pending is None:    # one atomic read: nothing to take (every tick but a few)
            return None
        with self._lock:
            pending, self._pending = self._pending, None
            return pending


@dataclass(frozen=True)
class LoopState:
    """What the 1 kHz thread last did, for status and the cognitive thread."""

    schema: schemas.Schema
    finished: bool
    set_point: schemas.SetPoint
    forward_mps: float
    rotation_radps: float
    tick_rate_hz: float
    attached: bool
    ticks: int
    encoders_stale: bool = False
    stale_ticks: int = 0            # ticks that wrote zero duty on stale encoders, since start
    encoder_age_s: float = math.inf  # since the encoder sample time last changed (s, loop clock)


class SchemaLoop:
    """Runs tick() at rate_hz in its own thread once start()ed."""

    def __init__(self, connect: Callable[[], object], runner: schemas.SchemaRunner,
                 servo_config: servo.ServoConfig, integrator: PathIntegrator,
                 rate_hz: float = 1000.0, max_dt_s: float = 0.05, retry_s: float = 0.2,
                 on_error: Callable[[str], None] | None = None,
                 on_motion: Callable[[float, float], None] | None = None,
                 on_tick: Callable[[int], None] | None = None,
                 clock_ns: Callable[[], int] = time.time_ns):
        self._connect = connect
        self._clock_ns = clock_ns
        self._hardware = None
        self._refresh = None              # the hardware's refresh(now_ns), if it has one
        self._runner = runner
        self._servo = servo.Servo(servo_config)
        self._encoder_timeout_ns = int(servo_config.encoder_timeout_s * 1e9)
        self._newest_sample_ns = 0        # newest encoder sample time seen (0: none yet)
        self._newest_seen_ns = 0          # the tick's now_ns when it was first seen
        self._stale_ticks = 0
        self._odometry = servo.WheelOdometry(servo_config.speed_window_s)
        self._integrator = integrator
        self._period_ns = int(1e9 / rate_hz)
        self._max_dt_s = max_dt_s
        self._retry_ns = int(retry_s * 1e9)
        self._on_error = on_error or (lambda message: None)
        self.on_motion = on_motion
        self._on_tick = on_tick
        self.slot = SchemaSlot()
        self._tick_times: collections.deque[int] = collections.deque()
        self._ticks = 0
        self.read_failures = 0
        self._last_tick_ns: int | None = None
        self._next_attach_ns = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        # what the newest LoopState is made of, one tuple stored at the end of every tick (a
        # single attribute store, atomic for the reading thread; LoopState is worked out when
        # read, not 1000 times a second): the runner's fields, the wheel speeds (m/s), the tick
        # window (count, span ns), attached, ticks, stale, stale ticks, and now_ns minus the
        # time the newest sample was first seen (None: no sample yet)
        self._state_fields = (runner.fields(), 0.0, 0.0, 1, 0, False, 0, False, 0, None)

    @property
    def state(self) -> LoopState:
        ((schema, forward_mps, rotation_radps, progress), left_mps, right_mps, tick_count,
         span_ns, attached, ticks, stale, stale_ticks, age_ns) = self._state_fields
        rate = (tick_count - 1) * 1e9 / span_ns if span_ns > 500_000_000 else 0.0
        return LoopState(
            schema, schemas.is_finished(schema, forward_mps, rotation_radps, progress),
            schemas.SetPoint(forward_mps, rotation_radps), *servo.robot_speeds(left_mps, right_mps),
            rate, attached, ticks, stale, stale_ticks,
            math.inf if age_ns is None else age_ns * 1e-9)

    def start(self) -> None:
        self._thread = threading.Thread(target=self._run, name='schema_loop', daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            if self._thread.is_alive():
                return                    # never two writers on one seqlocked block
        if self._hardware is not None:
            try:
                self._hardware.write_pwm(0.0, 0.0, self._clock_ns())
            except Exception:  # noqa: BLE001 - shutting down: the block may be gone already
                pass
            close = getattr(self._hardware, 'close', None)
            if close is not None:
                close()

    def _run(self) -> None:
        pacer = DeadlinePacer(self._period_ns * 1e-9)
        while not self._stop.is_set():
            try:
                self.tick(time.monotonic_ns())
            except Exception as error:  # noqa: BLE001 - the 1 kHz thread must never die
                self._on_error(f'schema loop tick failed: {type(error).__name__}: {error}')
            pacer.wait()

    def _attach(self, now_ns: int) -> bool:
        if self._hardware is not None:
            return True
        if now_ns < self._next_attach_ns:
            return False
        self._next_attach_ns = now_ns + self._retry_ns
        try:
            self._hardware = self._connect()
        except Exception as error:  # noqa: BLE001 - any failure: retry later, say why
            self._on_error(f'hardware not ready: {error}')
            return False
        self._refresh = getattr(self._hardware, 'refresh', None)
        return True

    def _follow(self, refresh, now_ns: int) -> None:
        """Let replaceable hardware detach from a replaced file or attach again."""
        try:
            change = refresh(now_ns)
        except hardware_interface.HardwareInterfaceError as error:
            self._on_error(f'hardware not ready: {error}')
            return
        if change == hardware_interface.Attachment.DETACHED:
            self._on_error('hardware block removed or recreated (the simulator restarted): '
                           'attaching again')

    def tick(self, now_ns: int) -> None:
        """One servo step at monotonic time now_ns (public for tests).

        Written for its cost (it runs 1000 times a second per robot, in robot_node and five to
        ten times per simulated millisecond in the arena): attributes bound to locals, nothing
        built that is not needed.
        """
        # the robot's clock read once a tick: the watchdog's time and the PWM's write time
        clock_now_ns = self._clock_ns()
        if self._on_tick is not None:
            self._on_tick(clock_now_ns)
        hardware = self._hardware
        if hardware is None:
            if not self._attach(now_ns):
                return
            hardware = self._hardware
        refresh = self._refresh
        if refresh is not None:
            self._follow(refresh, now_ns)
        last_tick_ns = self._last_tick_ns
        dt_s = 0.0 if last_tick_ns is None else (now_ns - last_tick_ns) * 1e-9
        self._last_tick_ns = now_ns
        if self._max_dt_s < dt_s:
            dt_s = self._max_dt_s
        try:
            left_counts, right_counts, sample_time_ns, counter_id = hardware.read_encoders()
        except hardware_interface.HardwareInterfaceError as error:
            # the writer was descheduled mid-write: keep the last PWM, try again next tick,
            # unless the reads have failed for longer than the encoder timeout
            self.read_failures += 1
            self._on_error(f'encoder read failed ({self.read_failures} so far): {error}')
            if self._stale(now_ns):
                self._stop_driving()
            return
        if sample_time_ns != self._newest_sample_ns:
            self._newest_sample_ns = sample_time_ns
            self._newest_seen_ns = now_ns
        stale = self._stale(now_ns)
        wheels = self._odometry
        if sample_time_ns > 0:
            wheels.update(left_counts, right_counts, sample_time_ns, counter_id)
        odometry = wheels.odometry
        runner = self._runner
        pending = self.slot.take()
        if pending is not None:
            try:
                runner.switch(pending, odometry)
            except ValueError as error:
                self._on_error(f'schema refused: {error}')
        if sample_time_ns == 0 or dt_s <= 0.0:
            hardware.write_pwm(0.0, 0.0, clock_now_ns)  # no encoders yet: do not drive
        elif stale:
            self._stop_driving()
        else:
            forward_mps, rotation_radps = runner.step(dt_s, odometry)
            left, right = self._servo.step(forward_mps, rotation_radps, wheels.left_mps,
                                           wheels.right_mps, dt_s)
            hardware.write_pwm(left, right, clock_now_ns)
            forward_m, rotation_rad = odometry
            self._integrator.record(sample_time_ns, forward_m, rotation_rad)
            on_motion = self.on_motion        # one read: another thread may replace it
            if on_motion is not None:
                on_motion(sample_time_ns * 1e-9, rotation_rad)
        self._ticks += 1
        times = self._tick_times
        times.append(now_ns)
        while now_ns - times[0] > 1_000_000_000:
            times.popleft()
        self._state_fields = (runner.fields(), wheels.left_mps, wheels.right_mps, len(times),
                              now_ns - times[0], True, self._ticks, stale, self._stale_ticks,
                              now_ns - self._newest_seen_ns if self._newest_sample_ns else None)

    def _stale(self, now_ns: int) -> bool:
        """An encoder sample has been seen, and its time has not changed for the timeout."""
        return (self._newest_sample_ns != 0
                and now_ns - self._newest_seen_ns > self._encoder_timeout_ns)

    def _stop_driving(self) -> None:
        """Zero duty, a fresh PI (no integral wound up while the wheels were not measured) and a
        fresh speed window (no speed across the gap)."""
        self._stale_ticks += 1
        self._servo.reset()
        self._odometry.restart_speed()
        self._hardware.write_pwm(0.0, 0.0, self._clock_ns())
