"""A robot the packet reports unseen still blocks the grid for a while (unseen_keep_s; issue
15, moving robots; off by default: the paper's grid holds the robots seen in the frame)."""
from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator

ROBOT_ID = 2
ME = (-0.6, 0.0)
THEIRS = (0.0, 0.3)
PERIOD_NS = 40_000_000


def _packet(k: int, their_valid: bool) -> Packet:
    goal = field.world_to_cell(0.9, 0.0)
    robots = (RobotReport(0, ROBOT_ID, *ME, 0.0, True),
              RobotReport(1, 3, *THEIRS, 0.0, their_valid))
    return Packet(1 + k, 1_000_000_000 + k * PERIOD_NS, 0.1, robots, BallReport(1.0, -0.6, True),
                  (CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row),))


def _blocked(keep_s: float, seen: list[bool]) -> list[bool]:
    """Whether THEIRS's cell is blocked after each packet; seen[k]: valid in packet k."""
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, unseen_keep_s=keep_s), PathIntegrator())
    cell = field.world_to_cell(*THEIRS)
    blocked = []
    for k, valid in enumerate(seen):
        packet = _packet(k, valid)
        obstacles = brain.step(packet, packet.stamp_ns, False).obstacles
        blocked.append(bool(obstacles[cell.row, cell.col]))
    return blocked


def test_a_robot_lost_for_a_moment_stays_in_the_grid_for_the_time():
    # seen, then unseen for 5 packets (0.2 s) : kept for 0.1 s = the 2 packets after the last seen
    assert _blocked(0.1, [True, False, False, False, True]) == [True, True, True, False, True]


def test_off_the_paper_grid_drops_an_unseen_robot_at_once():
    assert _blocked(0.0, [True, False, False, True]) == [True, False, False, True]


def test_a_robot_never_seen_is_not_drawn():
    assert _blocked(1.0, [False, False]) == [False, False]


def test_a_negative_time_is_refused_by_name():
    assert any('unseen_keep_s' in e for e in CognitionConfig(unseen_keep_s=-0.5).validate())
