"""One navigation trial on the evaluation graph at real-time rates, for the graph tests.

A starved run is no trial of navigation. Vision keeps up with the 25 Hz camera on a machine that
runs the graph in real time; alongside a whole match on this 2-core machine it fell to 13
frames/s, the robot's packets to ~10 Hz, a placement was not seen within its 2 s and a crossing
that never touches anyone at 25 Hz brushed a parked robot. Such an attempt is made again.
"""
import time

import pytest

from roboroos_eval.evaluator import EvalError
from roboroos_eval.graph import EvalGraph
from roboroos_eval.runs import run_navigation

MIN_VISION_RATE_HZ = 20.0
ATTEMPTS = 3


def navigate_at_rate(options, trial, folder, allocate_domain_id, label: str):
    """(result, recording, vision rate Hz) of one trial run at real-time rates.

    An attempt during which vision ran below MIN_VISION_RATE_HZ does not count; if no attempt
    ran at rate the machine could not run the test (skip, with the rates); an error of an
    attempt that did run at rate fails the test.
    """
    starved = []
    for attempt in range(ATTEMPTS):
        with EvalGraph(options, folder / f'{label}_{attempt}',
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
            return result, recording, rate_hz
        starved.append(f'{rate_hz:.1f} Hz' + (f' ({error})' if error else ''))
    pytest.skip(f'{label}: the machine could not run the graph in real time: vision at '
                f'{"; ".join(starved)} in {ATTEMPTS} attempts, below {MIN_VISION_RATE_HZ} Hz')
