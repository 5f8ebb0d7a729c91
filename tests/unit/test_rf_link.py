"""RF link: delay and loss statistics, ordering, frame-age estimate, packet assembly and codec.

Tolerances come from the sample size: a mean of N draws has standard error sigma / sqrt(N), a
proportion p has sqrt(p (1 - p) / N); every check allows 4-5 standard errors, and the seeds are
fixed so the tests are repeatable (the chance of a false failure for a new seed is < 1e-4).
"""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_maps import rf_codec
from roboroos_maps.planner import Command
from roboroos_maps.rf_link import ChannelConfig, PacketAssembler, RfChannel
from roboroos_maps.world import make_world

N = 20000


@pytest.mark.parametrize('distribution', ['gamma', 'normal'])
def test_delay_mean_and_jitter_match_the_parameters(distribution):
    mean, jitter = 0.08, 0.01
    channel = RfChannel(ChannelConfig(delay_mean_s=mean, delay_jitter_s=jitter,
                                      jitter_distribution=distribution, seed=1))
    delays = np.array([channel.sample_delay_s() for _ in range(N)])
    assert np.all(delays >= 0.0)
    assert abs(delays.mean() - mean) < 4.0 * jitter / math.sqrt(N)
    # Standard error of a sample standard deviation ~ sigma / sqrt(2 N) (near-normal shapes).
    assert abs(delays.std(ddof=1) - jitter) < 5.0 * jitter / math.sqrt(2 * N)


def test_gamma_delay_is_right_skewed_and_normal_is_symmetric():
    def skew(distribution):
        channel = RfChannel(ChannelConfig(delay_mean_s=0.03, delay_jitter_s=0.015,
                                          jitter_distribution=distribution, seed=2))
        d = np.array([channel.sample_delay_s() for _ in range(N)])
        return float(np.mean((d - d.mean()) ** 3) / d.std() ** 3)
    # gamma skewness = 2 / sqrt(k) = 2 * jitter / mean = 1.0
    assert skew('gamma') == pytest.approx(1.0, abs=0.15)
    assert abs(skew('normal')) < 0.3   # truncation at 0 (2 sigma) adds a little skew


def test_zero_jitter_gives_constant_delay():
    channel = RfChannel(ChannelConfig(delay_mean_s=0.05, delay_jitter_s=0.0))
    assert {channel.sample_delay_s() for _ in range(10)} == {0.05}


def test_loss_rates_match_broadcast_and_receiver_parameters():
    p_broadcast, p_receiver, receivers = 0.2, 0.1, 5
    channel = RfChannel(ChannelConfig(broadcast_loss_ratio=p_broadcast,
                                      receiver_loss_ratio=p_receiver, seed=3))
    got = np.zeros((N, receivers), dtype=bool)
    lost = np.zeros(N, dtype=bool)
    for i in range(N):
        transmission = channel.transmit(i * 0.04)
        lost[i] = transmission.broadcast_lost
        got[i, list(transmission.receivers)] = True
        assert not (transmission.broadcast_lost and transmission.receivers)

    def tolerance(p, n):
        return 4.0 * math.sqrt(p * (1.0 - p) / n)

    assert abs(lost.mean() - p_broadcast) < tolerance(p_broadcast, N)
    heard = got[~lost]
    n_heard = len(heard)
    for receiver in range(receivers):
        miss = 1.0 - heard[:, receiver].mean()
        assert abs(miss - p_receiver) < tolerance(p_receiver, n_heard)
        overall = got[:, receiver].mean()
        expected = (1 - p_broadcast) * (1 - p_receiver)
        assert abs(overall - expected) < tolerance(expected, N)
    # Receiver losses are independent: both 0 and 1 miss with probability p_r^2.
    both = np.mean(~heard[:, 0] & ~heard[:, 1])
    assert abs(both - p_receiver ** 2) < tolerance(p_receiver ** 2, n_heard)


def test_channel_is_reproducible_from_its_seed():
    def run(seed):
        channel = RfChannel(ChannelConfig(delay_jitter_s=0.02, broadcast_loss_ratio=0.1,
                                          receiver_loss_ratio=0.1, seed=seed))
        return [channel.transmit(i * 0.04) for i in range(200)]
    assert run(4) == run(4)
    assert run(4) != run(5)


def test_in_order_delivery_never_overtakes_and_out_of_order_can():
    def deliveries(in_order):
        channel = RfChannel(ChannelConfig(delay_mean_s=0.08, delay_jitter_s=0.04,
                                          in_order=in_order, seed=6))
        return np.array([channel.transmit(i * 0.04).deliver_time_s for i in range(2000)])
    ordered = deliveries(True)
    assert np.all(np.diff(ordered) >= 0.0)
    assert np.any(np.diff(deliveries(False)) < 0.0)
    sends = np.arange(2000) * 0.04
    assert np.all(ordered >= sends)


def test_bad_channel_parameters_are_refused():
    errors = ChannelConfig(delay_mean_s=-1.0, broadcast_loss_ratio=1.5,
                           jitter_distribution='uniform').validate()
    assert len(errors) == 3
    with pytest.raises(ValueError, match='receiver_loss_ratio'):
        RfChannel(ChannelConfig(receiver_loss_ratio=math.nan))


