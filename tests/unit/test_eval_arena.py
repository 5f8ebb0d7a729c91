"""The evaluation on the arena (roboroos_eval.arena_graph.EvalArena): a crossing and a kick run
to sane metrics in simulated time, the same trial twice gives the same recording, a bad
placement is refused by name, and no rclpy is imported on the way (docs/results.md)."""
import argparse
import subprocess
import sys

import pytest

from roboroos_bringup.variants import VARIANTS
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_eval.arena_graph import EvalArena
from roboroos_eval.engines import GraphOptions, add_engine_argument, engine_class
from roboroos_eval.evaluator import EvalError
from roboroos_eval.runs import ME, run_kick, run_navigation
from roboroos_eval.scenarios import kicking_suite, navigation_suite
from roboroos_msgs.msg import RobotStatus

CROSSING = navigation_suite(seed=1, trials=1, moving=False)[0]


def cross(variant: str, tmp_path, seed: int = 1):
    with EvalArena(GraphOptions(params=VARIANTS[variant], seed=seed), tmp_path) as arena:
        return run_navigation(arena, CROSSING)


def test_a_crossing_reaches_the_goal_and_the_curve_beats_the_paper_robot(tmp_path):
    improved, recording = cross('improved', tmp_path)
    assert improved.reached and improved.collisions == 0, improved
    assert 0.7 < improved.efficiency <= 1.0, improved
    assert improved.path_m >= improved.shortest_m - 0.05, improved
    assert RobotStatus.SCHEMA_CURVE in {status.schema for status in recording.statuses}
    # packets at the camera's 25 Hz less the channel's losses, over the whole crossing
    assert len(recording.packets) > 20 * improved.time_s, len(recording.packets)
    paper, recording = cross('paper', tmp_path)
    assert paper.reached, paper
    assert RobotStatus.SCHEMA_ALIGN in {status.schema for status in recording.statuses}
    # on the graph: improved 2.4-2.8 s, paper 4.1-4.5 s on this crossing
    assert improved.time_s < paper.time_s - 0.5, (improved, paper)
    assert improved.aligns < paper.aligns


def test_a_misaligned_kick_aligns_then_kicks_at_the_goal(tmp_path):
    trial = next(t for t in kicking_suite(seed=1, trials_per_start=1)
                 if t.start_kind == 'misaligned')
    options = GraphOptions(params=dict(VARIANTS['improved'], sim={'ground_truth_rate_hz': 100.0}))
    with EvalArena(options, tmp_path) as arena:
        result, recording = run_kick(arena, trial)
    assert result.kicked and result.first_case == 2, result
    assert abs(result.error_deg) < 5.0, result
    assert 0.0 < result.time_s < 2.0 and 0.5 < result.ball_speed_mps < 1.5, result
    assert len(recording.ball) > 100 * result.time_s     # 100 Hz ground truth


def test_the_same_trial_twice_is_the_same_and_another_seed_is_not(tmp_path):
    first, first_recording = cross('improved', tmp_path)
    again, again_recording = cross('improved', tmp_path)
    assert first == again
    assert first_recording.robots == again_recording.robots
    assert first_recording.ball == again_recording.ball
    assert [p for _, p in first_recording.packets] == [p for _, p in again_recording.packets]
    _, other_recording = cross('improved', tmp_path, seed=2)    # other camera noise, RF draws
    assert other_recording.robots[ME] != first_recording.robots[ME]


def test_a_placement_the_world_refuses_is_an_eval_error_naming_it(tmp_path):
    with EvalArena(GraphOptions(), tmp_path) as arena:
        with pytest.raises(EvalError, match='placement refused.*9'):
            arena.place([RobotPose(Team.OURS, 9, 0.0, 0.0, 0.0)])


def test_the_engine_flag_defaults_to_the_arena_and_the_arena_needs_no_rclpy():
    parser = argparse.ArgumentParser()
    add_engine_argument(parser)
    assert engine_class(parser.parse_args([]).engine) is EvalArena
    with pytest.raises(SystemExit):
        parser.parse_args(['--engine', 'gazebo'])
    # a fresh interpreter: this one may have imported rclpy for other tests
    imports = 'import sys, roboroos_eval.arena_graph, roboroos_eval.runs'
    result = subprocess.run([sys.executable, '-c', f'{imports}; print(sorted(sys.modules))'],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    assert "'rclpy'" not in result.stdout, 'the arena evaluation imported rclpy'
