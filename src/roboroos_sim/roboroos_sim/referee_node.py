"""Referee node: runs roboroos_sim.referee on the wall clock over the simulator's ground truth.

Subscribes /sim/ground_truth (roboroos_msgs/VisionFrame), publishes /referee/state
(roboroos_msgs/RefereeState) at publish_rate_hz and on every change (reliable, transient local,
depth 1: a late joiner gets the current state), and calls /sim/place_objects asynchronously for
kickoff formations and drop balls. Goals, restarts and drop balls are logged.
"""
import dataclasses
import sys
import time

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data

from roboroos_common import topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, watch_config
from roboroos_common.vocabulary import Stage
from roboroos_msgs.msg import RefereeState as RefereeStateMsg
from roboroos_msgs.msg import VisionFrame
from roboroos_msgs.srv import PlaceObjects
from roboroos_sim import opponent_conversions as conversions
from roboroos_sim.parameters import RefereeNodeConfig
from roboroos_sim.placements import Placement
from roboroos_sim.referee import Referee

STATE_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.TRANSIENT_LOCAL)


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
