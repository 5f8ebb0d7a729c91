"""The evaluation graph (sim, camera, vision, RF, robot node) on one seeded crossing: the Curve
schema with look-ahead reaches the goal without touching anyone, faster than the paper's
Traverse/Align robot on the same crossing (docs/results.md, navigation)."""
import pytest

from roboroos_eval.graph import EvalGraph, GraphOptions
from roboroos_eval.runs import run_navigation
from roboroos_eval.scenarios import navigation_suite
from roboroos_eval.variants import VARIANTS
from roboroos_msgs.msg import RobotStatus

pytestmark = pytest.mark.graph


def cross(variant, tmp_path, domain_id):
    trial = navigation_suite(seed=1, trials=1, moving=False)[0]
    options = GraphOptions(params=VARIANTS[variant])
    with EvalGraph(options, tmp_path / variant, domain_id=domain_id) as graph:
        result, recording = run_navigation(graph, trial)
    schemas = {status.schema for status in recording.statuses}
    return result, schemas


def test_curve_with_look_ahead_crosses_without_contact_and_beats_the_paper_robot(
        tmp_path, allocate_domain_id):
    improved, improved_schemas = cross('improved', tmp_path, allocate_domain_id())
    assert improved.reached, f'improved robot did not reach the goal: {improved}'
    assert improved.collisions == 0, improved
    assert RobotStatus.SCHEMA_CURVE in improved_schemas
    paper, paper_schemas = cross('paper', tmp_path, allocate_domain_id())
    assert paper.reached, paper      # it may brush a parked robot (2 in 10 crossings measured)
    assert RobotStatus.SCHEMA_CURVE not in paper_schemas
    assert RobotStatus.SCHEMA_ALIGN in paper_schemas
    # measured on this crossing: improved 2.4-2.8 s, paper 4.1-4.5 s
    assert improved.time_s < paper.time_s - 0.5, (improved, paper)
    assert improved.aligns < paper.aligns
