"""A robot pinned against one of theirs backs off and reaches its goal (progress.py), on the
arena with the renderer and tracker: the jam traced on the graph, started where it was
(roboroos_eval.scenarios.PINNED). Without the check the robot drives on into the other robot
until the trial ends; tests/graph/test_pinned_robot.py runs the same on the graph."""
import pytest

from roboroos_bringup.variants import VARIANTS
from roboroos_eval.arena_graph import EvalArena
from roboroos_eval.engines import GraphOptions
from roboroos_eval.runs import run_navigation
from roboroos_eval.scenarios import PINNED, pinned_static_poses


def pinned_options(progress_time_s: float, seed: int | None = None) -> GraphOptions:
    """The improved robot with progress_time_s, their robots held where PINNED puts them."""
    params = {node: dict(values) for node, values in VARIANTS['improved'].items()}
    params['robot']['progress_time_s'] = progress_time_s
    params['opponents'] = {'static_poses': pinned_static_poses()}
    extra = {} if seed is None else {'seed': seed}
    return GraphOptions(params=params, opponents='static', **extra)


@pytest.mark.parametrize('progress_time_s', [0.0, 1.0])
def test_a_pinned_robot_reaches_only_when_it_backs_off(progress_time_s, tmp_path):
    with EvalArena(pinned_options(progress_time_s, seed=1), tmp_path) as arena:
        result, _ = run_navigation(arena, PINNED)
    if progress_time_s == 0.0:
        # the scenario must still jam the robot without the check, or it tests nothing
        assert not result.reached, f'no longer a jam without the check: {result}'
        return
    assert result.reached and result.time_s < 4.0, result
    assert result.collisions_ours == 0, result
