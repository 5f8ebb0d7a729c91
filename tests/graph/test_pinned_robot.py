"""The evaluation graph with our robot pinned against one of theirs, started where the traced
jam was (roboroos_eval.scenarios.PINNED; docs/results.md, "No progress: back off"): robot_node
sees no progress, backs off and reaches its goal without driving into anybody hard. Before the
no-progress check (progress.py, the improved variant's progress_time_s) it drove on into the
other robot until the trial ended."""
import pytest
from real_time_runs import navigate_at_rate

from roboroos_bringup import match_metrics
from roboroos_bringup.variants import VARIANTS
from roboroos_common import contacts
from roboroos_eval.engines import GraphOptions
from roboroos_eval.runs import ME
from roboroos_eval.scenarios import PINNED, pinned_static_poses

pytestmark = pytest.mark.graph


def test_a_pinned_robot_backs_off_and_reaches_its_goal(tmp_path, allocate_domain_id):
    params = dict(VARIANTS['improved'])
    assert params['robot']['progress_time_s'] > 0.0
    params['opponents'] = {'static_poses': pinned_static_poses()}
    result, recording, _ = navigate_at_rate(GraphOptions(params=params, opponents='static'),
                                            PINNED, tmp_path, allocate_domain_id, 'pinned')
    logs = ''.join(path.read_text() for path in tmp_path.glob('pinned_*/robot_1_robot.log'))
    # the deterministic check that the backup is what frees it is the arena's
    # (tests/unit/test_progress_arena.py); here the robot must get out on the real graph
    backups = logs.count('no progress for')
    assert result.reached, f'{result}; backups logged: {backups}'
    ours = recording.robots[ME]
    others = {f'{team.label} {i}': trail for (team, i), trail in recording.robots.items()
              if (team, i) != ME}
    hard = [c for c in contacts.contact_episodes(ours, others)
            if c.ours_drove_in and c.ours_closing_mps > match_metrics.HARD_CONTACT_MPS]
    assert not hard, f'{hard}; backups logged: {backups}'
