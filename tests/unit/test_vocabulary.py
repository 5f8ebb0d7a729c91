"""The shared vocabulary's values are the message constants; stamps convert both ways exactly."""
import math

import pytest
from builtin_interfaces.msg import Duration, Time

from roboroos_common import stamps, vocabulary
from roboroos_common.vocabulary import BallState, CommandKind, Side, Stage, Team
from roboroos_msgs.msg import PlannerCommand, RefereeState, RobotObservation


@pytest.mark.parametrize('enum, msg, prefix', [
    (Team, RobotObservation, 'TEAM_'),
    (Side, RefereeState, 'SIDE_'),
    (Stage, RefereeState, 'STAGE_'),
    (CommandKind, PlannerCommand, ''),
])
def test_each_enum_value_equals_its_message_constant(enum, msg, prefix):
    for member in enum:
        assert getattr(msg, prefix + member.name) == member.value, member
    # and no message constant of that family is missing from the enum
    names = {name[len(prefix):] for name in dir(msg)
             if name.startswith(prefix) and name.isupper() and not name.startswith('_')
             and isinstance(getattr(msg, name), int)}
    if prefix:
        assert names == {m.name for m in enum}


def test_team_and_side_name_each_other_and_their_opponents():
    for team in Team:
        assert team.side.team == team
        assert team.side.other.team != team and team.side.other.team.side.other.team == team
    assert Side.NONE.other == Side.NONE and Side.NONE.team is None


def test_team_labels_round_trip_and_other_words_are_refused():
    for team in Team:
        assert Team.from_label(team.label) == team
        assert team.side.label == team.label
    assert (Team.OURS.label, Team.THEIRS.label, Side.NONE.label) == ('ours', 'theirs', 'none')
    for bad in ('OURS', 'none', 0, None):
        with pytest.raises(ValueError):
            Team.from_label(bad)


def test_ball_speed_is_the_norm_of_its_velocity():
    assert BallState(0.0, 0.0, 3.0, -4.0).speed_mps == pytest.approx(5.0)


@pytest.mark.parametrize('time_ns', [0, 1, 999_999_999, 1_000_000_000, 1_797_334_286_212_729_500])
def test_time_round_trips_in_nanoseconds(time_ns):
    msg = stamps.time_msg(time_ns)
    assert isinstance(msg, Time)
    assert stamps.to_ns(msg) == time_ns
    assert stamps.to_s(msg) == pytest.approx(time_ns * 1e-9, rel=1e-15, abs=1e-9)


def test_negative_times_and_durations_become_zero():
    assert stamps.to_ns(stamps.time_msg(-5)) == 0
    assert stamps.to_ns(stamps.duration_msg(-0.5)) == 0


def test_durations_and_second_stamps_round_to_the_nearest_nanosecond():
    duration = stamps.duration_msg(19.6403038814)
    assert isinstance(duration, Duration)
    assert (duration.sec, duration.nanosec) == (19, 640303881)
    assert stamps.to_s(stamps.time_msg_s(12.5)) == 12.5
    assert math.isclose(stamps.to_s(stamps.time_msg_s(1.000000001)), 1.000000001)


def test_team_of_a_code_is_the_enum_call_and_none_for_anything_else():
    for code in (0, 1, True, 1.0):
        assert vocabulary.team_of(code) is Team(code)
    for code in (2, -1, 0.5, None, 'ours', [0]):
        assert vocabulary.team_of(code) is None
