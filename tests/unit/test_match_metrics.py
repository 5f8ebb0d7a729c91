"""Who caused a contact and who touched the ball last (roboroos_bringup.match_metrics), on
synthetic ground truth: the numbers the tournament table's own-goal and contact columns count."""
import math

from roboroos_bringup.match_metrics import summarise, touches_ball
from roboroos_common import field, stamps
from roboroos_common.vocabulary import CommandKind
from roboroos_msgs.msg import (
    CommandList,
    PlannerCommand,
    RefereeState,
    RobotObservation,
    RobotStatus,
    VisionFrame,
)

GROUND_TRUTH = '/sim/ground_truth'
REFEREE = '/referee/state'


def frame(t_s, robots, ball_xy):
    msg = VisionFrame()
    msg.header.stamp = stamps.time_msg_s(t_s)
    msg.robots = [RobotObservation(team=team, id=robot_id, x=x, y=y, heading=0.0, valid=True)
                  for team, robot_id, x, y in robots]
    msg.ball.x, msg.ball.y = ball_xy
    return msg


def referee(t_s, ours, theirs):
    msg = RefereeState(stage=1, half=1, score_ours=ours, score_theirs=theirs)
    msg.header.stamp = stamps.time_msg_s(t_s)
    return msg


def test_a_contact_is_caused_by_the_robot_that_closed_faster():
    """Ours drives into a parked one of theirs at 1 m/s (caused by ours, hard); then one of
    theirs drives into a parked one of ours (not ours). Footprints within 4 mm: the studies'
    contact (roboroos_common.contacts)."""
    truth = []
    for k in range(40):
        t = k * 0.02
        ours_x = -0.5 + 1.0 * min(t, 0.4)          # stops at -0.1, against theirs at 0.0
        theirs_x = 1.5 - 1.0 * max(t - 0.4, 0.0)   # from 0.4 s toward ours parked at 1.0
        truth.append(frame(t, [(0, 1, ours_x, 0.0), (1, 3, 0.0, 0.0),
                               (0, 2, 1.0, 0.0), (1, 4, theirs_x, 0.0)], (0.0, -1.0)))
    summary = summarise({GROUND_TRUTH: list(enumerate(truth))}, robot_count=5)
    assert summary.collisions_with_opponents == summary.robot_contacts == 2
    assert summary.contacts_caused_by_ours == summary.hard_contacts_caused_by_ours == 1
    # the hard one described: when, who, what it reported doing (no status: said so), where
    [hard] = summary.hard_contacts
    assert hard.startswith('0.4 s: ours 1 (no status yet) into theirs 3 at 1.00 m/s')
    assert hard.endswith('at (-0.14, +0.00) m'), hard
    kicking = RobotStatus(robot_id=1, mode=RobotStatus.MODE_KICK, kick_case=1)
    kicking.header.stamp = stamps.time_msg_s(0.1)
    summary = summarise({GROUND_TRUTH: list(enumerate(truth)),
                         '/robot_1/status': [(0, kicking)]}, robot_count=5)
    assert summary.hard_contacts[0].startswith('0.4 s: ours 1 (kick, kick case 1) into theirs 3')
    # the same drive at 0.4 m/s is a contact ours caused, not a hard one; a touch between two of
    # ours is one ours caused
    slow = [frame(k * 0.02, [(0, 1, -0.3 + 0.4 * min(k * 0.02, 0.6), 0.0), (1, 3, 0.0, 0.0),
                             (0, 2, 0.38 - 0.4 * min(k * 0.02, 0.6), 0.6),
                             (0, 3, 0.0, 0.6)], (0.0, -1.0)) for k in range(40)]
    summary = summarise({GROUND_TRUTH: list(enumerate(slow))}, robot_count=5)
    assert (summary.robot_contacts, summary.collisions_with_opponents,
            summary.contacts_caused_by_ours, summary.hard_contacts_caused_by_ours) == (2, 1, 2, 0)


def test_a_goal_against_us_last_touched_by_ours_is_an_own_goal():
    """Ours touches the ball at 0.5 s and it rolls into our goal (goal at 2 s): an own goal.
    Then theirs touches it last before their second goal: not an own goal."""
    truth = []
    for k in range(300):
        t = k * 0.02
        if t < 3.0:
            ball = (-0.3 - 0.5 * max(t - 0.5, 0.0), 0.0)
            robots = [(0, 2, -0.3 + field.ROBOT_LENGTH_M / 2 + field.BALL_RADIUS_M
                       if t <= 0.5 else 0.5, 0.0), (1, 1, 0.8, 0.5)]
        else:
            ball = (-0.3 - 0.5 * max(t - 3.5, 0.0), 0.4)
            robots = [(0, 2, 0.5, -0.5), (1, 1, -0.3 + field.ROBOT_LENGTH_M / 2
                                          + field.BALL_RADIUS_M if t <= 3.5 else 0.8, 0.4)]
        truth.append(frame(t, robots, ball))
    recording = {GROUND_TRUTH: list(enumerate(truth)),
                 REFEREE: [(0, referee(0.0, 0, 0)), (1, referee(2.0, 0, 1)),
                           (2, referee(5.0, 0, 2))]}
    summary = summarise(recording, robot_count=5)
    assert (summary.score_theirs, summary.own_goals) == (2, 1)


