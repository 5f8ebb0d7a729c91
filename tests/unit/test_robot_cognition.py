"""Cognitive step and packet checks: commands choose the right behaviour, bad packets rejected."""
import math

import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import cognition, packet_checks
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import (
    BallReport,
    CheckConfig,
    CommandReport,
    Packet,
    RobotReport,
    SequenceGate,
)
from roboroos_robot.path_integration import PathIntegrator
from roboroos_robot.schemas import SchemaKind

ROBOT_ID = 2


def make_packet(sequence=1, me=(-0.5, 0.0, 0.0), others=(), ball=(0.5, 0.3), command=None,
                frame_age_s=0.12, stamp_ns=1_000_000_000):
    robots = [RobotReport(0, ROBOT_ID, *me, True)]
    robots += [RobotReport(1, index, x, y, 0.0, True) for index, (x, y) in enumerate(others)]
    commands = (command,) if command else ()
    return Packet(sequence, stamp_ns, frame_age_s, tuple(robots),
                  BallReport(ball[0], ball[1], True), commands)


def goto(col, row):
    return CommandReport(ROBOT_ID, CommandKind.GOTO, col, row)


def make_cognition(role='field'):
    return Cognition(CognitionConfig(robot_id=ROBOT_ID, role=role), PathIntegrator())


def test_goto_aligned_robot_traverses_toward_the_goal_cell():
    brain = make_cognition()
    start = field.world_to_cell(-0.5, 0.0)
    decision = brain.step(make_packet(command=goto(start.col + 8, start.row)), 10**9, False)
    assert decision.mode == cognition.MODE_NAVIGATE
    assert decision.schema.kind == SchemaKind.TRAVERSE
    assert decision.next_cell == field.Cell(start.col + 1, start.row)
    assert decision.schema.length == pytest.approx(8 * field.CELL_LENGTH_M, abs=0.06)


def test_goto_behind_the_robot_aligns_in_45_degree_steps():
    brain = make_cognition()
    start = field.world_to_cell(-0.5, 0.0)
    decision = brain.step(make_packet(me=(-0.5, 0.0, 0.3), command=goto(start.col, start.row + 5)),
                          10**9, False)
    assert decision.schema.kind == SchemaKind.ALIGN
    assert decision.schema.length == pytest.approx(math.pi / 2 - 0.3)


def test_goto_goal_blocked_halts_and_says_so():
    brain = make_cognition()
    decision = brain.step(make_packet(others=[(0.4, 0.0)], command=goto(*_cell(0.4, 0.0))),
                          10**9, False)
    assert decision.schema.kind == SchemaKind.HALT
    assert 'obstacle' in decision.problem


def _cell(x, y):
    cell = field.world_to_cell(x, y)
    return cell.col, cell.row


def test_halt_command_and_kept_command():
    brain = make_cognition()
    halted = brain.step(make_packet(command=CommandReport(ROBOT_ID, CommandKind.HALT, 0, 0)),
                        10**9, False)
    assert halted.mode == cognition.MODE_HALTED and halted.schema.kind == SchemaKind.HALT
    brain.step(make_packet(sequence=2, command=goto(20, 7)), 10**9, False)
    kept = brain.step(make_packet(sequence=3), 10**9, False)       # no command for us
    assert kept.mode == cognition.MODE_NAVIGATE


def test_no_link_halts():
    decision = make_cognition().no_link()
    assert decision.mode == cognition.MODE_NO_LINK and decision.schema.kind == SchemaKind.HALT


def test_kick_command_navigates_behind_the_ball():
    brain = make_cognition()
    decision = brain.step(make_packet(me=(-0.5, 0.4, 0.0), ball=(0.3, 0.0),
                                      command=CommandReport(ROBOT_ID, CommandKind.KICK,
                                                            1.37, 0.0)), 10**9, False)
    assert decision.mode == cognition.MODE_KICK
    assert decision.kick_case == 4
    assert decision.goal_cell == field.world_to_cell(0.3 - 0.17, 0.0)


