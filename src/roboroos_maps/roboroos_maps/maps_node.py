"""maps_node: the MAPS team planner as a ROS node (paper section 2.3).

Subscribes /vision/frame (VisionFrame) and /referee/state (RefereeState); for every accepted vision
frame publishes /maps/commands (CommandList, header.stamp = the frame's capture stamp, frame_number
copied) and, at most field_rate_hz, /maps/potential_field (OccupancyGrid, frame 'field', the team
potential scaled 0..100, forbidden cells 100). A shell over maps_core.MapsCore (ROS-free; the
arena drives the same object): the planning itself is planner.Planner; bad input is filtered by
world.WorldTracker (last good data, honest ages) and logged here, throttled.
"""
import math
import sys
import time

from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node

from roboroos_common import topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, watch_config
from roboroos_maps import conversions
from roboroos_maps.maps_core import MapsCore
from roboroos_maps.parameters import MapsNodeConfig
from roboroos_msgs.msg import CommandList, RefereeState, VisionFrame


class MapsNode(Node):
    """Vision frame + referee state in, one CommandList per frame and a field grid out."""

    def __init__(self):
        super().__init__('maps_node')
        self.config = declare_config(self, MapsNodeConfig)
        self.core = MapsCore(self.config)
        self._last_reason = ''
        self._last_field_s = -math.inf
        watch_config(self, lambda: self.config, self._apply_config)
        self.commands_pub = self.create_publisher(CommandList, topics.MAPS_COMMANDS, 10)
        self.field_pub = self.create_publisher(OccupancyGrid, topics.MAPS_FIELD, 1)
        self.create_subscription(VisionFrame, topics.VISION_FRAME, self.on_frame, 10)
        self.create_subscription(RefereeState, topics.REFEREE_STATE, self.on_referee, 10)

    def _apply_config(self, config) -> None:
        self.config = config
        self.core.configure(config)

    def on_referee(self, msg: RefereeState) -> None:
        view, problem = conversions.referee_from_msg(msg)
        if view is None:
            self.get_logger().warning(f'/referee/state rejected: {problem}; keeping the last '
                                      'state', throttle_duration_sec=self.config.log_throttle_s)
            return
        self.core.referee = view

    def on_frame(self, msg: VisionFrame) -> None:
        try:
            frame = conversions.frame_from_msg(msg)
        except (TypeError, ValueError) as error:
            self.core.on_malformed()
            self.get_logger().warning(f'/vision/frame {msg.frame_number} malformed: {error}',
                                      throttle_duration_sec=self.config.log_throttle_s)
            return
        # the wall clock the capture stamps are on (docs/architecture.md, Timing model)
        planned = self.core.on_frame(frame, time.time())
        result = planned.update
        if result.problems:
            self.get_logger().warning(
                f'/vision/frame {msg.frame_number}: ' + '; '.join(result.problems),
                throttle_duration_sec=self.config.log_throttle_s)
        if result.missing:
            self.get_logger().info(
                f'/vision/frame {msg.frame_number}: not seen: ' + ', '.join(result.missing)
                + ' (last good data used while fresh)',
                throttle_duration_sec=self.config.log_throttle_s)
        plan = planned.plan
        if plan is None:
            return
        self.commands_pub.publish(conversions.command_list_msg(plan, msg.header.stamp,
                                                               msg.frame_number))
        if plan.reason != self._last_reason:
            self.get_logger().info(f'planner: {plan.reason} (kicker {plan.kicker_id})')
            self._last_reason = plan.reason
        now_s = time.monotonic()
        if now_s - self._last_field_s >= 1.0 / self.config.field_rate_hz:
            self._last_field_s = now_s
            self.publish_field(msg.header.stamp)

    def publish_field(self, stamp) -> None:
        self.field_pub.publish(conversions.occupancy_grid_msg(
            self.core.field_grid(), self.config.field_resolution_m, stamp))


def main(args=None):
    sys.exit(run_node(MapsNode, args))


if __name__ == '__main__':
    main()
