"""SchemaLoop (the 1 kHz thread's body) with fake hardware: hand-over, start-up, bad reads,
the motion observer, stale encoders."""
import pytest

from roboroos_common import robot_hardware
from roboroos_common.hardware_interface import EncoderSample, HardwareInterfaceError
from roboroos_robot import schemas, servo
from roboroos_robot.path_integration import PathIntegrator
from roboroos_robot.schema_loop import SchemaLoop, SchemaSlot


class FakeHardware:
    def __init__(self):
        self.sample = EncoderSample(0, 0, 0)
        self.writes = []
        self.fail_reads = 0

    def read_encoders(self):
        if self.fail_reads:
            self.fail_reads -= 1
            raise HardwareInterfaceError('writer never finished')
        return self.sample

    def write_pwm(self, left, right, write_time_ns):
        self.writes.append((left, right))


def make_loop(hardware, connect=None, errors=None):
    return SchemaLoop(connect or (lambda: hardware),
                      schemas.SchemaRunner(schemas.RunnerLimits()), servo.ServoConfig(),
                      PathIntegrator(), on_error=(errors.append if errors is not None else None))


def test_slot_keeps_only_the_newest_schema():
    slot = SchemaSlot()
    assert slot.take() is None
    slot.put(schemas.traverse(1.0, 1.0, 1.0))
    slot.put(schemas.align(1.0, 1.0, 1.0))
    assert slot.take().kind == schemas.SchemaKind.ALIGN
    assert slot.take() is None


def test_no_drive_before_the_first_encoder_sample():
    hardware = FakeHardware()
    loop = make_loop(hardware)
    loop.slot.put(schemas.traverse(1.0, 1.0, 2.0))
    for tick in range(5):
        loop.tick(tick * 1_000_000)
    assert hardware.writes and all(w == (0.0, 0.0) for w in hardware.writes)


def test_handed_over_schema_drives_the_wheels_forward():
    hardware = FakeHardware()
    loop = make_loop(hardware)
    loop.slot.put(schemas.traverse(1.0, 1.0, 2.0))
    for tick in range(1, 50):
        hardware.sample = EncoderSample(0, 0, tick * 1_000_000)
        loop.tick(tick * 1_000_000)
    left, right = hardware.writes[-1]
    assert left > 0.0 and right == pytest.approx(left)
    assert loop.state.schema.kind == schemas.SchemaKind.TRAVERSE
    assert loop.state.set_point.forward_mps > 0.0


def test_failed_reads_and_missing_hardware_are_survived():
    hardware = FakeHardware()
    errors = []
    attempts = []

    def connect():
        attempts.append(1)
        if len(attempts) < 2:
            raise FileNotFoundError('no block yet')
        return hardware

    loop = make_loop(hardware, connect, errors)
    loop.tick(0)                                   # not there yet
    assert not hardware.writes and 'not ready' in errors[0]
    loop.tick(300_000_000)                         # retry after retry_s: attached
    hardware.fail_reads = 2
    loop.tick(301_000_000)
    loop.tick(302_000_000)
    assert loop.read_failures == 2
    hardware.sample = EncoderSample(0, 0, 303_000_000)
    loop.tick(303_000_000)
    assert hardware.writes                         # carries on after the failures


def test_motion_observer_gets_encoder_time_and_cumulative_rotation():
    hardware = FakeHardware()
    loop = make_loop(hardware)
    seen = []
    loop.tick(1_000_000)                             # no encoder sample yet: nothing to see
    loop.on_motion = lambda time_s, rotation_rad: seen.append((time_s, rotation_rad))
    counts = int(0.1 / robot_hardware.METRES_PER_COUNT)     # right wheel 0.1 m, left still
    for tick in range(2, 6):
        hardware.sample = EncoderSample(0, counts * (tick - 1), 5_000_000_000 + tick * 1_000_000)
        loop.tick(tick * 1_000_000)
    assert [t for t, _ in seen] == pytest.approx([5.002, 5.003, 5.004, 5.005])
    track_m = robot_hardware.WHEEL_TRACK_M
    assert seen[-1][1] == pytest.approx(0.3 / track_m, rel=0.01)
    loop.on_motion = None
    loop.tick(7_000_000)
    assert len(seen) == 4