def sample_world():
    return make_world(ours=[(-1.3, 0.0, 0.0), (-0.5, 0.2, 1.0), None, (0.3, -0.4, -2.0),
                            (0.6, 0.6, 3.0)],
                      theirs=[(1.3, 0.0, math.pi), (0.2, 0.1, 0.5), None, None, (-0.4, 0.3, 0.0)],
                      ball=(0.1, -0.2, 0.5, -0.3), stamp_s=100.0)


def sample_commands():
    return (Command(0, CommandKind.GOTO, 1, 7), Command(1, CommandKind.KICK, 1.37, -0.1),
            Command(3, CommandKind.GOTO, 20, 3), Command(4, CommandKind.KICKOFF, 0.3))


def test_assembly_orders_robots_ours_first_fills_missing_and_counts():
    assembler = PacketAssembler()
    first = assembler.assemble(sample_world(), sample_commands(), 100.0, frame_number=41)
    second = assembler.assemble(sample_world(), sample_commands(), 100.08, frame_number=43)
    assert (first.sequence, second.sequence) == (0, 1)
    assert (first.frame_number, second.frame_number) == (41, 43)   # camera frames: gaps kept
    assert [(r.team, r.robot_id) for r in first.robots] == [(t, i) for t in (0, 1)
                                                            for i in range(5)]
    assert [r.valid for r in first.robots] == [True, True, False, True, True,
                                               True, True, False, False, True]
    assert first.robots[6].x_m == 0.2
    assert [c.robot_id for c in first.commands] == [0, 1, 2, 3, 4]
    assert first.commands[2].kind == CommandKind.HALT   # no command given: HALT
    assert first.ball.vx_mps == 0.5


def test_measured_frame_age_is_capture_to_send_and_fixed_is_constant():
    measured = PacketAssembler('measured')
    packet = measured.stamp(measured.assemble(sample_world(), (), 100.0), 100.1234)
    assert packet.frame_age_s == pytest.approx(0.1234)
    assert packet.transmit_stamp_s == 100.1234
    rng = np.random.default_rng(8)
    for capture in rng.uniform(0.0, 1e4, 50):
        send = capture + rng.uniform(0.0, 0.3)
        assert measured.frame_age_s(capture, send) == pytest.approx(send - capture)
    fixed = PacketAssembler('fixed', fixed_frame_age_s=0.12)
    assert fixed.stamp(fixed.assemble(sample_world(), (), 100.0), 100.3).frame_age_s == 0.12
    with pytest.raises(ValueError, match='frame_age_estimate_mode'):
        PacketAssembler('guessed')


def test_codec_round_trip_within_quantisation():
    assembler = PacketAssembler()
    packet = assembler.stamp(assembler.assemble(sample_world(), sample_commands(), 100.0),
                             100.1176)
    data = rf_codec.encode(packet)
    assert len(data) == rf_codec.PACKET_BYTES == 74
    back = rf_codec.decode(data)
    assert back.frame_age_s == pytest.approx(0.118)
    assert back.sequence == packet.sequence % 256
    for sent, got in zip(packet.robots, back.robots, strict=True):
        assert (got.team, got.robot_id, got.valid) == (sent.team, sent.robot_id, sent.valid)
        assert abs(got.x_m - sent.x_m) <= 0.0005 and abs(got.y_m - sent.y_m) <= 0.0005
        assert abs(field.wrap_angle(got.heading_rad - sent.heading_rad)) <= math.pi / 256 + 1e-9
    assert abs(back.ball.vy_mps + 0.3) <= 0.0005
    assert back.commands[0] == Command(0, CommandKind.GOTO, 1.0, 7.0)
    kick = back.commands[1]
    assert kick.kind == CommandKind.KICK
    assert abs(kick.x - 1.37) <= field.FIELD_LENGTH_M / 127 / 2 + 1e-9
    assert abs(kick.y + 0.1) <= field.FIELD_WIDTH_M / 127 / 2 + 1e-9
    assert back.commands[2].kind == CommandKind.HALT
    assert back.commands[4].kind == CommandKind.KICKOFF
    assert abs(back.commands[4].x - 0.3) <= math.pi / 16384 + 1e-9


def test_codec_detects_corruption_and_refuses_bad_commands():
    assembler = PacketAssembler()
    data = bytearray(rf_codec.encode(assembler.assemble(sample_world(), sample_commands(), 0.0)))
    data[10] ^= 0x01
    with pytest.raises(rf_codec.PacketFormatError, match='checksum'):
        rf_codec.decode(bytes(data))
    with pytest.raises(rf_codec.PacketFormatError, match='bytes'):
        rf_codec.decode(bytes(data[:-1]))
    with pytest.raises(ValueError, match='outside'):
        rf_codec.encode_command(Command(1, CommandKind.GOTO, 30, 2))


def test_link_utilisation_arithmetic():
    # 74 bytes * 10 bits * 25 Hz = 18.5 kbit/s: 46 % of a 40 kbit/s link, 185 % of 10 kbit/s.
    assert rf_codec.link_utilisation(74, 25.0, 40000.0) == pytest.approx(0.4625)
    assert rf_codec.link_utilisation(74, 25.0, 10000.0) == pytest.approx(1.85)
