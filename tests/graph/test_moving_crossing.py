"""The evaluation graph (sim, camera, vision, RF, robot node, opponents) with one of their
robots driving across our robot's path while ours crosses the field (issue 15, moving robots):
ours reaches its goal and does not drive into anybody hard (docs/results.md, navigation;
contacts split by closing speed as the studies do, roboroos_common.contacts)."""
import math

import pytest
from real_time_runs import navigate_at_rate

from roboroos_bringup import match_metrics
from roboroos_bringup.variants import VARIANTS
from roboroos_common import contacts, field
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_eval.engines import GraphOptions
from roboroos_eval.scenarios import PARKED_THEIRS, THEIR_KEEPER, NavigationTrial

pytestmark = pytest.mark.graph

CROSSER_START = (0.1, -0.5, math.pi / 2.0)
CROSSER_TARGET = (0.1, 0.4)       # the static strategy drives it there at 0.8 m/s, and holds
# ours from x = -0.9 to the goal cell at x = 0.9 along y = 0: at x = 0.1 after ~1.2 s; theirs
# is on y = 0 after ~0.7 s and clear of our line (0.19 m) after ~1 s
TRIAL = NavigationTrial('crossing', (-0.9, 0.0, 0.0), field.world_to_cell(0.9, 0.0),
                        (RobotPose(Team.THEIRS, 1, *CROSSER_START), *PARKED_THEIRS[1:]), True)


def static_poses() -> list[float]:
    """Their keeper and robots 2-4 hold their places; robot 1 drives across."""
    poses = {0: (THEIR_KEEPER.x_m, THEIR_KEEPER.y_m, THEIR_KEEPER.heading_rad),
             1: (*CROSSER_TARGET, math.pi / 2.0)}
    poses.update({p.robot_id: (p.x_m, p.y_m, p.heading_rad) for p in PARKED_THEIRS[1:]})
    return [value for robot_id in range(field.TEAM_SIZE) for value in poses[robot_id]]


# their robot (heading +y, its half length along y) is clear of the band our robot sweeps along
# y = 0 (its half width either side) beyond this distance from the line
CLEAR_OF_OUR_PATH_M = (field.ROBOT_LENGTH_M + field.ROBOT_WIDTH_M) / 2.0


def crossed_our_line(recording) -> bool:
    """Their robot 1 went from clear of our path on one side (y < 0) to clear of it on the
    other (it may steer round ours on the way, so it need not reach its target before ours
    reaches the goal)."""
    trail = recording.robots.get((Team.THEIRS, 1), [])
    return (bool(trail) and min(s.y_m for s in trail) < -CLEAR_OF_OUR_PATH_M
            and max(s.y_m for s in trail) > CLEAR_OF_OUR_PATH_M)


def test_a_robot_driving_across_our_path_is_not_driven_into(tmp_path, allocate_domain_id):
    params = dict(VARIANTS['improved'])
    params['opponents'] = {'static_poses': static_poses()}
    options = GraphOptions(params=params, opponents='static')
    result, recording, _ = navigate_at_rate(options, TRIAL, tmp_path, allocate_domain_id,
                                            'crossing')
    assert crossed_our_line(recording), recording.robots.get((Team.THEIRS, 1), [])[-1:]
    assert result.reached, result
    # Their robot meets ours in about half the runs (7 of 15 on 2026-12-24, each at about
    # 1.7 s, theirs closing at 0.04-0.47 m/s, ours at 0.18 m/s or less or moving away), and
    # who is the faster at such a meeting is a few cm/s either way: one CI run of this test
    # found ours the faster. What must not happen is ours driving into it: the match
    # summary's hard contact (match_metrics.HARD_CONTACT_MPS), every contact in the message.
    ours = recording.robots[(Team.OURS, 1)]
    episodes = contacts.contact_episodes(ours, {f'{team.label} {i}': trail for (team, i), trail
                                                in recording.robots.items()
                                                if (team, i) != (Team.OURS, 1)})
    met = [(round(c.t_s - ours[0].t_s, 2), c.other, round(c.ours_closing_mps, 3),
            round(c.theirs_closing_mps, 3)) for c in episodes]
    assert not [c for c in episodes if c.ours_drove_in
                and c.ours_closing_mps > match_metrics.HARD_CONTACT_MPS], \
        f'ours drove into a robot (s, whom, ours m/s, theirs m/s): {met}; {result}'
