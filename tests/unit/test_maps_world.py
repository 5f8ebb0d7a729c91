"""WorldTracker: bad frames (NaN, missing, off-field, out of order, stamped ahead of the receiver's
clock) keep the last good data."""
import math

import pytest

from roboroos_common.vocabulary import Team
from roboroos_maps.world import BallObs, FrameObs, RobotObs, TrackerConfig, WorldTracker

NOW_S = 100.0   # the receiver's clock: after every capture stamp below


def make_robot(team=Team.OURS, robot_id=1, x_m=0.0, y_m=0.0, heading_rad=0.0, valid=True):
    return RobotObs(team, robot_id, x_m, y_m, heading_rad, valid)


def make_frame(stamp_s, robots=(), ball=None, frame_number=0):
    return FrameObs(stamp_s, frame_number, tuple(robots), ball or BallObs(0.1, 0.2))


def full_team(x_m=0.0):
    return [make_robot(team, i, x_m=x_m + 0.1 * i, y_m=0.05 * i)
            for team in (Team.OURS, Team.THEIRS) for i in range(5)]


def test_good_frame_gives_fresh_poses():
    result = WorldTracker().update(make_frame(10.0, full_team()), NOW_S)
    assert result.problems == ()
    assert result.missing == ()
    assert result.world.ours[2].x_m == 0.2 and result.world.ours[2].age_s == 0.0
    assert result.world.theirs[4].y_m == 0.2
    assert result.world.ball.x_m == 0.1


def test_nan_pose_keeps_last_good_with_growing_age_and_names_the_field():
    tracker = WorldTracker()
    tracker.update(make_frame(10.0, full_team()), NOW_S)
    robots = full_team(x_m=0.3)
    robots[2] = make_robot(Team.OURS, 2, x_m=math.nan)
    result = tracker.update(make_frame(10.04, robots), NOW_S)
    assert any('robots[2] (ours 2).x=nan' in p for p in result.problems)
    assert result.world.ours[2].x_m == 0.2
    assert math.isclose(result.world.ours[2].age_s, 0.04)
    assert result.world.ours[1].x_m == 0.4 and result.world.ours[1].age_s == 0.0


def test_missing_robot_and_ball_keep_last_good_and_are_reported_missing():
    tracker = WorldTracker()
    tracker.update(make_frame(10.0, full_team()), NOW_S)
    robots = full_team(x_m=0.3)
    robots[7] = make_robot(Team.THEIRS, 2, valid=False)
    result = tracker.update(make_frame(10.08, robots[:9], ball=BallObs(0.5, 0.0, valid=False)),
                            NOW_S)
    assert result.problems == ()
    assert 'robots[7] (theirs 2)' in result.missing
    assert 'theirs 4 (not listed)' in result.missing
    assert 'ball' in result.missing
    assert result.world.theirs[2].x_m == 0.2 and math.isclose(result.world.theirs[2].age_s, 0.08)
    assert math.isclose(result.world.theirs[4].age_s, 0.08)
    assert result.world.ball.x_m == 0.1 and math.isclose(result.world.ball.age_s, 0.08)


def test_off_field_pose_is_rejected():
    tracker = WorldTracker(position_tolerance_m=0.05)
    tracker.update(make_frame(1.0, [make_robot(x_m=0.5)]), NOW_S)
    result = tracker.update(make_frame(1.04, [make_robot(x_m=3.0)]), NOW_S)
    assert any('robots[0] (ours 1).(x, y)=(3.000, 0.000) m is outside' in p
               for p in result.problems)
    assert result.world.ours[1].x_m == 0.5


def test_ball_inside_a_goal_is_accepted_beyond_it_rejected():
    tracker = WorldTracker()
    inside = tracker.update(make_frame(1.0, ball=BallObs(1.45, 0.1)), NOW_S)
    assert inside.problems == () and inside.world.ball.x_m == 1.45
    beyond = tracker.update(make_frame(1.04, ball=BallObs(1.45, 0.5)), NOW_S)
    assert any(p.startswith('ball.') for p in beyond.problems)
    assert beyond.world.ball.y_m == 0.1


def test_out_of_order_frame_is_ignored_and_ages_stay_honest():
    tracker = WorldTracker()
    tracker.update(make_frame(10.0, full_team(), frame_number=1), NOW_S)
    tracker.update(make_frame(10.08, full_team(x_m=0.2), frame_number=3), NOW_S)
    late = tracker.update(make_frame(10.04, full_team(x_m=0.9), frame_number=2), NOW_S)
    assert late.world is None
    assert 'out of order' in late.problems[0] and 'header.stamp=10.040' in late.problems[0]
    assert tracker.last_stamp_s == 10.08
    robots = full_team(x_m=0.4)
    robots[0] = make_robot(Team.OURS, 0, valid=False)
    after = tracker.update(make_frame(10.12, robots, frame_number=4), NOW_S)
    assert after.world.ours[0].x_m == 0.2       # from frame 3, not the late frame 2
    assert math.isclose(after.world.ours[0].age_s, 0.04)


