"""The ROS-free input checks against hostile values, property-based (hypothesis, seeded).

- world.WorldTracker: a vision frame with any capture stamp (NaN, inf, 2038, far past, a little
  ahead) never becomes a reference the genuine frames cannot reach (docs/maps_rf.md, Bad input);
- packet_checks.SequenceGate: a packet with any sequence number outside the window never locks the
  genuine sender out, across the uint32 wrap-around, and a restarted sender is adopted;
- cognition.Cognition: the coordinates of a ball flagged invalid, whatever they are, are never
  played (docs/robot.md, packets refused).
"""
import math

from hypothesis import given, settings
from hypothesis import strategies as st

from roboroos_common.vocabulary import CommandKind, Team
from roboroos_maps.frame_matcher import CommandListIn, FrameMatcher
from roboroos_maps.planner import Command
from roboroos_maps.world import BallObs, FrameObs, RobotObs, TrackerConfig, WorldTracker
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import (
    SEQUENCE_MODULUS,
    BallReport,
    CheckConfig,
    CommandReport,
    Packet,
    RobotReport,
    SequenceGate,
)
from roboroos_robot.path_integration import PathIntegrator

SEEDED = settings(derandomize=True, max_examples=200, deadline=None, database=None)
PERIOD_S = 0.04                   # 25 Hz vision
LATENCY_S = 0.03                  # capture to arrival of a genuine frame
TOLERANCE_S = TrackerConfig.max_future_stamp_s
T0_S = 1_700_000_000.0            # a wall-clock time (s)


def frame(stamp_s: float, frame_number: int, x_m: float = 0.0) -> FrameObs:
    robots = tuple(RobotObs(team, i, x_m + 0.1 * i, 0.05 * i, 0.0)
                   for team in (Team.OURS, Team.THEIRS) for i in range(5))
    return FrameObs(stamp_s, frame_number, robots, BallObs(0.1, 0.2))


ANY_STAMP_S = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([2147483651.0, 2.0**63 * 1e-9, 0.0, -1.0, 1e300]),
    st.floats(-10.0, 10.0).map(lambda offset_s: ('relative', offset_s)),
)


@SEEDED
@given(hostile=st.lists(st.tuples(st.integers(0, 49), ANY_STAMP_S), max_size=8))
def test_no_capture_stamp_stops_the_genuine_frames(hostile):
    tracker = WorldTracker()
    by_index: dict[int, list] = {}
    for index, stamp in hostile:
        by_index.setdefault(index, []).append(stamp)
    last_hostile_s = -math.inf
    for index in range(60):
        now_s = T0_S + index * PERIOD_S
        genuine = tracker.update(frame(now_s - LATENCY_S, index), now_s)
        if now_s - LATENCY_S > last_hostile_s + TOLERANCE_S:
            assert genuine.world is not None, (index, genuine.problems)
            assert genuine.world.ours[1].x_m == 0.1          # the genuine poses
        for stamp in by_index.get(index, ()):
            arrival_s = now_s + 0.01
            stamp_s = arrival_s + stamp[1] if isinstance(stamp, tuple) else stamp
            result = tracker.update(frame(stamp_s, 10_000 + index, x_m=0.9), arrival_s)
            if result.world is None:
                assert any('header.stamp=' in problem for problem in result.problems)
            else:
                assert stamp_s <= arrival_s + TOLERANCE_S
            last_hostile_s = arrival_s
    assert tracker.last_stamp_s == T0_S + 59 * PERIOD_S - LATENCY_S


def test_a_refused_frame_never_reaches_the_matcher_so_every_list_goes_with_its_own_frame():
    """rf_node's path (tracker, then matcher): the 2038 frame between two genuine ones."""
    tracker, matcher = WorldTracker(), FrameMatcher()
    for index in range(20):
        now_s = T0_S + index * PERIOD_S
        if index == 5:
            assert tracker.update(frame(2147483651.0, 2**31), now_s).world is None
        result = tracker.update(frame(now_s - LATENCY_S, index), now_s)
        assert result.world is not None
        assert matcher.add_world(result.world) == ()
        commands = CommandListIn(index, now_s - LATENCY_S,
                                 (Command(1, CommandKind.GOTO, 3.0, 4.0),), now_s + 0.01)
        (match,) = matcher.add_commands(commands)
        assert match.exact