def test_kickoff_kicks_in_the_commanded_direction():
    brain = make_cognition()
    decision = brain.step(make_packet(me=(0.3 - 0.17, 0.0, 0.0), ball=(0.3, 0.0),
                                      command=CommandReport(ROBOT_ID, CommandKind.KICKOFF,
                                                            0.0, 0.0)), 10**9, False)
    assert decision.mode == cognition.MODE_KICKOFF and decision.kick_case == 1
    assert decision.schema.tag == 'kick'


def test_goalkeeper_role_guards():
    brain = Cognition(CognitionConfig(robot_id=0, role='goalkeeper'), PathIntegrator())
    packet = Packet(1, 10**9, 0.1, (RobotReport(0, 0, -1.27, 0.0, math.pi / 2, True),),
                    BallReport(0.0, 0.2, True), (CommandReport(0, CommandKind.GOTO, 1, 7),))
    decision = brain.step(packet, 10**9, False)
    assert decision.mode == cognition.MODE_GOALKEEPER
    assert decision.schema.kind == SchemaKind.TRAVERSE and decision.schema.length > 0
    assert not decision.obstacles[7, 1]          # its own defence area is free for it


CHECKS = CheckConfig()


@pytest.mark.parametrize('packet,field_name', [
    (make_packet(me=(math.nan, 0.0, 0.0)), 'robots[0]'),
    (make_packet(others=[(3.0, 0.0)]), 'robots[1]'),
    (make_packet(ball=(0.0, math.inf)), 'ball'),
    (make_packet(command=CommandReport(ROBOT_ID, 9, 0, 0)), 'commands[0]'),
    (make_packet(command=goto(30, 2)), 'GOTO cell'),
    (make_packet(command=goto(3.5, 2)), 'GOTO cell'),
    (make_packet(frame_age_s=-0.1), 'frame_age'),
    (make_packet(frame_age_s=math.nan), 'frame_age'),
])
def test_bad_packets_are_rejected_naming_the_field(packet, field_name):
    problems = packet_checks.packet_problems(packet, CHECKS)
    assert problems and field_name in problems[0]


def test_good_packet_and_ball_in_the_goal_pass():
    assert packet_checks.packet_problems(make_packet(command=goto(3, 4)), CHECKS) == []
    assert packet_checks.packet_problems(make_packet(ball=(1.45, 0.0)), CHECKS) == []


def test_unseen_robot_with_nan_pose_is_not_a_problem():
    packet = make_packet()
    unseen = Packet(1, 0, 0.1, packet.robots + (RobotReport(1, 4, math.nan, math.nan, 0.0,
                                                            False),), packet.ball, ())
    assert packet_checks.packet_problems(unseen, CHECKS) == []


def test_sequence_gate_rejects_stale_and_duplicates_then_adopts_a_restart():
    gate = SequenceGate(restart_after_rejects=3)
    assert gate.check(10) is None
    gate.accept(10)
    assert 'duplicate' in gate.check(10)
    assert 'stale' in gate.check(4)
    gate.reject(4)
    for sequence in (0, 1):                      # a restarted PC counts again from 0
        assert 'stale' in gate.check(sequence)
        gate.reject(sequence)
    assert gate.check(2) is None                 # third counting up in a row: adopted
    gate.accept(2)
    assert gate.check(3) is None


def test_align_tally_counts_aligns_and_the_ones_toward_the_same_cell():
    """Twitching (section 3.3) is an Align while the direction to drive in (the grid step to
    the next cell) is the one already being driven; an Align toward a new direction is a turn."""
    brain = make_cognition()
    tally = cognition.AlignTally()
    goal_col, goal_row = _cell(0.6, 0.0)
    here = (-0.5, 0.0)
    driving = brain.step(make_packet(me=(*here, 0.0), command=goto(goal_col, goal_row)), 0, False)
    assert driving.schema.kind == SchemaKind.TRAVERSE
    tally.observe(driving)
    # the same packet with the heading 40 degrees off: Align toward the same next cell
    twitch = brain.step(make_packet(me=(*here, math.radians(40.0))), 0, False)
    assert twitch.schema.kind == SchemaKind.ALIGN and twitch.next_cell == driving.next_cell
    tally.observe(twitch)
    tally.observe(twitch)                                   # an Align in progress is not new
    assert (tally.started, tally.same_target) == (1, 1)
    tally.observe(driving)
    # a goal behind the robot: an Align toward a different cell is a turn, not a twitch
    turn = brain.step(make_packet(me=(*here, 0.0), command=goto(3, goal_row)), 0, False)
    assert turn.schema.kind == SchemaKind.ALIGN and turn.next_cell != driving.next_cell
    tally.observe(turn)
    assert (tally.started, tally.same_target) == (2, 1)
    tally.observe(cognition.Decision(cognition.MODE_KICK, None, turn.pose))   # kick running
    assert (tally.started, tally.same_target) == (2, 1)


