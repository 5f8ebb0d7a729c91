"""Vision message conversions: teams as vocabulary.Team (the message codes), stamps via stamps."""
from roboroos_common import stamps
from roboroos_common.vocabulary import Team
from roboroos_msgs.msg import RobotObservation, TrackEvent
from roboroos_vision import conversions, tracker


def make_result() -> tracker.FrameResult:
    robots = (tracker.RobotEstimate(Team.OURS, 2, 0.1, 0.2, 0.3, 0.9, True),
              tracker.RobotEstimate(Team.THEIRS, 4, -0.5, 0.4, 3.0, 0.0, False))
    ball = tracker.BallEstimate(0.05, -0.1, 0.2, 0.0, 0.8, True)
    events = (tracker.TrackEvent(tracker.LOST_TRACK, Team.THEIRS, (4,), 'not seen'),)
    return tracker.FrameResult(17, 3.5, robots, ball, events, 1.0)


def test_tracker_teams_become_the_message_team_codes():
    msg = conversions.frame_to_msg(make_result(), stamps.time_msg_s(3.5), 0.0125)
    assert [(r.team, r.id, r.valid) for r in msg.robots] == [
        (RobotObservation.TEAM_OURS, 2, True), (RobotObservation.TEAM_THEIRS, 4, False)]
    assert [(e.kind, e.team, list(e.ids)) for e in msg.events] == [
        (TrackEvent.LOST_TRACK, RobotObservation.TEAM_THEIRS, [4])]


def test_frame_keeps_the_capture_stamp_and_carries_the_processing_time():
    stamp = stamps.time_msg_s(3.5)
    msg = conversions.frame_to_msg(make_result(), stamp, 0.0125)
    assert msg.header.stamp == stamp and msg.header.frame_id == 'field'
    assert msg.frame_number == 17
    assert (msg.processing_time.sec, msg.processing_time.nanosec) == (0, 12_500_000)
    negative = conversions.frame_to_msg(make_result(), stamp, -0.01)
    assert (negative.processing_time.sec, negative.processing_time.nanosec) == (0, 0)
