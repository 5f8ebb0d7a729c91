"""The evaluation on the arena: the graph's nodes as cores on a simulated clock (no rclpy).

The same nodes as graph.EvalGraph (engines.node_specs: sim, camera, vision, RF, robot
EVAL_ROBOT_ID, opponents for moving obstacles), built into one roboroos_arena.engine.Arena.
The evaluator plays MAPS as the arena's command_source and sees ground truth, the robot's status
and its packets through the arena's publish, so a trial records what it records on the graph.
Every wait steps the arena's simulated time (1 ms a step), polled at the same periods as the
graph's waits; nothing reads a clock, so the same seed gives the same trials.

The latencies the graph incurs for real (roboroos_arena/config.py, docs/arena.md) are those of
the evaluation's graph, not a match's: without MAPS, the referee, the opponents and four robot
nodes the machine is lighter loaded and the evaluation answers a frame at once. Measured on the
graph over the first four static crossings of the paper robot (seed 1): a vision frame reaches
the evaluation 32.7 ms after its capture (median; p95 38.4 ms; a match's defaults give 58 ms),
the packets' frame age is 103 ms on average for the channel's 70 ms mean delay (so the command
list reaches RF within about 1 ms), and a packet reaches a subscriber 1.0 ms after its stamp.
The capture-to-frame time is split between camera and vision as in a match's (39 : 19 ms).
"""
import dataclasses
from pathlib import Path

from roboroos_arena.config import ArenaSettings, arena_config
from roboroos_arena.engine import Arena
from roboroos_common import topics
from roboroos_common.vocabulary import RobotPose, Stage
from roboroos_sim.placements import Placement

from .engines import EvalEngine, GraphOptions, eval_config, node_specs, write_start_scenario
from .evaluator import EvalError
from .scenarios import EVAL_ROBOT_ID

_NAMESPACE = topics.robot_namespace(EVAL_ROBOT_ID)
EVAL_LATENCIES = dataclasses.replace(ArenaSettings(), camera_delay_s=0.022, vision_delay_s=0.002,
                                     maps_delay_s=0.001, receive_delay_s=0.001)


class EvalArena(EvalEngine):
    """An EvalGraph whose nodes are the arena's cores, on simulated time."""

    def __init__(self, options: GraphOptions, log_dir: Path):
        super().__init__(options, log_dir)
        self.arena: Arena | None = None
        evaluator = self.evaluator
        self._subscribers = {topics.GROUND_TRUTH: evaluator.on_truth,
                             f'{_NAMESPACE}/{topics.ROBOT_STATUS}': evaluator.on_status,
                             f'{_NAMESPACE}/{topics.RF_PACKET}': evaluator.on_packet}

    def start(self, timeout_s: float = 60.0) -> None:
        config = eval_config(self.options)
        specs = node_specs(self.options, config, write_start_scenario(self.log_dir),
                           run_id='eval_arena')
        settings = dataclasses.replace(EVAL_LATENCIES, vision=self.options.arena_vision)
        self.arena = Arena(arena_config(config, settings, specs=specs),
                           publish=self._publish, command_source=self.evaluator.on_vision)
        self.wait_for(self.started, timeout_s, 'ground truth, vision frames and robot status')

    def close(self) -> None:
        self.arena = None

    def _publish(self, topic: str, msg, time_ns: int) -> None:
        subscriber = self._subscribers.get(topic)
        if subscriber is not None:
            subscriber(msg)

    def wait_until(self, condition, timeout_s: float, period_s: float = 0.02) -> bool:
        period_ns = round(period_s * 1e9)
        next_poll_ns = [self.arena.now_ns]

        def polled() -> bool:
            if self.arena.now_ns < next_poll_ns[0]:
                return False
            next_poll_ns[0] += period_ns
            return condition()
        return self.arena.run_until(polled, timeout_s)

    def sleep(self, duration_s: float) -> None:
        self.arena.run_until(lambda: False, duration_s)

    def announce(self, stage: Stage) -> None:
        self.arena.announce(stage)

    def place(self, robots: list[RobotPose], ball: tuple[float, ...] | None = None,
              timeout_s: float = 5.0) -> None:
        pending = self.arena.place(Placement(
            robots=tuple(robots), ball_xy_m=None if ball is None else tuple(ball[:2]),
            ball_velocity_mps=tuple(ball[2:]) if ball is not None and ball[2:] else (0.0, 0.0)))
        self.wait_for(pending.done, timeout_s, 'placement applied')
        if not pending.succeeded():
            raise EvalError(f'placement refused: {pending.message()}')
