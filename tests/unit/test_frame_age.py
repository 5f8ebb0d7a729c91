"""FrameAgeEstimator on synthetic packet timing and synthetic motion.

docs/robot.md, "Frame-age estimation", says what it estimates and why.

The synthetic robot turns with a varying rate; the camera captures on a 25 Hz grid; each packet
arrives after the true delay plus exponential jitter, 5 % are dropped, and the packet's own
frame_age is a fixed 0.12 s while the true delay is 0.18 s (the PC's estimate is 60 ms wrong).
"""
import math

import numpy as np
import pytest

from roboroos_robot.frame_age import FrameAgeConfig, FrameAgeEstimator, FrameAgeSource, validate

PERIOD_S = 0.04
START_S = 1000.0            # robot clock at the first capture
JITTER_SCALE_S = 0.002      # exponential jitter; its median is scale * ln 2
REPORTED_AGE_S = 0.12


def turning(t_s):
    """A robot weaving: heading (rad) with a turn rate that keeps changing."""
    return 0.6 * np.sin(2 * np.pi * 0.3 * t_s) + 0.3 * np.sin(2 * np.pi * 0.9 * t_s + 1.0)


def standing(t_s):
    return 0.4 + 0.0 * t_s


def simulate(seed, duration_s, delay_s, heading=turning, drop_ratio=0.05, stall=None,
             modulus=2 ** 32, config=None, vision_noise_rad=0.01, encoder_scale=1.0):
    """Run the estimator; returns one row per packet fed: (capture_s, true_age_s, typical_true_s,
    packet_estimate_s, typical_estimate_s, ready).

    delay_s: function of capture time (s) -> base delay (s). stall: (start_s, length_s): every
    packet captured in that interval is held until its end (a PC stall), then sent in a burst.
    """
    rng = np.random.default_rng(seed)
    estimator = FrameAgeEstimator(config or FrameAgeConfig(sequence_modulus=modulus))
    frames = int(duration_s / PERIOD_S)
    captures = START_S + np.arange(frames) * PERIOD_S
    bases = np.array([delay_s(c - START_S) for c in captures])
    sends = captures.copy()
    if stall is not None:
        start, length = START_S + stall[0], stall[1]
        held = (captures >= start) & (captures < start + length)
        sends[held] = start + length
    arrivals = sends + bases + rng.exponential(JITTER_SCALE_S, frames)
    arrivals = np.maximum.accumulate(arrivals)      # the link keeps the order
    kept = rng.random(frames) >= drop_ratio
    noise = rng.normal(0.0, vision_noise_rad, frames)
    vision = np.array([math.remainder(h, 2 * math.pi)
                       for h in heading(captures - START_S) + noise])
    order = [i for i in np.argsort(arrivals, kind='stable') if kept[i]]
    rows = []
    next_packet = 0
    encoder_offset_rad = 0.7
    for step in range(int((duration_s + 0.5) / 0.001)):
        now = START_S + step * 0.001
        drift = 0.01 * (now - START_S)
        estimator.observe_motion(now, encoder_scale * float(heading(now - START_S))
                                 + encoder_offset_rad + drift)
        while next_packet < len(order) and arrivals[order[next_packet]] <= now:
            i = order[next_packet]
            next_packet += 1
            packet_age = estimator.observe_packet(i % modulus, float(arrivals[i]), REPORTED_AGE_S,
                                                  float(vision[i]))
            typical, ready = estimator.estimate_s()
            typical_true = bases[i] + JITTER_SCALE_S * math.log(2.0)
            rows.append((captures[i] - START_S, arrivals[i] - captures[i], typical_true,
                         packet_age, typical, ready))
    return estimator, rows


def frames_to_converge(rows, tolerance_s=0.003):
    """Index of the first packet after which the typical estimate stays within tolerance."""
    for index in range(len(rows)):
        if all(r[5] and abs(r[4] - r[2]) <= tolerance_s for r in rows[index:]):
            return index
    return None


def test_default_config_is_valid_and_bad_fields_are_named():
    assert validate(FrameAgeConfig()) == []
    errors = validate(FrameAgeConfig(frame_period_s=0.0, adapt_gain=2.0, max_age_s=0.0))
    assert any('frame_period_s' in e for e in errors)
    assert any('adapt_gain' in e for e in errors)
    assert any('max_age_s' in e for e in errors)
    with pytest.raises(ValueError, match='frame_period_s'):
        FrameAgeEstimator(FrameAgeConfig(frame_period_s=-1.0))