class MotorHardware(FakeHardware):
    """FakeHardware with first-order wheels (test_servo.MotorWheel's model) and a sample clock
    that stop() freezes (a stopped simulator) and resume() restarts."""

    def __init__(self):
        super().__init__()
        self.tau_s = robot_hardware.FIELD_TOP_SPEED_MPS / robot_hardware.FIELD_MAX_ACCEL_MPS2
        self.speed_mps = [0.0, 0.0]
        self.position_m = [0.0, 0.0]
        self.frozen = False

    def advance(self, now_ns, dt_s=0.001):
        if self.frozen:
            return
        pwm = self.writes[-1] if self.writes else (0.0, 0.0)
        for wheel in (0, 1):
            drive = pwm[wheel] * robot_hardware.FIELD_TOP_SPEED_MPS
            self.speed_mps[wheel] += (drive - self.speed_mps[wheel]) / self.tau_s * dt_s
            self.position_m[wheel] += self.speed_mps[wheel] * dt_s
        per = robot_hardware.METRES_PER_COUNT
        self.sample = EncoderSample(int(self.position_m[0] / per), int(self.position_m[1] / per),
                                    now_ns)


TIMEOUT_MS = round(servo.ServoConfig().encoder_timeout_s * 1000)


def run_with_frozen_encoders(freeze_ms, thaw_ms, end_ms):
    """A 1 m/s Traverse over 1 kHz ticks; the sample clock stands still in [freeze, thaw) ms.

    Returns the loop and [(tick ms, left, right, stale)] per tick.
    """
    hardware = MotorHardware()
    loop = SchemaLoop(lambda: hardware, schemas.SchemaRunner(schemas.RunnerLimits()),
                      servo.ServoConfig(), PathIntegrator())
    loop.slot.put(schemas.traverse(10.0, 1.0, 2.0))
    trace = []
    for ms in range(1, end_ms):
        hardware.frozen = freeze_ms <= ms < thaw_ms
        now_ns = 1_000_000_000 + ms * 1_000_000
        hardware.advance(now_ns)
        loop.tick(now_ns)
        left, right = hardware.writes[-1]
        trace.append((ms, left, right, loop.state.encoders_stale))
    return loop, trace


def test_stale_encoders_stop_the_wheels_within_the_timeout():
    """Section 3's servo uses the encoder feedback: without fresh feedback it must not drive."""
    loop, trace = run_with_frozen_encoders(freeze_ms=500, thaw_ms=3500, end_ms=3600)
    driving = [(left, right) for ms, left, right, _ in trace if ms < 500]
    assert driving[-1][0] > 0.1                              # cruising before the stop
    frozen = [(ms, left, right, stale) for ms, left, right, stale in trace
              if 500 <= ms < 3500]
    # zero duty from the timeout after the last fresh sample (at 499 ms) until the next one
    assert all(left == 0.0 and right == 0.0 and stale
               for ms, left, right, stale in frozen if ms > 499 + TIMEOUT_MS)
    assert all(not stale for ms, _, _, stale in frozen if ms <= 499 + TIMEOUT_MS)
    # and nothing saturates while blind (before the fix: +/-1.0 for the whole 3 s)
    assert all(abs(left) < 1.0 and abs(right) < 1.0 for _, left, right, _ in frozen)
    assert loop.state.stale_ticks == 3499 - (500 + TIMEOUT_MS) + 1


def test_driving_resumes_without_a_wound_up_integral_when_fresh_samples_return():
    loop, trace = run_with_frozen_encoders(freeze_ms=500, thaw_ms=3500, end_ms=4500)
    after = [(left, right, stale) for ms, left, right, stale in trace if ms >= 3500]
    assert not any(stale for _, _, stale in after)
    assert not loop.state.encoders_stale and loop.state.encoder_age_s < 0.002
    assert after[0][0] > 0.0                                  # drives on the first fresh tick
    # the stopped simulator kept the wheels at ~1 m/s: the reset PI takes over without a lurch
    # and cruises at the schema's 1 m/s (duty about 1 / top speed)
    assert max(max(abs(left), abs(right)) for left, right, _ in after) < 0.5
    assert after[-1][0] == pytest.approx(1.0 / robot_hardware.FIELD_TOP_SPEED_MPS, abs=0.03)
    assert loop.state.forward_mps == pytest.approx(1.0, abs=0.02)


