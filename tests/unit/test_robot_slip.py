"""Slipping wheels: path integration adds only the share of the encoders' motion that vision saw
the robot follow (cognition.Cognition._followed, path_integration.followed_shares;
slip_rotation_rad / slip_forward_m; 0, the default, adds all of it: the paper's section 3.3)."""
import math

import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator, Pose, _share

ROBOT_ID = 2
FRAME_NS = 40_000_000
AGE_S = 0.1
SPIN_RADPS = 5.0        # what the encoders report the wheels turning the robot at


def spin(integrator: PathIntegrator, until_ns: int, start_ns: int = 0) -> None:
    """Encoder samples every ms of a robot turning on the spot at SPIN_RADPS."""
    for t_ns in range(start_ns, until_ns + 1, 1_000_000):
        integrator.record(t_ns, 0.0, SPIN_RADPS * t_ns * 1e-9)


def test_motion_between_interpolates_and_needs_the_history():
    integrator = PathIntegrator(history_s=0.5)
    for k, t_ns in enumerate(range(0, 100_000_001, 10_000_000)):
        integrator.record(t_ns, 0.01 * k, 0.1 * k)        # 1 m/s, 10 rad/s in 10 ms steps
    forward, rotation = integrator.motion_between(15_000_000, 45_000_000)
    assert forward == pytest.approx(0.03) and rotation == pytest.approx(0.3)
    assert integrator.motion_between(-1, 45_000_000) is None            # before the history
    assert integrator.motion_between(90_000_000, 200_000_000)[1] == pytest.approx(0.1)


def test_scaled_compensation_adds_that_share_of_the_motion():
    integrator = PathIntegrator(history_s=0.5)
    spin(integrator, 200_000_000)
    vision = Pose(0.0, 0.0, 0.0)
    capture_ns = 100_000_000
    assert integrator.compensate(vision, capture_ns).heading_rad == pytest.approx(0.5)
    assert integrator.compensate(vision, capture_ns, 1.0, 0.5).heading_rad == pytest.approx(0.25)
    assert integrator.compensate(vision, capture_ns, 1.0, 0.0) == vision


def test_the_share_is_all_within_the_tolerance_and_clipped_beyond_it():
    assert _share(0.18, 0.2, 0.05) == 1.0               # agrees within 0.05 rad
    assert _share(0.05, 0.2, 0.05) == pytest.approx(0.25)
    assert _share(-0.1, 0.2, 0.05) == 0.0               # turned the other way: pushed round
    assert _share(0.3, 0.02, 0.05) == 1.0               # wheels still: pushed, not slipping
    assert _share(0.0, 0.2, 0.0) == 1.0                 # no check


def _packet(stamp_ns: int, heading_rad: float, others=()) -> Packet:
    goal = field.world_to_cell(0.5, 0.0)
    robots = (RobotReport(0, ROBOT_ID, -0.5, 0.0, heading_rad, True),
              *(RobotReport(1, i, x, y, 0.0, True) for i, (x, y) in enumerate(others)))
    return Packet(1 + stamp_ns // FRAME_NS, stamp_ns, AGE_S, robots, BallReport(1.2, 0.6, True),
                  (CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row),))


def _headings(config: CognitionConfig, seen_radps: float, others=()) -> list[float]:
    """Compensated headings of five packets 40 ms apart while the encoders report the robot
    spinning at SPIN_RADPS and vision sees it turn at seen_radps; their robots at others."""
    integrator = PathIntegrator(history_s=0.5)
    brain = Cognition(config, integrator)
    headings = []
    for k in range(5):
        now_ns = 400_000_000 + k * FRAME_NS
        spin(integrator, now_ns, now_ns - FRAME_NS if k else 0)
        capture_ns = now_ns - int(AGE_S * 1e9)
        packet = _packet(now_ns, field.wrap_angle(seen_radps * capture_ns * 1e-9), others)
        headings.append(brain.step(packet, now_ns, False).pose.heading_rad)
    return headings


def test_a_robot_whose_wheels_spin_in_place_is_not_turned_by_path_integration():
    stuck = CognitionConfig(robot_id=ROBOT_ID, slip_rotation_rad=0.05, slip_forward_m=0.01)
    # vision sees it not turn at all: after the first comparison the pose is vision's
    seen = _headings(stuck, 0.0)
    assert seen[1:] == pytest.approx([0.0] * 4, abs=1e-9)
    # with the check off the encoders' 0.5 rad over the 100 ms frame age are added
    paper = _headings(CognitionConfig(robot_id=ROBOT_ID), 0.0)
    assert paper == pytest.approx([SPIN_RADPS * AGE_S] * 5)
    # a robot that follows its wheels is compensated in full, check or not
    following = _headings(stuck, SPIN_RADPS)
    expected = [field.wrap_angle(SPIN_RADPS * (0.4 + k * 0.04)) for k in range(5)]
    assert following == pytest.approx(expected, abs=1e-6)


def test_with_a_contact_distance_only_a_robot_beside_another_is_checked():
    near = CognitionConfig(robot_id=ROBOT_ID, slip_rotation_rad=0.05, slip_contact_m=0.2)
    alone = _headings(near, 0.0)
    assert alone == pytest.approx([SPIN_RADPS * AGE_S] * 5)        # nobody near: all motion
    pressed = _headings(near, 0.0, others=[(-0.35, 0.0)])          # theirs 0.15 m away
    assert pressed[1:] == pytest.approx([0.0] * 4, abs=1e-9)


def test_bad_slip_values_are_refused_naming_the_field():
    errors = CognitionConfig(slip_rotation_rad=-0.1, slip_forward_m=math.inf,
                             slip_contact_m=-1.0).validate()
    for name in ('slip_rotation_rad', 'slip_forward_m', 'slip_contact_m'):
        assert any(name in e for e in errors), (name, errors)
