"""The evaluation graph (sim, camera, vision, RF, robot node) on one seeded crossing: the Curve
schema with look-ahead reaches the goal without touching anyone, faster than the paper's
Traverse/Align robot on the same crossing (docs/results.md, navigation); and the arena plays the
same crossing as the graph does (the fidelity check of docs/results.md, "Arena", in make test)."""
import time

import pytest

from roboroos_bringup.variants import VARIANTS
from roboroos_eval.arena_graph import EvalArena
from roboroos_eval.engines import GraphOptions
from roboroos_eval.evaluator import EvalError
from roboroos_eval.graph import EvalGraph
from roboroos_eval.runs import run_navigation
from roboroos_eval.scenarios import navigation_suite
from roboroos_msgs.msg import RobotStatus

pytestmark = pytest.mark.graph


# A starved run is no trial of navigation. Vision keeps up with the 25 Hz camera on a machine that
# runs the graph in real time; alongside a whole match on this 2-core machine it fell to 13
# frames/s, the robot's packets to ~10 Hz, a placement was not seen within its 2 s and a crossing
# that never touches anyone at 25 Hz brushed a parked robot. Such an attempt is made again.
MIN_VISION_RATE_HZ = 20.0
ATTEMPTS = 3
# The arena against the graph on this crossing: the time to the goal and the aligns. Measured
# (2026-12-15): arena improved 2.90-3.00 s, paper 4.58-4.92 s over seeds 1-3; graph improved
# 2.4-2.8 s, paper 4.1-4.5 s.
FIDELITY_TIME_S = 1.0


def cross(variant, tmp_path, allocate_domain_id):
    """One seeded crossing run at real-time rates: (result, schemas used, vision rate Hz).

    An attempt during which vision ran below MIN_VISION_RATE_HZ does not count; if no attempt
    ran at rate the machine could not run the test (skip, with the rates); an error of an
    attempt that did run at rate fails the test.
    """
    trial = navigation_suite(seed=1, trials=1, moving=False)[0]
    options = GraphOptions(params=VARIANTS[variant])
    starved = []
    for attempt in range(ATTEMPTS):
        with EvalGraph(options, tmp_path / f'{variant}_{attempt}',
                       domain_id=allocate_domain_id()) as graph:
            started_s, frames = time.monotonic(), graph.evaluator.vision_frames
            try:
                result, recording = run_navigation(graph, trial)
                error = None
            except EvalError as raised:
                error = raised
            rate_hz = (graph.evaluator.vision_frames - frames) / (time.monotonic() - started_s)
        if rate_hz >= MIN_VISION_RATE_HZ:
            if error is not None:
                raise error
            return result, {status.schema for status in recording.statuses}, rate_hz
        starved.append(f'{rate_hz:.1f} Hz' + (f' ({error})' if error else ''))
    pytest.skip(f'{variant}: the machine could not run the graph in real time: vision at '
                f'{"; ".join(starved)} in {ATTEMPTS} attempts, below {MIN_VISION_RATE_HZ} Hz')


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
