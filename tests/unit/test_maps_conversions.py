"""roboroos_maps message conversions: stamps, frames, referee, commands, grid, packet."""
import math

import numpy as np
import pytest

from roboroos_common import stamps
from roboroos_common.vocabulary import CommandKind
from roboroos_maps import conversions
from roboroos_maps.planner import Command, Plan
from roboroos_maps.rf_link import PacketAssembler
from roboroos_maps.world import make_world
from roboroos_msgs.msg import (
    BallObservation,
    CommandList,
    PlannerCommand,
    RefereeState,
    RobotObservation,
    VisionFrame,
)


def test_stamp_round_trip_to_the_nanosecond():
    stamp = stamps.time_msg_s(1_765_500_000.123456789)
    assert stamp.sec == 1_765_500_000
    assert abs(stamp.nanosec - 123_456_789) < 300   # float64 resolution at 1.7e9 s
    assert stamps.to_s(stamp) == pytest.approx(1_765_500_000.123456789, abs=1e-6)
    duration = stamps.duration_msg(1.25)
    assert (duration.sec, duration.nanosec) == (1, 250_000_000)
    assert stamps.duration_msg(-0.1).sec == 0


def test_frame_from_msg_keeps_every_entry_unchecked():
    msg = VisionFrame(frame_number=9)
    msg.header.stamp = stamps.time_msg_s(12.5)
    msg.robots = [RobotObservation(team=1, id=3, x=0.2, y=math.nan, heading=1.0, valid=True),
                  RobotObservation(team=0, id=0, valid=False)]
    msg.ball = BallObservation(x=0.1, y=0.2, vx=0.3, vy=-0.4, valid=True, confidence=0.5)
    frame = conversions.frame_from_msg(msg)
    assert frame.stamp_s == 12.5 and frame.frame_number == 9
    assert frame.robots[0].team == 1 and frame.robots[0].robot_id == 3
    assert math.isnan(frame.robots[0].y_m)
    assert not frame.robots[1].valid
    assert frame.ball.vy_mps == -0.4 and frame.ball.confidence == 0.5


def test_referee_values_outside_the_enums_are_refused():
    view, problem = conversions.referee_from_msg(RefereeState(stage=3, kickoff_side=1))
    assert (view.stage, view.kickoff_side, problem) == (3, 1, '')
    view, problem = conversions.referee_from_msg(RefereeState(stage=9))
    assert view is None and 'stage=9' in problem
    view, problem = conversions.referee_from_msg(RefereeState(stage=4, kickoff_side=7))
    assert view is None and 'kickoff_side=7' in problem


def test_command_list_carries_stamp_frame_and_five_commands():
    plan = Plan(tuple(Command(i, CommandKind.GOTO, 3 + i, 4) for i in range(5)), None, None, '')
    stamp = stamps.time_msg_s(7.0)
    msg = conversions.command_list_msg(plan, stamp, 77)
    assert msg.header.stamp == stamp and msg.frame_number == 77
    assert [(c.robot_id, c.command, c.x) for c in msg.commands] == [
        (i, PlannerCommand.GOTO, 3.0 + i) for i in range(5)]


def test_bad_commands_are_dropped_or_halted_and_named():
    msg = CommandList()
    msg.commands = [PlannerCommand(robot_id=7, command=0),
                    PlannerCommand(robot_id=1, command=9),
                    PlannerCommand(robot_id=2, command=PlannerCommand.GOTO, x=31.0, y=2.0),
                    PlannerCommand(robot_id=3, command=PlannerCommand.KICK, x=math.nan),
                    PlannerCommand(robot_id=4, command=PlannerCommand.GOTO, x=5.0, y=6.0)]
    commands, problems = conversions.commands_from_msg(msg)
    by_id = {c.robot_id: c for c in commands}
    assert set(by_id) == {2, 3, 4}
    assert by_id[2].kind == CommandKind.HALT and by_id[3].kind == CommandKind.HALT
    assert by_id[4] == Command(4, CommandKind.GOTO, 5.0, 6.0)
    assert len(problems) == 4
    assert problems[0].startswith('commands[0].robot_id=7')
    assert problems[1].startswith('commands[1].command=9')


def test_occupancy_grid_layout():
    values = np.arange(6, dtype=np.int8).reshape(2, 3)
    msg = conversions.occupancy_grid_msg(values, 0.05, stamps.time_msg_s(1.0))
    assert (msg.info.width, msg.info.height) == (3, 2)
    assert msg.info.origin.position.x == pytest.approx(-1.37)
    assert list(msg.data) == [0, 1, 2, 3, 4, 5]
    assert msg.header.frame_id == 'field'


def test_rf_packet_msg_has_ten_robots_ball_commands_and_frame_age():
    assembler = PacketAssembler()
    world = make_world(ours=[(0.1 * i, 0.0, 0.0) for i in range(5)],
                       theirs=[(-0.1 * i, 0.2, 1.0) for i in range(5)], ball=(0.3, 0.1))
    packet = assembler.stamp(assembler.assemble(world, [Command(2, CommandKind.KICK, 1.37, 0.0)],
                                                10.0, frame_number=250), 10.1)
    msg = conversions.rf_packet_msg(packet, stamps.time_msg_s(10.1))
    assert msg.frame_number == 250 and msg.sequence == 0
    assert len(msg.robots) == 10 and len(msg.commands) == 5
    assert msg.robots[7].team == 1 and msg.robots[7].id == 2 and msg.robots[7].x == pytest.approx(
        -0.2)
    assert msg.commands[2].command == PlannerCommand.KICK
    assert msg.frame_age.sec == 0 and abs(msg.frame_age.nanosec - 100_000_000) < 1000
    assert msg.ball.valid and msg.ball.x == 0.3