def test_obstacle_prediction_blocks_the_path_of_a_moving_robot_only():
    """Beyond the paper: with obstacle_prediction_s a robot seen moving blocks the cells it is
    about to cross; a standing one, or any robot without the option, only its own."""
    def grids(prediction_s, second_x):
        brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, obstacle_prediction_s=prediction_s),
                          PathIntegrator())
        command = goto(*_cell(0.9, 0.0))
        first = make_packet(others=[(0.0, 0.4)], command=command, frame_age_s=0.1,
                            stamp_ns=1_000_000_000)
        second = make_packet(others=[(second_x, 0.4)], command=command, frame_age_s=0.1,
                             stamp_ns=1_040_000_000)
        brain.step(first, 1_000_000_000, False)
        return brain.step(second, 1_040_000_000, False).obstacles

    ahead = _cell(0.02 + 0.5 * (0.1 + 0.5), 0.4)        # where it will be in 0.6 s (0.5 m/s)
    behind = _cell(-0.35, 0.4)
    moving = grids(0.5, 0.02)
    assert moving[ahead[1], ahead[0]] and not moving[behind[1], behind[0]]
    assert not grids(0.0, 0.02)[ahead[1], ahead[0]]           # the paper's grid
    assert not grids(0.5, 0.0)[ahead[1], ahead[0]]            # standing still
    jumped = grids(0.5, 0.5)                                   # 12.5 m/s: moved by hand
    beyond = _cell(0.85, 0.4)
    assert jumped[_cell(0.5, 0.4)[1], _cell(0.5, 0.4)[0]] and not jumped[beyond[1], beyond[0]]


# --- hostile sequence numbers (RfPacket.sequence is a uint32) -----------------------------------

def test_sequence_gate_refuses_a_far_jump_and_takes_the_genuine_next_packet():
    gate = SequenceGate(restart_after_rejects=25, max_sequence_jump=250)
    gate.accept(1000)
    for hostile in (2**32 - 1, 2**32 - 1, 1000 + 251, 1000 + 2**31):
        problem = gate.check(hostile)
        assert problem and f'sequence {hostile}' in problem
        gate.reject(hostile)
    assert 'stale' in gate.check(2**32 - 1)       # 1001 behind 1000 modulo 2**32
    assert 'max_sequence_jump 250' in gate.check(1251)
    assert gate.check(1001) is None               # the genuine sender's next packet
    gate.accept(1001)
    assert gate.check(1001 + 250) is None         # 249 lost packets are still a gap


def test_sequence_gate_counts_across_the_uint32_wrap_around():
    gate = SequenceGate(restart_after_rejects=25)
    gate.accept(2**32 - 2)
    for sequence in (2**32 - 1, 0, 1, 3):         # 2 lost
        assert gate.check(sequence) is None, sequence
        gate.accept(sequence)
    assert 'stale' in gate.check(2**32 - 1)
    assert 'not a uint32' in gate.check(2**32) and 'not a uint32' in gate.check(-1)


def test_sequence_gate_adopts_a_restart_but_never_a_repeated_or_random_number():
    gate = SequenceGate(restart_after_rejects=25)
    gate.accept(3_000_000_000)                    # a long run: a restart to 0 looks far ahead
    for _ in range(100):                          # the same hostile number again and again
        assert gate.check(2**32 - 1) is not None
        gate.reject(2**32 - 1)
    for index in range(100):                      # numbers that do not count up
        hostile = (index * 2_654_435_761) % 2**32
        assert gate.check(hostile) is not None
        gate.reject(hostile)
    for sequence in range(24):                    # the restarted PC, counting from 0
        assert gate.check(sequence) is not None
        gate.reject(sequence)
    assert gate.check(24) is None                 # the 25th counting up in a row
    gate.accept(24)
    assert gate.last == 24 and gate.check(25) is None


