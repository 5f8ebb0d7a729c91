"""WorldTracker: bad frames (NaN, missing, off-field, out of order) keep the last good data."""
import math

from roboroos_common.vocabulary import Team
from roboroos_maps.world import BallObs, FrameObs, RobotObs, WorldTracker


def make_robot(team=Team.OURS, robot_id=1, x_m=0.0, y_m=0.0, heading_rad=0.0, valid=True):
    return RobotObs(team, robot_id, x_m, y_m, heading_rad, valid)


def make_frame(stamp_s, robots=(), ball=None, frame_number=0):
    return FrameObs(stamp_s, frame_number, tuple(robots), ball or BallObs(0.1, 0.2))


def full_team(x_m=0.0):
    return [make_robot(team, i, x_m=x_m + 0.1 * i, y_m=0.05 * i)
            for team in (Team.OURS, Team.THEIRS) for i in range(5)]


def test_good_frame_gives_fresh_poses():
    result = WorldTracker().update(make_frame(10.0, full_team()))
    assert result.problems == ()
    assert result.missing == ()
    assert result.world.ours[2].x_m == 0.2 and result.world.ours[2].age_s == 0.0
    assert result.world.theirs[4].y_m == 0.2
    assert result.world.ball.x_m == 0.1


def test_nan_pose_keeps_last_good_with_growing_age_and_names_the_field():
    tracker = WorldTracker()
    tracker.update(make_frame(10.0, full_team()))
    robots = full_team(x_m=0.3)
    robots[2] = make_robot(Team.OURS, 2, x_m=math.nan)
    result = tracker.update(make_frame(10.04, robots))
    assert any('robots[2] (ours 2).x=nan' in p for p in result.problems)
    assert result.world.ours[2].x_m == 0.2
    assert math.isclose(result.world.ours[2].age_s, 0.04)
    assert result.world.ours[1].x_m == 0.4 and result.world.ours[1].age_s == 0.0


def test_missing_robot_and_ball_keep_last_good_and_are_reported_missing():
    tracker = WorldTracker()
    tracker.update(make_frame(10.0, full_team()))
    robots = full_team(x_m=0.3)
    robots[7] = make_robot(Team.THEIRS, 2, valid=False)
    result = tracker.update(make_frame(10.08, robots[:9], ball=BallObs(0.5, 0.0, valid=False)))
    assert result.problems == ()
    assert 'robots[7] (theirs 2)' in result.missing
    assert 'theirs 4 (not listed)' in result.missing
    assert 'ball' in result.missing
    assert result.world.theirs[2].x_m == 0.2 and math.isclose(result.world.theirs[2].age_s, 0.08)
    assert math.isclose(result.world.theirs[4].age_s, 0.08)
    assert result.world.ball.x_m == 0.1 and math.isclose(result.world.ball.age_s, 0.08)


def test_off_field_pose_is_rejected():
    tracker = WorldTracker(position_tolerance_m=0.05)
    tracker.update(make_frame(1.0, [make_robot(x_m=0.5)]))
    result = tracker.update(make_frame(1.04, [make_robot(x_m=3.0)]))
    assert any('robots[0] (ours 1).(x, y)=(3.000, 0.000) m is outside' in p
               for p in result.problems)
    assert result.world.ours[1].x_m == 0.5


def test_ball_inside_a_goal_is_accepted_beyond_it_rejected():
    tracker = WorldTracker()
    inside = tracker.update(make_frame(1.0, ball=BallObs(1.45, 0.1)))
    assert inside.problems == () and inside.world.ball.x_m == 1.45
    beyond = tracker.update(make_frame(1.04, ball=BallObs(1.45, 0.5)))
    assert any(p.startswith('ball.') for p in beyond.problems)
    assert beyond.world.ball.y_m == 0.1


def test_out_of_order_frame_is_ignored_and_ages_stay_honest():
    tracker = WorldTracker()
    tracker.update(make_frame(10.0, full_team(), frame_number=1))
    tracker.update(make_frame(10.08, full_team(x_m=0.2), frame_number=3))
    late = tracker.update(make_frame(10.04, full_team(x_m=0.9), frame_number=2))
    assert late.world is None
    assert 'out of order' in late.problems[0] and 'header.stamp=10.040' in late.problems[0]
    assert tracker.last_stamp_s == 10.08
    robots = full_team(x_m=0.4)
    robots[0] = make_robot(Team.OURS, 0, valid=False)
    after = tracker.update(make_frame(10.12, robots, frame_number=4))
    assert after.world.ours[0].x_m == 0.2       # from frame 3, not the late frame 2
    assert math.isclose(after.world.ours[0].age_s, 0.04)


def test_bad_ids_teams_duplicates_and_non_finite_stamp():
    tracker = WorldTracker()
    result = tracker.update(make_frame(1.0, [make_robot(robot_id=7), make_robot(team=5),
                                             make_robot(robot_id=1, x_m=0.1),
                                             make_robot(robot_id=1, x_m=0.9)]))
    assert any('robots[0].id=7' in p for p in result.problems)
    assert any('robots[1].team=5' in p for p in result.problems)
    assert any('robots[3] (ours 1): duplicate' in p for p in result.problems)
    assert result.world.ours[1].x_m == 0.1
    assert tracker.update(make_frame(math.nan)).world is None


def test_robot_in_a_goal_mouth_is_off_the_table_like_the_robots_packet_check():
    tracker = WorldTracker(position_tolerance_m=0.05)
    tracker.update(make_frame(1.0, [make_robot(x_m=1.2)]))
    result = tracker.update(make_frame(1.04, [make_robot(x_m=1.5)]))
    assert result.problems and result.world.ours[1].x_m == 1.2
    edge = tracker.update(make_frame(1.08, [make_robot(x_m=1.40)]))
    assert edge.problems == () and edge.world.ours[1].x_m == 1.40
