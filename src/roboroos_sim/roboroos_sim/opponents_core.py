"""What the opponents' control loop decides each tick, whoever drives it (no ROS, no clock).

opponents_node (wall clock over DDS) and the arena (simulated clock) call the same decisions:
- no referee heard yet while follow_referee: every robot stopped. Not heard yet is not "no
  referee": discovery of a referee started after the opponents can take seconds on a busy
  machine, and playing meanwhile moves the ball before a kickoff;
- no ground truth, or ground truth older than ground_truth_timeout_s: every robot stopped and
  its controller reset;
- otherwise the team's strategy and controllers (opponents.OpponentTeam.step), obeying the
  referee's stage when follow_referee.
Times are seconds on the caller's clock (the node: time.monotonic).
"""
from dataclasses import dataclass

from roboroos_common import field
from roboroos_sim.opponents import STOPPED, OpponentTeam, WheelPwm, make_strategy
from roboroos_sim.parameters import OpponentsNodeConfig
from roboroos_sim.referee import RefereeState, WorldState

WAITING_FOR_REFEREE = 'waiting for the referee'
STALE_GROUND_TRUTH = 'ground truth stale'


@dataclass(frozen=True)
class ControlOutput:
    """PWM per robot id and, when every robot is stopped for it, why ('' while playing)."""

    commands: dict[int, WheelPwm]
    stopped_because: str = ''
    ground_truth_age_s: float = 0.0


def make_team(config: OpponentsNodeConfig) -> OpponentTeam:
    """The strategy and controllers the config names."""
    return OpponentTeam(make_strategy(config.strategy, config.strategy_config()),
                        config.controller_config())


class OpponentsCore:
    """Their team's latest inputs and the decision of each control tick."""

    def __init__(self, config: OpponentsNodeConfig):
        self.config = config
        self.team = make_team(config)
        self._world: WorldState | None = None
        self._world_received_s = -float('inf')
        self.referee: RefereeState | None = None

    def configure(self, config: OpponentsNodeConfig) -> None:
        """A runtime update: a new team from the new strategy settings."""
        self.config, self.team = config, make_team(config)

    def on_world(self, world: WorldState, now_s: float) -> None:
        """Ground truth received at now_s."""
        self._world, self._world_received_s = world, now_s

    def on_referee(self, state: RefereeState) -> bool:
        """A referee state; True when its announcement differs from the last one."""
        changed = self.referee is None or not state.same_announcement(self.referee)
        self.referee = state
        return changed

    def tick(self, now_s: float, dt_s: float) -> ControlOutput:
        """The PWM of every robot for this control tick (dt_s: time since the last one)."""
        config = self.config
        if config.follow_referee and self.referee is None:
            return ControlOutput(self._all_stopped(), WAITING_FOR_REFEREE)
        age_s = now_s - self._world_received_s
        if self._world is None or age_s > config.ground_truth_timeout_s:
            for controller in self.team.controllers.values():
                controller.reset()
            return ControlOutput(self._all_stopped(), STALE_GROUND_TRUTH, age_s)
        referee = self.referee if config.follow_referee else None
        return ControlOutput(self.team.step(self._world, referee, dt_s), '', age_s)

    @staticmethod
    def _all_stopped() -> dict[int, WheelPwm]:
        return {robot_id: STOPPED for robot_id in range(field.TEAM_SIZE)}