@pytest.mark.parametrize('seed', [1, 2, 3])
def test_converges_to_true_delay_when_fixed_estimate_is_60ms_wrong(seed):
    estimator, rows = simulate(seed, 12.0, lambda t: 0.18)
    first = rows[5]
    assert not first[5] and abs(first[4] - REPORTED_AGE_S) < 0.01   # trusts the packet at first
    index = frames_to_converge(rows)
    assert index is not None and index < 150, index               # within 6 s of packets
    late = rows[len(rows) // 2:]
    assert max(abs(r[4] - r[2]) for r in late) < 0.003
    assert max(abs(r[3] - r[1]) for r in late) < 0.003            # each packet's own age too
    assert estimator.estimate().source == 'motion'


def test_sequence_wrapping_at_256_and_drops():
    _, rows = simulate(4, 14.0, lambda t: 0.18, modulus=256, drop_ratio=0.05)
    late = rows[len(rows) // 2:]
    assert max(abs(r[4] - r[2]) for r in late) < 0.003


def test_tracks_a_step_change_of_the_delay():
    _, rows = simulate(5, 16.0, lambda t: 0.10 if t < 8.0 else 0.15)
    before = [r for r in rows if 5.0 < r[0] < 8.0]
    assert max(abs(r[4] - r[2]) for r in before) < 0.003
    after = [r for r in rows if r[0] > 8.0]
    settled = [r for r in after if r[0] > 8.6]        # 15 frames: half the median window + margin
    assert max(abs(r[4] - r[2]) for r in settled) < 0.003
    assert max(abs(r[3] - r[1]) for r in after) < 0.003   # per-packet ages at once


def test_a_stall_does_not_move_the_typical_estimate():
    stall = (9.0, 0.15)
    _, rows = simulate(6, 14.0, lambda t: 0.18, stall=stall)
    held = [r for r in rows if stall[0] <= r[0] < stall[0] + stall[1]]
    assert held and max(r[1] for r in held) > 0.28     # the stalled packets really were old
    settled = [r for r in rows if r[0] > 6.0]
    assert max(abs(r[4] - r[2]) for r in settled) < 0.003
    assert max(abs(r[3] - r[1]) for r in held) < 0.003   # and their own ages are right


def test_standing_still_never_becomes_ready():
    estimator, rows = simulate(7, 8.0, lambda t: 0.18, heading=standing)
    assert not any(r[5] for r in rows)
    assert abs(rows[-1][4] - REPORTED_AGE_S - JITTER_SCALE_S * math.log(2.0)) < 0.003
    assert estimator.fits_accepted == 0 and estimator.fits_rejected > 0


def test_stopping_keeps_the_previous_estimate():
    def weave_then_stop(t_s):
        t_s = np.minimum(t_s, 6.0)
        return turning(t_s)
    estimator, rows = simulate(8, 14.0, lambda t: 0.18, heading=weave_then_stop)
    stopped = [r for r in rows if r[0] > 9.0]
    assert stopped and all(r[5] for r in stopped)
    assert max(abs(r[4] - r[2]) for r in stopped) < 0.003
    assert estimator.fits_rejected > 0


def test_duplicates_and_bad_input_are_ignored():
    estimator = FrameAgeEstimator()
    assert estimator.observe_packet(10, 5.0, 0.1) is not None
    assert estimator.observe_packet(10, 5.05, 0.1) is None
    assert estimator.observe_packet(9, 5.06, 0.1) is None
    assert estimator.observe_packet(11, math.nan, 0.1) is None
    age, ready = estimator.estimate_s()
    assert not ready and age == pytest.approx(0.1)


def test_a_steady_turn_is_not_taken_for_a_lag():
    estimator, rows = simulate(9, 8.0, lambda t: 0.18, heading=lambda t: 1.5 * t)
    assert not any(r[5] for r in rows)
    assert estimator.fits_accepted == 0


def test_frame_numbers_with_gaps_keep_the_grid():
    # packets for every other camera frame (vision drops half): k from the frame number
    _, rows = simulate(10, 12.0, lambda t: 0.18, drop_ratio=0.5)
    late = rows[len(rows) // 2:]
    assert all(r[5] for r in late)
    assert max(abs(r[3] - r[1]) for r in late) < 0.003


def test_a_restarted_frame_count_re_anchors_after_a_few_packets():
    config = FrameAgeConfig(restart_after_packets=3)
    estimator = FrameAgeEstimator(config)
    for k in range(20):
        assert estimator.observe_packet(5000 + k, 10.0 + 0.04 * k + 0.1, 0.1) is not None
    assert estimator.observe_packet(1, 10.9, 0.1) is None        # out of order, once
    assert estimator.observe_packet(2, 10.94, 0.1) is None
    age = estimator.observe_packet(3, 10.98, 0.1)                # third in a row: restarted
    assert age == pytest.approx(0.1, abs=1e-6)
    assert estimator.observe_packet(4, 11.02, 0.1) == pytest.approx(0.1, abs=1e-6)
    assert 'restart_after_packets' in ' '.join(validate(FrameAgeConfig(restart_after_packets=0)))


def test_packet_mode_applies_the_packets_age_from_its_stamp():
    source = FrameAgeSource('packet')
    assert source.observe_motion is None and source.estimator is None
    applied = source.apply(7, arrival_ns=5_100_000_000, stamp_ns=5_090_000_000,
                           packet_age_s=0.06, vision_heading_rad=0.3)
    assert (applied.age_s, applied.stamp_ns, applied.source) == (0.06, 5_090_000_000, 'packet')


def test_estimated_mode_uses_the_packet_until_ready_then_its_own_age_from_the_arrival():
    rng = np.random.default_rng(11)
    source = FrameAgeSource('estimated')
    true_age_s, reported_s = 0.12, 0.06
    applied = []
    for step in range(int(12.0 / 0.001)):
        now = START_S + step * 0.001
        source.observe_motion(now, float(turning(now - START_S)) + 0.7)
        if step % 40 == 0:
            k = step // 40
            capture = START_S + k * PERIOD_S
            arrival = capture + true_age_s + rng.exponential(JITTER_SCALE_S)
            heading = math.remainder(float(turning(capture - START_S)), 2 * math.pi)
            result = source.apply(k, int(arrival * 1e9), int((arrival - 0.001) * 1e9), reported_s,
                                  heading)
            applied.append((capture, arrival, result))
    first = applied[0][2]
    assert first.source == 'packet' and first.age_s == reported_s
    late = applied[len(applied) // 2:]
    assert all(a.source == 'estimated' for _, _, a in late)
    for capture, arrival, a in late:     # counted back from the arrival, on the robot's clock
        assert a.stamp_ns == int(arrival * 1e9)
        assert abs(a.stamp_ns * 1e-9 - a.age_s - capture) < 0.003


def test_an_estimate_out_of_range_falls_back_to_the_packet():
    source = FrameAgeSource('estimated', max_applied_age_s=0.05)
    source.estimator._phi = 0.0                       # as if ready, with an absurd phase
    applied = source.apply(3, 2_000_000_000, 1_990_000_000, 0.06, None)
    assert applied.source == 'packet' and applied.age_s == 0.06 and 'outside' in applied.problem


def test_modes_switch_and_bad_modes_are_named():
    source = FrameAgeSource('packet')
    source.set_mode('estimated')
    assert source.observe_motion is not None
    with pytest.raises(ValueError, match='frame_age_mode'):
        source.set_mode('guess')


def test_headings_that_disagree_too_much_give_no_fit():
    # 0.04 rad rms between vision and encoder heading (as when the wheels slip): never trusted
    # (without the residual gate 25 of these fits pass the standard-error gate)
    estimator, rows = simulate(12, 8.0, lambda t: 0.18, vision_noise_rad=0.04)
    assert not any(r[5] for r in rows)
    assert estimator.fits_accepted == 0
    assert any('max_residual_rad' in e for e in validate(FrameAgeConfig(max_residual_rad=0.0)))


@pytest.mark.parametrize('scale', [1.3, 0.75])
def test_a_skid_steered_robot_whose_wheels_overstate_its_turns_still_converges(scale):
    # the four-wheel goalkeeper's encoders say 1.2x the body's rotation (scrub); fitted out
    _, rows = simulate(13, 12.0, lambda t: 0.18, encoder_scale=scale,
                       config=FrameAgeConfig(fit_scale=True))
    late = rows[len(rows) // 2:]
    assert all(r[5] for r in late)
    assert max(abs(r[3] - r[1]) for r in late) < 0.003
    _, rows = simulate(13, 12.0, lambda t: 0.18, encoder_scale=scale)
    assert not any(r[5] for r in rows)          # without the scale: residuals too large
