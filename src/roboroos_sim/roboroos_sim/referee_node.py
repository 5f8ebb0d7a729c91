"""Referee node: runs roboroos_sim.referee on the wall clock over the simulator's ground truth.

Subscribes /sim/ground_truth (roboroos_msgs/VisionFrame), publishes /referee/state
(roboroos_msgs/RefereeState) at publish_rate_hz and on every change (reliable, transient local,
depth 1: a late joiner gets the current state), and calls /sim/place_objects asynchronously for
kickoff formations and drop balls. Goals, restarts and drop balls are logged.
"""
import dataclasses
import sys
import time
from dataclasses import dataclass

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from roboroos_common import topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, param, watch_config
from roboroos_common.vocabulary import Side, Stage, Team
from roboroos_msgs.msg import RefereeState as RefereeStateMsg
from roboroos_msgs.msg import VisionFrame
from roboroos_msgs.srv import PlaceObjects
from roboroos_sim import opponent_conversions as conversions
from roboroos_sim.placements import Placement
from roboroos_sim.referee import Referee, RefereeConfig

STATE_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)


def _side_named(label: str) -> Side:
    """The side 'ours' or 'theirs' names (NONE for any other word)."""
    try:
        return Team.from_label(label).side
    except ValueError:
        return Side.NONE


@dataclass(frozen=True)
class RefereeNodeConfig:
    half_length_s: float = param(60.0, 'Playing time of one half (s); the clock runs in PLAY only')
    halves: int = param(2, 'Number of halves')
    kickoff_first: str = param('ours', "Side kicking off the first half: 'ours' or 'theirs'")
    goal_debounce_s: float = param(0.05, 'Ball must stay fully in a goal this long to count (s)')
    goal_pause_s: float = param(1.0, 'HALT after a goal before the placement (s)')
    placement_s: float = param(1.0, 'PLACEMENT stage length: time for the sim to place (s)')
    half_time_s: float = param(3.0, 'HALF_TIME pause (s)')
    kickoff_timeout_s: float = param(10.0, 'KICKOFF turns into PLAY after this long (s)')
    kickoff_move_m: float = param(0.05, 'Ball displacement that ends a kickoff (m)')
    stuck_timeout_s: float = param(10.0, 'Ball below stuck_speed_mps this long: drop ball (s)')
    stuck_speed_mps: float = param(0.02, 'Ball speed below which it counts as stuck (m/s)')
    drop_pause_s: float = param(0.5, 'HALT before a drop ball placement, and after a simulator '
                                     'restart in PLAY or KICKOFF (s)')
    drop_clearance_m: float = param(0.20, 'Robots are moved this far from a dropped ball (m)')
    place_robots: bool = param(True, 'Place robots in kickoff formation (else only the ball)')
    restart_backstep_frames: int = param(
        10, 'Ground-truth frame numbers further than this from the numbering followed start a '
            'new numbering; one below it is a simulator restart (frames)')
    restart_confirm_s: float = param(
        0.2, 'A new frame numbering must count up this long, with no frame of the old one, to '
             'replace it (s)')
    auto_start: bool = param(True, 'Start the match when ground truth arrives; setting it true '
                                   'later starts a match waiting in PRE_GAME')
    publish_rate_hz: float = param(10.0, 'Periodic /referee/state rate (Hz)')
    ground_truth_timeout_s: float = param(0.5, 'Ground truth older than this freezes the clock (s)')

    def core(self) -> RefereeConfig:
        names = {f.name for f in dataclasses.fields(RefereeConfig)} - {'kickoff_first'}
        return RefereeConfig(kickoff_first=_side_named(self.kickoff_first),
                             **{name: getattr(self, name) for name in names})

    def validate(self) -> list[str]:
        errors = []
        if _side_named(self.kickoff_first) == Side.NONE:
            errors.append(f"kickoff_first {self.kickoff_first!r} must be 'ours' or 'theirs'")
            return errors
        errors += self.core().validate()
        if not 0.1 <= self.publish_rate_hz <= 100.0:
            errors.append(f'publish_rate_hz {self.publish_rate_hz} must be in [0.1, 100] Hz')
        if not self.ground_truth_timeout_s > 0.0:
            errors.append(f'ground_truth_timeout_s {self.ground_truth_timeout_s} must be > 0 s')
        return errors


