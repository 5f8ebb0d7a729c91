"""The engines a trial runs on (no rclpy): what runs.py asks of one, and choosing one by name.

Two engines run the same nodes' cores with the same match parameters (config/match.yaml, so an
evaluation measures what a match plays): graph.EvalGraph starts each node as its own process and
waits on the wall clock; arena_graph.EvalArena runs them on the arena's simulated clock in this
process (roboroos_arena, docs/arena.md), deterministic for a seed. Both take GraphOptions, build
their nodes with node_specs, feed an evaluator.Evaluator and offer the waits below; the studies'
--engine flag (add_engine_argument) picks one.
"""
import argparse
import math
from abc import ABC, abstractmethod
from dataclasses import dataclass, field, replace
from pathlib import Path

from roboroos_bringup import match_config
from roboroos_common import kickoff, stamps
from roboroos_common.vocabulary import RobotPose, Stage, Team
from roboroos_msgs.msg import PlannerCommand, VisionFrame

from .evaluator import EvalError, Evaluator
from .metrics import Sample
from .scenarios import EVAL_ROBOT_ID

ENGINES = ('arena', 'graph')
# the nodes an evaluation runs: MAPS and the referee are played by the evaluator
EVAL_NODES = ('sim', 'camera', 'vision', 'rf', 'robot')


@dataclass(frozen=True)
class GraphOptions:
    """Which nodes and parameters: the match config's, with these changes."""

    # node key of config/match.yaml ('robot' is the robot under test) -> parameters under the
    # node's names, e.g. {'robot': {'look_ahead_cells': 3}, 'rf': {'delay_mean_s': 0.07}}
    params: dict[str, dict] = field(default_factory=dict)
    opponents: str | None = None                        # None: no opponents node (they stand)
    seed: int = 1
    config_path: Path | None = None
    # the arena engine's vision (roboroos_arena ArenaSettings.vision): 'render' (renderer and
    # tracker) or 'model' (ground truth with the tracker's measured noise); the graph renders
    arena_vision: str = 'render'


def eval_config(options: GraphOptions) -> match_config.MatchConfig:
    """The match config with the options' seed and opponents, and only the evaluation's nodes."""
    path = options.config_path or match_config.default_config_path()
    config = match_config.with_overrides(match_config.load_config(path),
                                         {'seed': options.seed, 'opponents': options.opponents})
    wanted = set(EVAL_NODES) | ({'opponents'} if options.opponents else set())
    return replace(config, nodes={key: entry for key, entry in config.nodes.items()
                                  if key in wanted})


def node_specs(options: GraphOptions, config: match_config.MatchConfig, scenario: Path,
               run_id: str) -> list[match_config.NodeSpec]:
    """The validated node specs of config: one robot node (EVAL_ROBOT_ID), the options' params
    on top of the config's, the sim starting from scenario."""
    specs = []
    for spec in match_config.build_node_specs(config, run_id):
        if spec.key.startswith('robot_') and spec.key != f'robot_{EVAL_ROBOT_ID}':
            continue
        node = 'robot' if spec.key == f'robot_{EVAL_ROBOT_ID}' else spec.key
        extra = dict(options.params.get(node, {}))
        if node == 'sim':
            extra['scenario'] = str(scenario)
        specs.append(replace(spec, params=dict(spec.params, **extra)))
    return match_config.validate_nodes(specs)


def write_start_scenario(log_dir: Path) -> Path:
    """The sim starts with everyone where vision expects them before any kickoff (the kickoff
    formation with nobody kicking), so vision names our identical robots right."""
    lines = ['name: evaluation_start', 'description: kickoff formation, nobody kicking',
             'ball: {x_m: 0.0, y_m: 0.0}', 'robots:']
    lines += [f'  - {{team: {Team(p.team).name.lower()}, id: {p.robot_id}, x_m: {p.x_m}, '
              f'y_m: {p.y_m}, heading_rad: {p.heading_rad}}}'
              for p in kickoff.kickoff_formation(None)]
    log_dir.mkdir(parents=True, exist_ok=True)
    path = log_dir / 'start_scenario.yaml'
    path.write_text('\n'.join(lines) + '\n')
    return path