def test_bad_ids_teams_duplicates_and_non_finite_stamp():
    tracker = WorldTracker()
    result = tracker.update(make_frame(1.0, [make_robot(robot_id=7), make_robot(team=5),
                                             make_robot(robot_id=1, x_m=0.1),
                                             make_robot(robot_id=1, x_m=0.9)]), NOW_S)
    assert any('robots[0].id=7' in p for p in result.problems)
    assert any('robots[1].team=5' in p for p in result.problems)
    assert any('robots[3] (ours 1): duplicate' in p for p in result.problems)
    assert result.world.ours[1].x_m == 0.1
    assert tracker.update(make_frame(math.nan), NOW_S).world is None


def test_robot_in_a_goal_mouth_is_off_the_table_like_the_robots_packet_check():
    tracker = WorldTracker(position_tolerance_m=0.05)
    tracker.update(make_frame(1.0, [make_robot(x_m=1.2)]), NOW_S)
    result = tracker.update(make_frame(1.04, [make_robot(x_m=1.5)]), NOW_S)
    assert result.problems and result.world.ours[1].x_m == 1.2
    edge = tracker.update(make_frame(1.08, [make_robot(x_m=1.40)]), NOW_S)
    assert edge.problems == () and edge.world.ours[1].x_m == 1.40


# --- capture stamps the receiver's clock says are impossible ----------------------------------

HOSTILE_STAMP_S = 2147483651.0     # the frame that stopped a match (2038, past int32 seconds)


def genuine_frame(now_s, frame_number, x_m=0.0):
    """A frame as vision sends it: captured 30 ms before it reaches the receiver at now_s."""
    return make_frame(now_s - 0.03, full_team(x_m), frame_number=frame_number)


def test_a_frame_stamped_far_in_the_future_is_refused_and_genuine_frames_go_on():
    tracker = WorldTracker()
    now_s = 1000.0
    assert tracker.update(genuine_frame(now_s, 1), now_s).world is not None
    hostile = tracker.update(make_frame(HOSTILE_STAMP_S, full_team(x_m=0.9), frame_number=2),
                             now_s + 0.01)
    assert hostile.world is None
    assert 'header.stamp=2147483651.000' in hostile.problems[0]
    assert 'ahead of the receiver clock' in hostile.problems[0]
    assert tracker.last_stamp_s == pytest.approx(now_s - 0.03)   # not the reference
    for frame_number in range(3, 30):
        now_s += 0.04
        result = tracker.update(genuine_frame(now_s, frame_number), now_s)
        assert result.world is not None and result.problems == (), frame_number
        assert result.world.ours[0].x_m == 0.0                     # never the hostile poses
    assert tracker.last_stamp_s == pytest.approx(now_s - 0.03)


def test_a_frame_a_little_ahead_of_the_receiver_is_accepted_up_to_the_tolerance():
    tracker = WorldTracker(max_future_stamp_s=0.25)
    assert tracker.update(make_frame(10.2, frame_number=1), 10.0).world is not None
    refused = tracker.update(make_frame(10.6, frame_number=2), 10.3)
    assert refused.world is None and 'max_future_stamp_s=0.25 s' in refused.problems[0]


def test_a_frame_stamped_far_in_the_past_is_refused_without_resetting_the_order():
    tracker = WorldTracker()
    now_s = 1000.0
    tracker.update(genuine_frame(now_s, 1), now_s)
    for stale_s in (now_s - 3600.0, 0.0, -HOSTILE_STAMP_S):
        old = tracker.update(make_frame(stale_s, full_team(x_m=0.9), frame_number=2), now_s)
        assert old.world is None and 'out of order' in old.problems[0]
        assert f'header.stamp={stale_s:.3f}' in old.problems[0]
    assert tracker.last_stamp_s == pytest.approx(now_s - 0.03)
    after = tracker.update(genuine_frame(now_s + 0.04, 3), now_s + 0.04)
    assert after.world is not None and after.world.ours[0].x_m == 0.0


def test_tracker_settings_are_checked_and_can_change_at_run_time():
    assert TrackerConfig(max_future_stamp_s=-1.0).validate() == [
        'max_future_stamp_s=-1.0 s must be >= 0']
    assert TrackerConfig(max_future_stamp_s=math.nan).validate()
    with pytest.raises(ValueError, match='max_future_stamp_s'):
        WorldTracker(max_future_stamp_s=math.inf)
    tracker = WorldTracker()
    tracker.configure(TrackerConfig(max_future_stamp_s=0.0))
    assert tracker.update(make_frame(10.01), 10.0).world is None
    assert tracker.update(make_frame(10.0), 10.0).world is not None