class RefereeNode(Node):
    def __init__(self):
        super().__init__('referee_node')
        self.config = declare_config(self, RefereeNodeConfig)
        self.referee = Referee(self.config.core())
        self._world = None
        self._world_received_s = -float('inf')
        self._published = None
        self._pending_placement: Placement | None = None
        self._publisher = self.create_publisher(RefereeStateMsg, topics.REFEREE_STATE, STATE_QOS)
        self._place_client = self.create_client(PlaceObjects, topics.PLACE_OBJECTS)
        self.create_subscription(VisionFrame, topics.GROUND_TRUTH, self._on_ground_truth,
                                 qos_profile_sensor_data)
        self._timer = self.create_timer(1.0 / self.config.publish_rate_hz, self._on_timer)
        watch_config(self, lambda: self.config, self._apply_config)
        self._publish(self.referee.state)

    def _apply_config(self, config: RefereeNodeConfig) -> None:
        self.config = config
        self.referee.reconfigure(config.core())
        if config.auto_start and self._world is not None:
            self.referee.start()

    def _on_ground_truth(self, msg: VisionFrame) -> None:
        now = time.monotonic()
        try:
            self._world = conversions.world_from_frame(msg, time_s=now)
        except conversions.BadGroundTruthError as error:
            self.get_logger().warning(f'ignoring ground truth: {error}',
                                      throttle_duration_sec=2.0)
            return
        self._world_received_s = now
        if self.config.auto_start and self.referee.state.stage == Stage.PRE_GAME:
            self.referee.start()
        self._judge(now)

    def _on_timer(self) -> None:
        now = time.monotonic()
        if self._world is not None:
            age_s = now - self._world_received_s
            if age_s <= self.config.ground_truth_timeout_s:
                self._judge(now)
            else:
                self.get_logger().warning(
                    f'ground truth is {age_s:.2f} s old (limit '
                    f'{self.config.ground_truth_timeout_s} s): clock stopped',
                    throttle_duration_sec=5.0)
        if self._pending_placement is not None:
            if self.referee.state.stage == Stage.PLACEMENT:
                self._request_placement(self._pending_placement)
            else:
                self._pending_placement = None
        self._publish(self.referee.state)

    def _judge(self, now: float) -> None:
        output = self.referee.update(dataclasses.replace(self._world, time_s=now))
        state = output.state
        for event in output.events:
            self.get_logger().info(
                f'{event}: half {state.half}, {state.score_ours}:{state.score_theirs}, '
                f'{state.time_left_s:.1f} s left, stage {state.stage.name}')
        if output.placement is not None:
            self._request_placement(output.placement)
        if self._published is None or not state.same_announcement(self._published):
            self._publish(state)

    def _request_placement(self, placement: Placement) -> None:
        if not self._place_client.service_is_ready():
            if self._pending_placement is None:
                self.get_logger().warning(
                    f'{topics.PLACE_OBJECTS} not available: placement deferred')
            self._pending_placement = placement
            return
        self._pending_placement = None
        future = self._place_client.call_async(conversions.placement_to_request(placement))
        future.add_done_callback(self._on_placed)

    def _on_placed(self, future) -> None:
        try:
            response = future.result()
        except Exception as error:  # the service call itself failed (service went away)
            self.get_logger().error(f'{topics.PLACE_OBJECTS} call failed: {error}')
            return
        if not response.success:
            self.get_logger().error(f'{topics.PLACE_OBJECTS} refused: {response.message}')

    def _publish(self, state) -> None:
        self._publisher.publish(conversions.referee_to_msg(
            state, self.get_clock().now().to_msg()))
        self._published = state


def main(args=None):
    sys.exit(run_node(RefereeNode, args))


if __name__ == '__main__':
    main()