def test_touching_the_ball_is_its_surface_near_the_box_on_any_side():
    robot = RobotObservation(x=0.0, y=0.0, heading=0.0)
    ball = frame(0.0, [], (0.0, 0.0)).ball
    reach = field.BALL_RADIUS_M + 0.005
    for x, y, touches in ((field.ROBOT_LENGTH_M / 2 + reach, 0.0, True),
                          (0.0, field.ROBOT_WIDTH_M / 2 + reach, True),
                          (0.0, field.ROBOT_WIDTH_M / 2 + reach + 0.01, False),
                          (field.ROBOT_LENGTH_M / 2 + 0.02, field.ROBOT_WIDTH_M / 2 + 0.02,
                           True),
                          (field.ROBOT_LENGTH_M / 2 + 0.03, field.ROBOT_WIDTH_M / 2 + 0.03,
                           False)):
        ball.x, ball.y = x, y
        assert touches_ball(robot, ball) is touches, (x, y)


def test_a_hostile_ground_truth_frame_is_left_out_not_fatal():
    """The fuzz suite publishes frames with team 52 and missing robots on the ground-truth
    topic; the recording holds them, and the summary counts without them."""
    truth = [frame(k * 0.02, [(0, 1, -0.5 + 1.0 * min(k * 0.02, 0.4), 0.0), (1, 3, 0.0, 0.0)],
                   (0.0, -1.0)) for k in range(40)]
    hostile = frame(0.31, [(52, 1, 0.0, 0.0), (1, 3, 0.0, 0.0)], (0.0, 0.0))
    truncated = frame(0.33, [(0, 1, 5.0, 5.0)], (0.0, 0.0))
    recording = {GROUND_TRUTH: list(enumerate(truth[:16] + [hostile, truncated] + truth[16:])),
                 REFEREE: [(0, referee(0.0, 0, 0)), (1, referee(0.5, 0, 1))]}
    summary = summarise(recording, robot_count=5)
    assert summary.collisions_with_opponents == summary.contacts_caused_by_ours == 1
    assert summary.own_goals == 0


COMMANDS = '/maps/commands'
STATUS_1 = '/robot_1/status'
CONTACT_X_M = field.ROBOT_LENGTH_M / 2 + field.BALL_RADIUS_M   # front touching the ball


def command_list(t_s, robot_id, kind, x, y):
    msg = CommandList()
    msg.header.stamp = stamps.time_msg_s(t_s)
    msg.commands = [PlannerCommand(robot_id=robot_id, command=kind, x=x, y=y)]
    return msg


def kick_status(chosen_s, mode=RobotStatus.MODE_KICK, frame_age_s=0.1):
    """Robot 1 entering kick case 1 at chosen_s (its pose_stamp), acting on a frame captured
    frame_age_s before."""
    msg = RobotStatus(robot_id=1, mode=mode, kick_case=1, frame_age=frame_age_s)
    msg.header.stamp = stamps.time_msg_s(chosen_s + 0.01)
    msg.pose_stamp = stamps.time_msg_s(chosen_s)
    return msg


def kick_truth(angle_rad, hit_s=0.3, touch=True, ball_speed_mps=0.8, theirs_xy=(1.5, 1.0)):
    """Robot 1 (heading 0) at rest until its front meets the ball at hit_s (or stops 0.1 m
    short, touch False); the ball at (0, 0) then rolls off at angle_rad."""
    truth = []
    for k in range(60):
        t = k * 0.02
        gap_m = 0.0 if touch else 0.1
        robot_x = -CONTACT_X_M - gap_m - 0.5 * max(hit_s - t, 0.0)
        run = ball_speed_mps * max(t - hit_s, 0.0) if touch else 0.0
        ball = (run * math.cos(angle_rad), run * math.sin(angle_rad))
        truth.append(frame(t, [(0, 1, min(robot_x, ball[0] - CONTACT_X_M - gap_m), ball[1]),
                               (1, 2, *theirs_xy)], ball))
    return list(enumerate(truth))


