"""A robot pinned against one of theirs backs off and reaches its goal (progress.py), on the
arena with the renderer and tracker: the jam traced on the graph (docs/results.md, "Moving
robots", the graph test's run that did not reach), started where it was. Without the check the
robot drives on into the other robot until the trial ends."""
import math

import pytest

from roboroos_bringup.variants import VARIANTS
from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_eval.arena_graph import EvalArena
from roboroos_eval.engines import GraphOptions
from roboroos_eval.runs import run_navigation
from roboroos_eval.scenarios import PARKED_THEIRS, THEIR_KEEPER, NavigationTrial

# ground truth of the traced run at 4 s: theirs parked across our front, ours facing it
THEIRS_PARKED = (0.105, 0.413, 2.86)
OURS_PINNED = (0.097, 0.27, 1.0)
JAM = NavigationTrial('jam', OURS_PINNED, field.world_to_cell(0.9, 0.0),
                      (RobotPose(Team.THEIRS, 1, *THEIRS_PARKED), *PARKED_THEIRS[1:]), True)


def static_poses() -> list[float]:
    poses = {0: (THEIR_KEEPER.x_m, THEIR_KEEPER.y_m, THEIR_KEEPER.heading_rad),
             1: THEIRS_PARKED}
    poses.update({p.robot_id: (p.x_m, p.y_m, p.heading_rad) for p in PARKED_THEIRS[1:]})
    return [value for robot_id in range(field.TEAM_SIZE) for value in poses[robot_id]]


def jam(progress_time_s: float, tmp_path):
    params = {node: dict(values) for node, values in VARIANTS['improved'].items()}
    params['robot']['progress_time_s'] = progress_time_s
    params['opponents'] = {'static_poses': static_poses()}
    with EvalArena(GraphOptions(params=params, opponents='static', seed=1), tmp_path) as arena:
        return run_navigation(arena, JAM)


@pytest.mark.parametrize('progress_time_s', [0.0, 1.0])
def test_a_pinned_robot_reaches_only_when_it_backs_off(progress_time_s, tmp_path):
    result, recording = jam(progress_time_s, tmp_path)
    if progress_time_s == 0.0:
        # the scenario must still jam the robot without the check, or it tests nothing
        assert not result.reached, f'no longer a jam without the check: {result}'
        return
    assert result.reached and result.time_s < 4.0, result
    assert result.collisions_ours == 0, result
    assert math.isfinite(result.efficiency), result