def test_max_sequence_jump_is_checked():
    assert CheckConfig(max_sequence_jump=0).validate()[0].startswith('max_sequence_jump 0')
    assert CheckConfig(max_sequence_jump=2**31).validate()
    assert CheckConfig().validate() == []


# --- a ball flagged invalid is not used ---------------------------------------------------------

def with_ball(packet, x_m, y_m, valid):
    return Packet(packet.sequence, packet.stamp_ns, packet.frame_age_s, packet.robots,
                  BallReport(x_m, y_m, valid), packet.commands)


def same_decision(a, b):
    return (a.mode == b.mode and a.schema == b.schema and a.kick_case == b.kick_case
            and a.goal_cell == b.goal_cell and a.next_cell == b.next_cell
            and (a.obstacles == b.obstacles).all())


KICK = CommandReport(ROBOT_ID, CommandKind.KICK, 1.37, 0.0)


def test_an_invalid_ball_at_inf_is_checked_only_if_valid():
    hostile = with_ball(make_packet(command=KICK), math.inf, 123456.0, False)
    assert packet_checks.packet_problems(hostile, CHECKS) == []
    valid = with_ball(hostile, math.inf, 123456.0, True)
    assert 'ball position (inf, 123456.0) is not finite' in packet_checks.packet_problems(
        valid, CHECKS)
    off = with_ball(hostile, 0.2, 123456.0, True)
    assert 'ball position' in packet_checks.packet_problems(off, CHECKS)[0]


@pytest.mark.parametrize('role, robot_id, command', [
    ('field', ROBOT_ID, KICK),
    ('field', ROBOT_ID, CommandReport(ROBOT_ID, CommandKind.KICKOFF, 0.5, 0.0)),
    ('goalkeeper', 0, CommandReport(0, CommandKind.GOTO, 1, 7)),
])
def test_an_invalid_ball_at_inf_is_played_like_a_ball_never_seen(role, robot_id, command):
    """Before any valid ball: as the PC's packet for a ball it never saw (centre, invalid)."""
    def brain():
        return Cognition(CognitionConfig(robot_id=robot_id, role=role), PathIntegrator())
    me = (-1.27, 0.0, 0.0) if role == 'goalkeeper' else (-0.5, 0.2, 0.0)
    packet = Packet(1, 10**9, 0.1, (RobotReport(0, robot_id, *me, True),),
                    BallReport(0.0, 0.0, False), (command,))
    never_seen = brain().step(packet, 10**9, False)
    hostile = brain().step(with_ball(packet, math.inf, 123456.0, False), 10**9, False)
    assert same_decision(hostile, never_seen)
    assert not never_seen.obstacles[field.world_to_cell(0.0, 0.0).row,
                                    field.world_to_cell(0.0, 0.0).col]


def test_an_invalid_ball_after_a_valid_one_is_the_ball_where_it_was_last_seen():
    seen, hostile = make_cognition(), make_cognition()
    first = make_packet(command=KICK, ball=(0.5, 0.3))
    for brain in (seen, hostile):
        brain.step(first, 10**9, False)
    stamp_ns = 1_040_000_000
    later = Packet(2, stamp_ns, 0.12, first.robots, BallReport(0.5, 0.3, False), ())
    expected = seen.step(later, stamp_ns, False)
    got = hostile.step(with_ball(later, math.inf, 123456.0, False), stamp_ns, False)
    assert got.mode == cognition.MODE_KICK and same_decision(got, expected)
    for x_m, y_m in ((math.nan, math.nan), (-math.inf, 0.0), (123456.0, -123456.0)):
        again = hostile.step(with_ball(later, x_m, y_m, False), stamp_ns, False)
        assert same_decision(again, expected)