def test_a_kick_is_measured_from_the_hit_against_the_target_the_robot_acted_on():
    """Kick case 1 chosen at 0.2 s on the frame captured at 0.1 s (target straight ahead);
    MAPS replans at 0.25 s, after the kick started, toward (0, 1). The ball leaves the front
    at 10 deg: the kick at the hit errs by 10 deg, measured against the target acted on."""
    commands = [(0, command_list(0.1, 1, CommandKind.KICK, 2.0, 0.0)),
                (1, command_list(0.25, 1, CommandKind.KICK, 0.0, 1.0))]
    recording = {GROUND_TRUTH: kick_truth(math.radians(10.0)), COMMANDS: commands,
                 STATUS_1: [(0, kick_status(0.2))]}
    summary = summarise(recording, robot_count=5)
    assert summary.kicks_hit == 1 and summary.kicks_missed == summary.kicks_contested == 0
    assert abs(summary.kick_hit_error_deg_median - 10.0) < 0.5
    assert abs(summary.kick_hit_error_deg_p95 - 10.0) < 0.5
    # the 0.3 s measure from the start takes the later plan: ~80 deg
    assert summary.kick_error_deg_median > 70.0
    # a robot acting on the later list (its frame captured after 0.25 s) is judged by it
    recording[STATUS_1] = [(0, kick_status(0.28, frame_age_s=0.02))]
    summary = summarise(recording, robot_count=5)
    assert summary.kicks_hit == 1 and abs(summary.kick_hit_error_deg_median - 80.0) < 0.5


def test_kicks_that_miss_or_pin_the_ball_and_keeper_clears_are_counted_apart():
    commands = [(0, command_list(0.1, 1, CommandKind.KICK, 2.0, 0.0))]
    missed = {GROUND_TRUTH: kick_truth(0.0, touch=False), COMMANDS: commands,
              STATUS_1: [(0, kick_status(0.2))]}
    summary = summarise(missed, robot_count=5)
    assert (summary.kicks_missed, summary.kicks_hit) == (1, 0)
    assert summary.kick_hit_error_deg_median is None
    pinned = dict(missed, **{GROUND_TRUTH: kick_truth(0.0, ball_speed_mps=0.01)})
    summary = summarise(pinned, robot_count=5)
    assert (summary.kicks_pinned, summary.kicks_missed, summary.kicks_hit) == (1, 0, 0)
    keeper = dict(missed, **{GROUND_TRUTH: kick_truth(0.0),
                             STATUS_1: [(0, kick_status(0.2, RobotStatus.MODE_GOALKEEPER))]})
    summary = summarise(keeper, robot_count=5)
    assert (summary.keeper_clears, summary.kicks_hit) == (1, 0)
    # a kick toward a GOTO (the command acted on is no KICK) is not measured
    goto = dict(missed, **{GROUND_TRUTH: kick_truth(0.0),
                           COMMANDS: [(0, command_list(0.1, 1, CommandKind.GOTO, 3, 4))]})
    assert summarise(goto, robot_count=5).kicks_hit == 0


def test_a_contested_kick_keeps_its_error_and_is_counted():
    """One of theirs stands where the ball rolls at 0.1 m in: it touches the ball within the
    window, and the kick's error still counts."""
    commands = [(0, command_list(0.1, 1, CommandKind.KICK, 2.0, 0.0))]
    theirs_x = 0.06 + field.ROBOT_LENGTH_M / 2 + field.BALL_RADIUS_M
    recording = {GROUND_TRUTH: kick_truth(math.radians(30.0), theirs_xy=(theirs_x, 0.03)),
                 COMMANDS: commands, STATUS_1: [(0, kick_status(0.2))]}
    summary = summarise(recording, robot_count=5)
    assert (summary.kicks_hit, summary.kicks_contested) == (1, 1)
    assert abs(summary.kick_hit_error_deg_median - 30.0) < 0.5


def test_a_non_finite_ground_truth_frame_does_not_break_the_kick_measures():
    """The fuzz suite's CI run published a ground-truth frame with an infinite heading while a
    kick was measured: the report crashed in the front-touch test (math.cos). The frame is left
    out (match_metrics._whole_frames) and the kick is measured as without it."""
    commands = [(0, command_list(0.1, 1, CommandKind.KICK, 2.0, 0.0))]
    truth = kick_truth(math.radians(10.0))
    hostile = frame(0.21, [(0, 1, -0.2, 0.0), (1, 2, 1.5, 1.0)], (0.0, 0.0))
    hostile.robots[0].heading = math.inf
    nan_ball = frame(0.23, [(0, 1, -0.2, 0.0), (1, 2, 1.5, 1.0)], (math.nan, 0.0))
    frames = [m for _, m in truth]   # 20 ms apart: the kick chosen at 0.2 s, the hit at 0.3 s
    with_hostile = frames[:11] + [hostile] + frames[11:12] + [nan_ball] + frames[12:]
    for ground_truth in (truth, list(enumerate(with_hostile))):
        summary = summarise({GROUND_TRUTH: ground_truth, COMMANDS: commands,
                             STATUS_1: [(0, kick_status(0.2))]}, robot_count=5)
        assert summary.kicks_hit == 1 and summary.kicks_missed == 0
        assert abs(summary.kick_hit_error_deg_median - 10.0) < 0.5
