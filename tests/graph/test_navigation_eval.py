"""The evaluation graph (sim, camera, vision, RF, robot node) on one seeded crossing: the Curve
schema with look-ahead reaches the goal without touching anyone, faster than the paper's
Traverse/Align robot on the same crossing (docs/results.md, navigation); and the arena plays the
same crossing as the graph does (the fidelity check of docs/results.md, "Arena", in make test)."""
import pytest
from real_time_runs import navigate_at_rate

from roboroos_bringup.variants import VARIANTS
from roboroos_eval.arena_graph import EvalArena
from roboroos_eval.engines import GraphOptions
from roboroos_eval.runs import run_navigation
from roboroos_eval.scenarios import navigation_suite
from roboroos_msgs.msg import RobotStatus

pytestmark = pytest.mark.graph


# The arena against the graph on this crossing: the time to the goal and the aligns. Measured
# (2026-12-15): arena improved 2.90-3.00 s, paper 4.58-4.92 s over seeds 1-3; graph improved
# 2.4-2.8 s, paper 4.1-4.5 s.
FIDELITY_TIME_S = 1.0


def cross(variant, tmp_path, allocate_domain_id):
    """One seeded crossing run at real-time rates (real_time_runs.navigate_at_rate): (result,
    schemas used, vision rate Hz)."""
    trial = navigation_suite(seed=1, trials=1, moving=False)[0]
    result, recording, rate_hz = navigate_at_rate(GraphOptions(params=VARIANTS[variant]), trial,
                                                  tmp_path, allocate_domain_id, variant)
    return result, {status.schema for status in recording.statuses}, rate_hz


def test_curve_with_look_ahead_crosses_without_contact_and_beats_the_paper_robot(
        tmp_path, allocate_domain_id):
    improved, improved_schemas, rate_hz = cross('improved', tmp_path, allocate_domain_id)
    assert improved.reached, (rate_hz, improved)
    assert improved.collisions == 0, (rate_hz, improved)
    assert RobotStatus.SCHEMA_CURVE in improved_schemas
    paper, paper_schemas, _ = cross('paper', tmp_path, allocate_domain_id)
    assert paper.reached, paper      # it may brush a parked robot (2 in 10 crossings measured)
    assert RobotStatus.SCHEMA_CURVE not in paper_schemas
    assert RobotStatus.SCHEMA_ALIGN in paper_schemas
    # measured on this crossing: improved 2.4-2.8 s, paper 4.1-4.5 s
    assert improved.time_s < paper.time_s - 0.5, (improved, paper)
    assert improved.aligns < paper.aligns
    for variant, on_graph in (('improved', improved), ('paper', paper)):
        with EvalArena(GraphOptions(params=VARIANTS[variant]), tmp_path / f'arena_{variant}') \
                as arena:
            on_arena, _ = run_navigation(arena, navigation_suite(seed=1, trials=1,
                                                                 moving=False)[0])
        assert on_arena.reached, (variant, on_arena)
        assert abs(on_arena.time_s - on_graph.time_s) <= FIDELITY_TIME_S, \
            (variant, on_arena, on_graph)
