"""The shared-memory hardware block: a writer descheduled mid-write, a simulator restarted."""
import multiprocessing
import struct
import time

import pytest

from roboroos_common import hardware_interface
from roboroos_common.hardware_interface import (
    Attachment,
    EncoderSample,
    HardwareInterfaceError,
    PwmCommand,
    ReattachingBlock,
    SharedHardwareBlock,
)

# where each record (its sequence counter first) starts in the block (the module's layout)
ENCODER_AT, PWM_AT = hardware_interface._ENCODER_OFFSET, hardware_interface._PWM_OFFSET


@pytest.fixture
def blocks(tmp_path):
    sim = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    robot = SharedHardwareBlock('robot', create=False, directory=str(tmp_path))
    yield sim, robot
    robot.close()
    sim.close()


def stall_mid_write(block: SharedHardwareBlock, offset: int) -> None:
    """Leave a record as a writer paused between its two sequence increments would."""
    (sequence,) = struct.unpack_from('<Q', block._map, offset)
    struct.pack_into('<Q', block._map, offset, sequence + 1)
    struct.pack_into('<q', block._map, offset + 8, 999_999)   # half of a new record


def resume_write(block: SharedHardwareBlock, offset: int) -> None:
    """The paused writer finishes: its last step makes the sequence even again."""
    (sequence,) = struct.unpack_from('<Q', block._map, offset)
    struct.pack_into('<Q', block._map, offset, sequence + 1)


def test_a_stalled_writer_gives_the_last_complete_record(blocks):
    sim, robot = blocks
    sim.write_encoders(EncoderSample(10, 20, 1_000))
    assert robot.read_encoders() == EncoderSample(10, 20, 1_000)
    stall_mid_write(sim, ENCODER_AT)
    assert robot.read_encoders() == EncoderSample(10, 20, 1_000)
    resume_write(sim, ENCODER_AT)
    sim.write_encoders(EncoderSample(11, 21, 2_000))
    assert robot.read_encoders() == EncoderSample(11, 21, 2_000)


def test_pwm_direction_too_and_nan_is_stopped(blocks):
    sim, robot = blocks
    robot.write_pwm(0.25, float('nan'), 5)
    assert sim.read_pwm().left_pwm == 0.25 and sim.read_pwm().right_pwm == 0.0
    stall_mid_write(robot, PWM_AT)
    assert sim.read_pwm().write_time_ns == 5
    resume_write(robot, PWM_AT)
    robot.write_pwm(2.0, -3.0, 6)
    command = sim.read_pwm()
    assert (command.left_pwm, command.right_pwm, command.write_time_ns) == (1.0, -1.0, 6)


def test_a_block_never_read_completely_is_an_error(tmp_path):
    sim = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    robot = SharedHardwareBlock('robot', create=False, directory=str(tmp_path))
    try:
        stall_mid_write(sim, ENCODER_AT)
        with pytest.raises(HardwareInterfaceError, match='no complete record'):
            robot.read_encoders()
    finally:
        robot.close()
        sim.close()


def test_attaching_before_the_simulator_created_the_block_says_so(tmp_path):
    with pytest.raises(HardwareInterfaceError, match='is the simulator running'):
        SharedHardwareBlock('absent', create=False, directory=str(tmp_path))


def test_a_writer_killed_mid_write_does_not_wedge_the_block(blocks, tmp_path):
    sim, robot = blocks
    robot.write_pwm(0.1, 0.1, 1)
    stall_mid_write(robot, PWM_AT)        # and it never resumes: the node was SIGKILLed
    restarted = SharedHardwareBlock('robot', create=False, directory=str(tmp_path))
    try:
        restarted.write_pwm(0.5, -0.5, 2)
        assert sim.read_pwm().write_time_ns == 2
    finally:
        restarted.close()


def test_replaced_notices_a_removed_or_recreated_file(tmp_path):
    sim = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    robot = SharedHardwareBlock('robot', create=False, directory=str(tmp_path))
    try:
        assert not robot.replaced()
        sim.close()                                   # the simulator stops: file removed
        assert robot.replaced()
        sim = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
        assert robot.replaced()                       # restarted: a new file of the same name
    finally:
        robot.close()
        sim.close()


SECOND_NS = 1_000_000_000


def test_reattaching_block_waits_for_the_simulator_and_follows_its_restart(tmp_path):
    robot = ReattachingBlock('robot', check_s=1.0, directory=str(tmp_path))
    with pytest.raises(HardwareInterfaceError, match='is the simulator running'):
        robot.refresh(0)
    robot.write_pwm(0.5, 0.5, 1)                      # detached: nowhere to write, no error
    with pytest.raises(HardwareInterfaceError, match='not attached'):
        robot.read_encoders()
    sim = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    assert robot.refresh(SECOND_NS // 2) is None      # the next look is a second after the last
    assert robot.refresh(SECOND_NS) == Attachment.ATTACHED and robot.attached
    robot.write_pwm(0.25, -0.25, 2)
    assert sim.read_pwm() == PwmCommand(0.25, -0.25, 2)
    assert robot.refresh(2 * SECOND_NS) is None       # same file: nothing to do
    sim.close()
    restarted = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    try:
        assert robot.refresh(3 * SECOND_NS) == Attachment.DETACHED and not robot.attached
        assert robot.refresh(3 * SECOND_NS + 1) == Attachment.ATTACHED   # at once, not 1 s later
        restarted.write_encoders(EncoderSample(7, 8, 9))
        assert robot.read_encoders() == EncoderSample(7, 8, 9)
        robot.write_pwm(0.1, 0.2, 3)
        assert restarted.read_pwm() == PwmCommand(0.1, 0.2, 3)
    finally:
        robot.close()
        restarted.close()


def _hammer(directory: str, run_s: float) -> None:
    """A robot's loop on the block for run_s (in a process of its own: SIGBUS kills it)."""
    robot = SharedHardwareBlock('robot', create=False, directory=directory)
    end_s = time.monotonic() + run_s
    while time.monotonic() < end_s:
        robot.read_encoders()
        robot.write_pwm(0.1, 0.1, time.time_ns())


def test_a_simulator_restarted_after_a_kill_clears_the_block_under_a_reading_robot(tmp_path):
    killed = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
    killed.write_encoders(EncoderSample(10, 20, 1_000))   # a killed simulator leaves its file
    robot = multiprocessing.get_context('fork').Process(target=_hammer,
                                                        args=(str(tmp_path), 2.0))
    robot.start()
    try:
        time.sleep(0.3)
        created = 0
        while robot.is_alive() and created < 500:       # opened O_TRUNC: SIGBUS in 2-11
            restarted = SharedHardwareBlock('robot', create=True, directory=str(tmp_path))
            restarted._map.close()                      # not close(): the file stays
            created += 1
    finally:
        robot.join(timeout=10.0)
    assert robot.exitcode == 0, f'the robot died (exit {robot.exitcode}) after {created} creations'
    assert created == 500
    assert killed.read_encoders() == EncoderSample(0, 0, 0)   # the same file, cleared
    killed.close()
