"""Match summary from a recording (roboroos_bringup.match_metrics, .summary), synthetic data."""
import math

from rclpy.serialization import serialize_message

from roboroos_bringup.match_metrics import summarise
from roboroos_bringup.recorder import McapRecorder, message_type_name
from roboroos_bringup.recording import read_recording
from roboroos_bringup.summary import format_table
from roboroos_common import stamps
from roboroos_msgs.msg import (
    CommandList,
    PlannerCommand,
    RefereeState,
    RfPacket,
    RobotObservation,
    RobotStatus,
    VisionFrame,
)


def stamp(msg, t_s):
    msg.header.stamp = stamps.time_msg_s(t_s)
    return msg


def truth_frame(t_s, ours_x, theirs_x, ball_xy):
    frame = stamp(VisionFrame(), t_s)
    frame.robots = [RobotObservation(team=0, id=1, x=ours_x, y=0.0, valid=True),
                    RobotObservation(team=1, id=3, x=theirs_x, y=0.0, valid=True)]
    frame.ball.x, frame.ball.y = ball_xy
    return frame


def through_mcap(recording: dict, tmp_path) -> dict:
    """Write the synthetic topics to MCAP and read them back, as a match report does."""
    recorder = McapRecorder(tmp_path / 'synthetic.mcap')
    for topic, messages in recording.items():
        recorder.add_topic(topic, message_type_name(type(messages[0][1])))
        for log_time, msg in messages:
            recorder.write(topic, serialize_message(msg), log_time, log_time)
    recorder.close()
    return read_recording(recorder.path)


def test_contacts_packets_goals_and_kick_error(tmp_path):
    recording = {}
    # ours approaches theirs, touches (centres 0.10 m apart), separates, touches again
    xs = [0.5, 0.3, 0.1, 0.1, 0.4, 0.1]
    # ball kicked at t=1.0 s toward (1.37, 0): it travels at 30 degrees instead
    truth = []
    for i, t in enumerate([0.0, 0.5, 1.0, 1.2, 1.4, 1.6]):
        moved = max(0.0, t - 1.0)
        ball = (moved * math.cos(math.radians(30)), moved * math.sin(math.radians(30)))
        truth.append((i, truth_frame(t, xs[i], 0.0, ball)))
    recording['/sim/ground_truth'] = truth
    commands = stamp(CommandList(), 0.95)
    commands.commands = [PlannerCommand(robot_id=1, command=PlannerCommand.KICK, x=1.37, y=0.0)]
    recording['/maps/commands'] = [(0, commands)]
    recording['/robot_1/status'] = [
        (0, stamp(RobotStatus(robot_id=1, kick_case=3, cognitive_rate_hz=25.0,
                              schema_rate_hz=1000.0), 0.9)),
        (1, stamp(RobotStatus(robot_id=1, kick_case=1, cognitive_rate_hz=24.0,
                              schema_rate_hz=990.0), 1.0)),
        (2, stamp(RobotStatus(robot_id=1, kick_case=1, cognitive_rate_hz=25.0,
                              schema_rate_hz=1000.0), 1.04)),
    ]
    packets = []
    for sequence in (10, 11, 13):   # 12 lost on the way to robot 1
        packet = RfPacket(sequence=sequence)
        packet.frame_age.nanosec = 120_000_000
        packets.append((sequence, packet))
    recording['/robot_1/rf/packet'] = packets
    recording['/robot_0/rf/packet'] = [(s, RfPacket(sequence=s)) for s in (10, 11, 12, 13)]
    for _, packet in recording['/robot_0/rf/packet']:
        packet.frame_age.nanosec = 100_000_000
    recording['/referee/state'] = [
        (0, RefereeState(stage=4, half=1)),
        (1, RefereeState(stage=1, half=1, score_ours=1, last_event='goal ours')),
        (2, RefereeState(stage=6, half=2, score_ours=1, score_theirs=0)),
    ]

    summary = summarise(through_mcap(recording, tmp_path), robot_count=2)

    assert summary.collisions_with_opponents == 2
    assert summary.packets_transmitted == 4
    assert summary.packet_loss_ratio == {'/robot_0': 0.0, '/robot_1': 0.25}
    assert summary.frame_age_ms_median == 100.0   # 4 packets at 100 ms, 3 at 120 ms
    assert summary.frame_age_ms_p95 == 120.0
    assert (summary.score_ours, summary.score_theirs, summary.final_stage) == (1, 0, 6)
    assert len(summary.goals) == 1 and 'goal ours' in summary.goals[0]
    assert summary.shots == 1
    assert abs(summary.kick_error_deg_median - 30.0) < 0.5
    assert summary.schema_rate_hz_median['/robot_1'] == 1000.0
    table = format_table(summary)
    assert '| final score (ours : theirs) | 1 : 0 |' in table
    assert '/robot_1 25.0%' in table
