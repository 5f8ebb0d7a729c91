"""The kick's ball moved on by the frame age and its looser aim near another robot
(kicking.ball_now, kicking.aligned_tolerance_rad): off by default, each decision when on."""
import math

import pytest

from roboroos_common import field
from roboroos_robot import kicking, navigation, parameters
from roboroos_robot.kicking import KickCase
from roboroos_robot.path_integration import Pose

NAV = navigation.NavConfig()
TARGET = (field.FIELD_LENGTH_M / 2.0, 0.0)
PAPER = kicking.KickConfig(kick_aligned_tolerance_rad=math.radians(3.0))
AGED = kicking.KickConfig(kick_ball_age_compensation=True)
CONTEST = kicking.KickConfig(kick_aligned_tolerance_rad=math.radians(3.0),
                             kick_contest_distance_m=0.2,
                             kick_contest_tolerance_rad=math.radians(8.0))


def test_a_rolling_ball_is_moved_on_by_the_frame_age_only_when_on_and_rolling():
    rolling = (0.0, 0.4)                       # across the kick line at 0.4 m/s
    assert kicking.ball_now((0.3, 0.0), rolling, 0.1, kicking.KickConfig()) == (0.3, 0.0)
    assert kicking.ball_now((0.3, 0.0), rolling, 0.1, AGED) == pytest.approx((0.3, 0.04))
    assert kicking.ball_now((0.3, 0.0), (0.0, 0.1), 0.1, AGED) == (0.3, 0.0)   # below 0.15
    assert kicking.ball_now((0.3, 0.0), rolling, 0.0, AGED) == (0.3, 0.0)


def test_a_robot_behind_where_the_ball_is_now_kicks_where_the_paper_would_not():
    """The ball reported at (0.3, 0) 0.1 s ago rolls across at 0.4 m/s: it is 4 cm on, beyond
    the zone's 3.5 cm; a robot behind where it is now is in the zone only with the compensation.
    """
    rolling = (0.0, 0.4)
    robot = Pose(0.3 - AGED.kick_standoff_m, 0.04, kicking.kick_direction((0.3, 0.04), TARGET))
    paper = kicking.decide(robot, (0.3, 0.0), rolling, TARGET, False, kicking.KickConfig(), NAV,
                           ball_age_s=0.1)
    aged = kicking.decide(robot, (0.3, 0.0), rolling, TARGET, False, AGED, NAV, ball_age_s=0.1)
    assert paper.case != KickCase.KICK
    assert aged.case == KickCase.KICK


def test_near_another_robot_the_kick_goes_at_the_looser_aim():
    """Aimed 5 deg off: the 3 deg tolerance aligns; with another robot 0.15 m from the ball
    the contest tolerance of 8 deg kicks; that robot 0.25 m away: aligns again."""
    ball = (0.3, 0.0)
    robot = Pose(0.3 - PAPER.kick_standoff_m, 0.0, math.radians(5.0))
    near, far = ((0.45, 0.05),), ((0.55, 0.0, 0.0, 0.0),)
    assert kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, PAPER, NAV,
                          near).case == KickCase.ALIGN
    assert kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, CONTEST, NAV,
                          near).case == KickCase.KICK
    assert kicking.decide(robot, ball, (0.0, 0.0), TARGET, False, CONTEST, NAV,
                          far).case == KickCase.ALIGN
    assert kicking.aligned_tolerance_rad(ball, near, PAPER) == PAPER.kick_aligned_tolerance_rad


def test_bad_values_are_refused_by_name_and_the_node_declares_them():
    errors = kicking.KickConfig(kick_contest_distance_m=-0.1,
                                kick_contest_tolerance_rad=-1.0).validate()
    assert any('kick_contest_distance_m' in e for e in errors)
    assert any('kick_contest_tolerance_rad' in e for e in errors)
    names = {f.name for f in parameters.RobotConfig.__dataclass_fields__.values()}
    assert {'kick_ball_age_compensation', 'kick_contest_distance_m',
            'kick_contest_tolerance_rad'} <= names
