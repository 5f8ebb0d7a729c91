"""The shared-memory hardware backend between two processes: PWM one way, encoder counts back."""
import multiprocessing
import time

import pytest

from roboroos_common import hardware_interface
from roboroos_common.vocabulary import Team
from roboroos_sim import world


def robot_process(name, directory, rounds, results):
    """The robot side: read counts, answer with a PWM that encodes them, as a servo loop would."""
    block = hardware_interface.SharedHardwareBlock(name, create=False, directory=directory)
    seen = []
    deadline = time.monotonic() + 20.0
    while len(seen) < rounds and time.monotonic() < deadline:
        sample = block.read_encoders()
        if sample.sample_time_ns and (not seen or sample.sample_time_ns != seen[-1][2]):
            seen.append((sample.left_counts, sample.right_counts, sample.sample_time_ns))
            block.write_pwm(sample.left_counts / 1000.0, -sample.right_counts / 1000.0,
                            sample.sample_time_ns + 1)
        time.sleep(0.0005)
    results.put(seen)
    block.close()


def test_pwm_and_counts_cross_processes(tmp_path):
    name = hardware_interface.block_name('unittest', 'ours', 3)
    sim_side = hardware_interface.SharedHardwareBlock(name, create=True, directory=str(tmp_path))
    context = multiprocessing.get_context('spawn')
    results = context.Queue()
    robot = context.Process(target=robot_process, args=(name, str(tmp_path), 5, results))
    robot.start()
    try:
        sent = []
        for step in range(1, 6):
            sample = hardware_interface.EncoderSample(100 * step, 200 * step, 10_000 + step)
            sim_side.write_encoders(sample)
            sent.append((sample.left_counts, sample.right_counts, sample.sample_time_ns))
            deadline = time.monotonic() + 10.0
            while sim_side.read_pwm().write_time_ns != sample.sample_time_ns + 1:
                assert time.monotonic() < deadline, f'no answer to sample {step}'
                time.sleep(0.0005)
            command = sim_side.read_pwm()
            assert command.left_pwm == pytest.approx(0.1 * step)
            assert command.right_pwm == pytest.approx(-0.2 * step)
        assert results.get(timeout=10.0) == sent
    finally:
        robot.join(timeout=10.0)
        if robot.is_alive():
            robot.terminate()
        sim_side.close()


def test_world_counts_go_through_the_block(tmp_path):
    """What sim_node does each step: PWM from the block into the world, counts back out."""
    name = hardware_interface.block_name('unittest', 'theirs', 2)
    sim_side = hardware_interface.SharedHardwareBlock(name, create=True, directory=str(tmp_path))
    robot_side = hardware_interface.SharedHardwareBlock(name, create=False,
                                                        directory=str(tmp_path))
    try:
        w = world.World()
        robot_side.write_pwm(0.5, 0.5, 1)
        for step in range(300):
            command = sim_side.read_pwm()
            w.set_pwm(Team.THEIRS, 2, command.left_pwm, command.right_pwm)
            w.step(0.001)
            left, right = w.encoder_counts(Team.THEIRS, 2)
            sim_side.write_encoders(hardware_interface.EncoderSample(left, right, step))
        sample = robot_side.read_encoders()
        assert sample.sample_time_ns == 299
        assert sample.left_counts > 1000 and sample.right_counts > 1000
        assert (sample.left_counts, sample.right_counts) == w.encoder_counts(Team.THEIRS, 2)
    finally:
        robot_side.close()
        sim_side.close()