GAPS = st.lists(st.integers(1, 5), min_size=1, max_size=40)
WINDOW = CheckConfig.max_sequence_jump
RESTART_AFTER = CheckConfig.restart_after_rejects
OUTSIDE = st.integers(WINDOW + 1, SEQUENCE_MODULUS - 1)   # forward distance from the last one


@SEEDED
@given(start=st.integers(0, SEQUENCE_MODULUS - 1), gaps=GAPS,
       bursts=st.lists(st.lists(OUTSIDE, max_size=RESTART_AFTER - 1), max_size=40))
def test_no_sequence_outside_the_window_locks_out_the_genuine_sender(start, gaps, bursts):
    gate = SequenceGate(RESTART_AFTER, WINDOW)
    sequence = start
    gate.accept(sequence)
    for step, gap in enumerate(gaps):
        for distance in (bursts[step] if step < len(bursts) else ()):
            hostile = (gate.last + distance) % SEQUENCE_MODULUS
            problem = gate.check(hostile)
            assert problem and f'sequence {hostile}' in problem
            gate.reject(hostile)
        sequence = (sequence + gap) % SEQUENCE_MODULUS        # wraps like rf_link's counter
        assert gate.check(sequence) is None, (sequence, gate.last)
        gate.accept(sequence)


@SEEDED
@given(start=st.integers(0, SEQUENCE_MODULUS - 1), gaps=GAPS,
       restart=st.integers(0, SEQUENCE_MODULUS - 1),
       restart_gaps=st.lists(st.integers(1, 3), min_size=RESTART_AFTER + 5,
                             max_size=RESTART_AFTER + 5))
def test_a_restarted_sender_is_adopted_within_restart_after_rejects(start, gaps, restart,
                                                                    restart_gaps):
    gate = SequenceGate(RESTART_AFTER, WINDOW)
    sequence = start
    for gap in gaps:
        sequence = (sequence + gap) % SEQUENCE_MODULUS
        assert gate.check(sequence) is None
        gate.accept(sequence)
    sequence = restart
    for index, gap in enumerate(restart_gaps):
        problem = gate.check(sequence)
        if problem is None:
            gate.accept(sequence)
        else:
            assert index < RESTART_AFTER - 1, problem
            gate.reject(sequence)
        sequence = (sequence + gap) % SEQUENCE_MODULUS
    assert gate.last == (sequence - restart_gaps[-1]) % SEQUENCE_MODULUS


ROBOT_ID = 2
ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True)


def packet(sequence: int, stamp_ns: int, ball: BallReport) -> Packet:
    return Packet(sequence, stamp_ns, 0.1, (RobotReport(Team.OURS, ROBOT_ID, -0.5, 0.2, 0.0,
                                                        True),), ball,
                  (CommandReport(ROBOT_ID, CommandKind.KICK, 1.37, 0.0),))


@SEEDED
@given(x_m=ANY_FLOAT, y_m=ANY_FLOAT, seen_before=st.booleans())
def test_no_coordinates_of_an_invalid_ball_are_played(x_m, y_m, seen_before):
    def brain():
        return Cognition(CognitionConfig(robot_id=ROBOT_ID), PathIntegrator())
    hostile, reference = brain(), brain()
    last_seen = (0.5, 0.3) if seen_before else (0.0, 0.0)
    if seen_before:
        for robot in (hostile, reference):
            robot.step(packet(1, 10**9, BallReport(0.5, 0.3, True)), 10**9, False)
    stamp_ns = 10**9 + 40_000_000
    got = hostile.step(packet(2, stamp_ns, BallReport(x_m, y_m, False)), stamp_ns, False)
    expected = reference.step(packet(2, stamp_ns, BallReport(*last_seen, False)), stamp_ns,
                              False)
    assert (got.mode, got.schema, got.kick_case, got.goal_cell, got.next_cell) == (
        expected.mode, expected.schema, expected.kick_case, expected.goal_cell,
        expected.next_cell)
    assert (got.obstacles == expected.obstacles).all()
