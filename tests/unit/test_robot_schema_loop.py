"""SchemaLoop (the 1 kHz thread's body) with fake hardware: hand-over, start-up, bad reads,
the motion observer."""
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
