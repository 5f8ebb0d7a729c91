"""The simulator's hardware server: fresh PWM drives, stale or missing PWM stops, counts go out."""
import contextlib
import struct

from roboroos_common import hardware_interface
from roboroos_common.vocabulary import Team
from roboroos_sim import hardware_server, world

TIMEOUT_S = 0.1
NOW_NS = 1_800_000_000_000_000_000


class FakeTopicSide:
    """Stands in for hardware_topics.TopicSimSide: a command plus its local receive time."""

    def __init__(self, command, last_receive_ns):
        self.command = command
        self.last_receive_ns = last_receive_ns
        self.samples = []

    def read_pwm(self):
        return self.command

    def write_encoders(self, sample):
        self.samples.append(sample)


def make_blocks(tmp_path, keys):
    return {key: hardware_interface.SharedHardwareBlock(
        hardware_interface.block_name('srv', key[0].label, key[1]), create=True,
        directory=str(tmp_path))
        for key in keys}


def test_fresh_commands_drive_and_stale_or_missing_ones_stop(tmp_path):
    keys = [(Team.OURS, 1), (Team.OURS, 2), (Team.THEIRS, 3)]
    blocks = make_blocks(tmp_path, keys)
    try:
        w = world.World()
        server = hardware_server.HardwareServer(w, blocks, TIMEOUT_S)
        blocks[(Team.OURS, 1)].write_pwm(0.5, 0.4, NOW_NS - 50_000_000)      # 50 ms old: fresh
        blocks[(Team.OURS, 2)].write_pwm(0.5, 0.4, NOW_NS - 150_000_000)     # 150 ms old: stale
        server.read_commands(NOW_NS, 0)                                    # theirs 3: never
        states = {key: w.robot_state(*key) for key in keys}
        assert (states[(Team.OURS, 1)].left_pwm, states[(Team.OURS, 1)].right_pwm) == (0.5, 0.4)
        assert (states[(Team.OURS, 2)].left_pwm, states[(Team.OURS, 2)].right_pwm) == (0.0, 0.0)
        assert (states[(Team.THEIRS, 3)].left_pwm, states[(Team.THEIRS, 3)].right_pwm) == (0.0, 0.0)
        assert set(server.stale_robots) == {(Team.OURS, 2), (Team.THEIRS, 3)}
    finally:
        for block in blocks.values():
            block.close()


@contextlib.contextmanager
def served_robot(tmp_path, robot_id: int):
    """(world, server, the robot's side of its block) for one robot of ours, closed after."""
    blocks = make_blocks(tmp_path, [(Team.OURS, robot_id)])
    robot = hardware_interface.SharedHardwareBlock(
        hardware_interface.block_name('srv', 'ours', robot_id), create=False,
        directory=str(tmp_path))
    try:
        w = world.World()
        yield w, hardware_server.HardwareServer(w, blocks, TIMEOUT_S), robot
    finally:
        robot.close()
        for block in blocks.values():
            block.close()


def test_a_command_never_read_whole_stops_the_robot_and_the_server_carries_on(tmp_path):
    """A writer descheduled mid-write at the simulator's first reads: no command yet, stopped;
    once it finishes, its command drives (the physics thread must not die of it)."""
    with served_robot(tmp_path, 1) as (w, server, robot):
        robot.write_pwm(0.5, 0.4, NOW_NS)
        at = hardware_interface._PWM_OFFSET          # the PWM record's sequence counter
        (sequence,) = struct.unpack_from('<Q', robot._map, at)
        struct.pack_into('<Q', robot._map, at, sequence + 1)      # odd: a write in progress
        server.read_commands(NOW_NS, 0)
        state = w.robot_state(Team.OURS, 1)
        assert (state.left_pwm, state.right_pwm) == (0.0, 0.0)
        assert server.stale_robots == ((Team.OURS, 1),)
        struct.pack_into('<Q', robot._map, at, sequence + 2)      # the write finished
        server.read_commands(NOW_NS, 0)
        state = w.robot_state(Team.OURS, 1)
        assert (state.left_pwm, state.right_pwm) == (0.5, 0.4)
        assert server.stale_robots == ()


def test_encoder_counts_go_out_with_the_sample_time(tmp_path):
    with served_robot(tmp_path, 3) as (w, server, robot):
        for step in range(200):
            robot.write_pwm(0.6, 0.3, NOW_NS + step * 1_000_000)
            server.read_commands(NOW_NS + step * 1_000_000, 0)
            w.step(0.001)
            server.write_encoders(NOW_NS + (step + 1) * 1_000_000)
        sample = robot.read_encoders()
        assert sample.sample_time_ns == NOW_NS + 200 * 1_000_000
        assert (sample.left_counts, sample.right_counts) == w.encoder_counts(Team.OURS, 3)
        assert sample.left_counts > sample.right_counts > 0


def test_topic_commands_age_by_receive_time_not_the_remote_clock():
    w = world.World()
    remote_clock_far_off = hardware_interface.PwmCommand(0.7, 0.7, 5)
    fresh = FakeTopicSide(remote_clock_far_off, last_receive_ns=10_000_000_000)
    never = FakeTopicSide(hardware_interface.PwmCommand(0.7, 0.7, 5), last_receive_ns=0)
    server = hardware_server.HardwareServer(w, {(Team.OURS, 1): fresh, (Team.OURS, 2): never},
                                            TIMEOUT_S)
    server.read_commands(NOW_NS, 10_050_000_000)
    assert w.robot_state(Team.OURS, 1).left_pwm == 0.7
    assert w.robot_state(Team.OURS, 2).left_pwm == 0.0
    server.read_commands(NOW_NS, 10_200_000_000)           # 200 ms since it arrived
    assert w.robot_state(Team.OURS, 1).left_pwm == 0.0
    server.write_encoders(123)
    assert fresh.samples[-1] == hardware_interface.EncoderSample(0, 0, 123)


def test_only_the_encoder_readers_get_samples_but_every_robot_is_driven():
    w = world.World()
    command = hardware_interface.PwmCommand(0.5, 0.5, 5)
    ours, theirs = FakeTopicSide(command, 1), FakeTopicSide(command, 1)
    server = hardware_server.HardwareServer(w, {(Team.OURS, 1): ours, (Team.THEIRS, 1): theirs},
                                            TIMEOUT_S, encoder_readers={(Team.OURS, 1)})
    server.read_commands(0, 2)
    server.write_encoders(7)
    assert [s.sample_time_ns for s in ours.samples] == [7] and theirs.samples == []
    assert w.robot_state(Team.THEIRS, 1).left_pwm == 0.5       # its PWM still applied