class EvalEngine(ABC):
    """Start the engine, offer place/command/record and waits on its clock; always stop it."""

    def __init__(self, options: GraphOptions, log_dir: Path):
        self.options = options
        self.log_dir = Path(log_dir)
        self.evaluator = Evaluator()

    def __enter__(self) -> 'EvalEngine':
        try:
            self.start()
        except BaseException:
            self.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # --- what each engine does its own way ----------------------------------------------------

    @abstractmethod
    def start(self) -> None:
        """Bring the nodes up; return once ground truth, vision and the robot's status flow."""

    @abstractmethod
    def close(self) -> None:
        """Stop everything start() began (safe after a failed start)."""

    @abstractmethod
    def wait_until(self, condition, timeout_s: float, period_s: float = 0.02) -> bool:
        """Poll condition() every period_s (s) of the engine's clock: True once it holds, False
        after timeout_s (s)."""

    @abstractmethod
    def sleep(self, duration_s: float) -> None:
        """Let duration_s (s) of the engine's clock pass."""

    @abstractmethod
    def place(self, robots: list[RobotPose], ball: tuple[float, ...] | None = None,
              timeout_s: float = 5.0) -> None:
        """Move robots and the ball (x, y[, vx, vy]) by hand; EvalError if refused."""

    @abstractmethod
    def announce(self, stage: Stage) -> None:
        """Play referee: PLACEMENT stops the opponents while robots are moved by hand."""

    # --- shared -------------------------------------------------------------------------------

    def wait_for(self, condition, timeout_s: float, what: str, period_s: float = 0.02) -> None:
        if not self.wait_until(condition, timeout_s, period_s):
            raise EvalError(f'no {what} within {timeout_s:.0f} s (logs in {self.log_dir})')

    def command(self, command: int, x: float = 0.0, y: float = 0.0) -> None:
        self.evaluator.command = PlannerCommand(robot_id=EVAL_ROBOT_ID, command=command,
                                                x=float(x), y=float(y))

    def started(self) -> bool:
        """Ground truth, vision frames and the robot's status have all arrived."""
        evaluator = self.evaluator
        return (evaluator.latest_truth is not None and evaluator.latest_vision is not None
                and evaluator.latest_status is not None)

    def truth_pose(self, team: Team, robot_id: int) -> Sample | None:
        frame = self.evaluator.latest_truth
        return _find(frame, team, robot_id) if frame is not None else None

    def wait_seen_at(self, team: Team, robot_id: int, x_m: float, y_m: float,
                     tolerance_m: float = 0.03, timeout_s: float = 5.0) -> None:
        """Until vision reports the robot within tolerance_m of (x, y)."""
        def seen():
            frame = self.evaluator.latest_vision
            pose = _find(frame, team, robot_id) if frame is not None else None
            return pose is not None and math.hypot(pose.x_m - x_m, pose.y_m - y_m) < tolerance_m
        self.wait_for(seen, timeout_s,
                      f'vision of {team.name.lower()} {robot_id} at ({x_m:.2f}, {y_m:.2f})')

    def wait_ball_seen_at(self, x_m: float, y_m: float, tolerance_m: float = 0.03,
                          timeout_s: float = 5.0) -> None:
        """Until vision reports the ball within tolerance_m of (x, y)."""
        def seen():
            frame = self.evaluator.latest_vision
            return frame is not None and frame.ball.valid and math.hypot(
                frame.ball.x - x_m, frame.ball.y - y_m) < tolerance_m
        self.wait_for(seen, timeout_s, f'vision of the ball at ({x_m:.2f}, {y_m:.2f})')

    def wait_stopped(self, timeout_s: float = 3.0, speed_mps: float = 0.02) -> None:
        """Until the robot under test stands still in the ground truth (two poses 0.1 s of
        polling apart)."""
        last = [None]

        def still():
            pose = self.truth_pose(Team.OURS, EVAL_ROBOT_ID)
            previous, last[0] = last[0], pose
            if previous is None or pose is None:
                return False
            dt = max(pose.t_s - previous.t_s, 1e-3)
            moved = math.hypot(pose.x_m - previous.x_m, pose.y_m - previous.y_m)
            return pose.t_s > previous.t_s and moved / dt < speed_mps
        self.wait_for(still, timeout_s, 'robot at rest', period_s=0.1)


def _find(frame: VisionFrame, team: Team, robot_id: int) -> Sample | None:
    for robot in frame.robots:
        if robot.team == team and robot.id == robot_id and robot.valid \
                and math.isfinite(robot.x):
            return Sample(stamps.to_s(frame.header.stamp), robot.x, robot.y, robot.heading)
    return None


def engine_class(name: str) -> type[EvalEngine]:
    """The engine called name (ENGINES). Imported here: only the graph needs rclpy."""
    if name == 'arena':
        from .arena_graph import EvalArena
        return EvalArena
    if name == 'graph':
        from .graph import EvalGraph
        return EvalGraph
    raise ValueError(f'engine {name!r} is not one of {", ".join(ENGINES)}')


def add_engine_argument(parser: argparse.ArgumentParser, arena_vision: bool = False) -> None:
    """The studies' --engine flag (default arena); with arena_vision also --arena-vision."""
    parser.add_argument('--engine', choices=ENGINES, default='arena',
                        help="'arena': simulated time in this process, deterministic for a seed "
                             "(default); 'graph': every node its own process, in real time")
    if not arena_vision:
        return
    parser.add_argument('--arena-vision', choices=('render', 'model'), default='render',
                        help="the arena's vision: 'render' (camera renderer and tracker, as the "
                             "graph; default) or 'model' (ground truth with the tracker's "
                             'measured noise and misses, roboroos_arena/vision_model.py)')
