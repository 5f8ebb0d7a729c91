"""Who caused a contact and who touched the ball last (roboroos_bringup.match_metrics), on
synthetic ground truth: the numbers the tournament table's own-goal and contact columns count."""
from roboroos_bringup.match_metrics import summarise, touches_ball
from roboroos_common import field, stamps
from roboroos_msgs.msg import RefereeState, RobotObservation, RobotStatus, VisionFrame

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