def test_a_sample_clock_that_keeps_moving_is_never_stale():
    loop, trace = run_with_frozen_encoders(freeze_ms=10_000, thaw_ms=10_000, end_ms=1000)
    assert loop.state.stale_ticks == 0 and not any(stale for *_, stale in trace)


def test_topic_rate_samples_are_fresh_and_reads_failing_past_the_timeout_stop_the_wheels():
    """The topic backend refreshes the sample every 10 ms (100 Hz): within the default timeout.
    Reads that keep failing for longer than the timeout stop the wheels too."""
    hardware = FakeHardware()
    loop = make_loop(hardware)
    loop.slot.put(schemas.traverse(10.0, 1.0, 2.0))
    for ms in range(1, 300):
        if ms % 10 == 1:
            hardware.sample = EncoderSample(0, 0, ms * 1_000_000)
        loop.tick(ms * 1_000_000)
        assert not loop.state.encoders_stale
    assert hardware.writes[-1][0] > 0.0
    hardware.fail_reads = 1000
    for ms in range(300, 300 + 2 * TIMEOUT_MS):
        loop.tick(ms * 1_000_000)
    assert hardware.writes[-1] == (0.0, 0.0)


def test_a_killed_simulators_successor_counting_in_the_same_file_is_no_turn(tmp_path):
    """kill -9 leaves the file: the next simulator clears it in place (the robot keeps its map)
    and counts from 0 under its own counter id, which alone tells the robot."""
    from roboroos_common.hardware_interface import SharedHardwareBlock
    killed = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    robot_side = SharedHardwareBlock('robot', create=False, directory=str(tmp_path))
    rotations = []
    loop = make_loop(robot_side)
    loop.on_motion = lambda _time_s, rotation_rad: rotations.append(rotation_rad)
    killed.write_encoders(EncoderSample(0, 0, 1_000_000, 21))
    loop.tick(1_000_000)
    killed.write_encoders(EncoderSample(-3000, 3000, 2_000_000, 21))
    loop.tick(2_000_000)
    turned_rad = rotations[-1]
    assert turned_rad > 1.0
    successor = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    try:
        for ms in range(3, 6):
            successor.write_encoders(EncoderSample(0, 0, ms * 1_000_000, 22))
            loop.tick(ms * 1_000_000)
        assert rotations[-1] == pytest.approx(turned_rad)
    finally:
        successor.close()
        robot_side.close()


def test_a_block_the_simulator_made_anew_is_attached_again(tmp_path):
    """A simulator that stopped cleanly removed its file and its restart made a new one: the
    loop follows it (ReattachingBlock, as robot_node connects) instead of driving a dead file."""
    from roboroos_common.hardware_interface import ReattachingBlock, SharedHardwareBlock
    sim = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))

    def connect():
        block = ReattachingBlock('robot', directory=str(tmp_path))
        block.refresh(0)
        return block
    errors = []
    loop = make_loop(None, connect=connect, errors=errors)
    rotations = []
    loop.on_motion = lambda _time_s, rotation_rad: rotations.append(rotation_rad)
    loop.tick(0)
    sim.write_encoders(EncoderSample(0, 0, 1, 11))
    loop.tick(1_000_000)
    assert sim.read_pwm().write_time_ns > 0                  # the loop writes to the block
    sim.write_encoders(EncoderSample(-3000, 3000, 2, 11))    # turned on the spot
    loop.tick(2_000_000)
    assert rotations[-1] > 1.0
    sim.close()                                              # clean stop: the file is removed
    restarted = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    try:
        loop.tick(500_000_000)                               # the next look is 1 s after the last
        assert restarted.read_pwm().write_time_ns == 0
        loop.tick(1_000_000_000)
        assert any('attaching again' in error for error in errors)
        turned_rad = rotations[-1]
        restarted.write_encoders(EncoderSample(0, 0, 3, 12))  # its own counter, from 0
        loop.tick(1_001_000_000)
        restarted.write_encoders(EncoderSample(0, 0, 4, 12))
        loop.tick(1_002_000_000)
        assert restarted.read_pwm().write_time_ns > 0        # writing to the new file now
        # the new counter's counts start at 0: the odometry carries on, no turn back to 0
        assert rotations[-1] == pytest.approx(turned_rad)
    finally:
        restarted.close()
