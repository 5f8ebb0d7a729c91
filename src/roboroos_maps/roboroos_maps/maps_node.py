"""maps_node: the MAPS team planner as a ROS node (paper section 2.3).

Subscribes /vision/frame (VisionFrame) and /referee/state (RefereeState); for every accepted vision
frame publishes /maps/commands (CommandList, header.stamp = the frame's capture stamp, frame_number
copied) and, at most field_rate_hz, /maps/potential_field (OccupancyGrid, frame 'field', the team
potential scaled 0..100, forbidden cells 100). The planning itself is planner.Planner; bad input
is filtered by world.WorldTracker (last good data, honest ages) and logged here, throttled.
"""
import math
import sys
import time

import numpy as np
from nav_msgs.msg import OccupancyGrid
from rclpy.node import Node

from roboroos_common import field, topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, watch_config
from roboroos_maps import conversions, potential_field
from roboroos_maps.parameters import MapsNodeConfig
from roboroos_maps.planner import Planner
from roboroos_maps.world import WorldTracker
from roboroos_msgs.msg import CommandList, RefereeState, VisionFrame


class MapsNode(Node):
    """Vision frame + referee state in, one CommandList per frame and a field grid out."""

    def __init__(self):
        super().__init__('maps_node')
        self.config = declare_config(self, MapsNodeConfig)
        self.planner = Planner(self.config.planner_config(), self.config.field_config())
        tracker = self.config.tracker_config()
        self.tracker = WorldTracker(tracker.position_tolerance_m, tracker.max_future_stamp_s)
        self.referee = None
        self.last_world = None
        self._last_reason = ''
        self._last_field_s = -math.inf
        self.frames_planned = 0
        self.frames_rejected = 0
        self._make_field_points()
        watch_config(self, lambda: self.config, self._apply_config)
        self.commands_pub = self.create_publisher(CommandList, topics.MAPS_COMMANDS, 10)
        self.field_pub = self.create_publisher(OccupancyGrid, topics.MAPS_FIELD, 1)
        self.create_subscription(VisionFrame, topics.VISION_FRAME, self.on_frame, 10)
        self.create_subscription(RefereeState, topics.REFEREE_STATE, self.on_referee, 10)

    def _apply_config(self, config) -> None:
        self.config = config
        self.planner.reconfigure(config.planner_config(), config.field_config())
        self.tracker.configure(config.tracker_config())
        self._make_field_points()

    def _make_field_points(self) -> None:
        resolution = self.config.field_resolution_m
        cols = math.ceil(field.FIELD_LENGTH_M / resolution - 1e-9)
        rows = math.ceil(field.FIELD_WIDTH_M / resolution - 1e-9)
        xs = -field.FIELD_LENGTH_M / 2.0 + (np.arange(cols) + 0.5) * resolution
        ys = -field.FIELD_WIDTH_M / 2.0 + (np.arange(rows) + 0.5) * resolution
        grid_x, grid_y = np.meshgrid(xs, ys)
        self._field_points = np.stack([grid_x, grid_y], axis=-1)
        outside = ((np.abs(grid_x) > field.FIELD_LENGTH_M / 2.0)
                   | (np.abs(grid_y) > field.FIELD_WIDTH_M / 2.0))
        defence = ((grid_x + field.FIELD_LENGTH_M / 2.0 <= field.DEFENCE_AREA_DEPTH_M)
                   & (np.abs(grid_y) <= field.DEFENCE_AREA_WIDTH_M / 2.0))
        self._field_forbidden = outside | defence

    def on_referee(self, msg: RefereeState) -> None:
        view, problem = conversions.referee_from_msg(msg)
        if view is None:
            self.get_logger().warning(f'/referee/state rejected: {problem}; keeping the last '
                                      'state', throttle_duration_sec=self.config.log_throttle_s)
            return
        self.referee = view

    def on_frame(self, msg: VisionFrame) -> None:
        try:
            frame = conversions.frame_from_msg(msg)
        except (TypeError, ValueError) as error:
            self.frames_rejected += 1
            self.get_logger().warning(f'/vision/frame {msg.frame_number} malformed: {error}',
                                      throttle_duration_sec=self.config.log_throttle_s)
            return
        # the wall clock the capture stamps are on (docs/architecture.md, Timing model)
        result = self.tracker.update(frame, time.time())
        if result.problems:
            self.get_logger().warning(
                f'/vision/frame {msg.frame_number}: ' + '; '.join(result.problems),
                throttle_duration_sec=self.config.log_throttle_s)
        if result.missing:
            self.get_logger().info(
                f'/vision/frame {msg.frame_number}: not seen: ' + ', '.join(result.missing)
                + ' (last good data used while fresh)',
                throttle_duration_sec=self.config.log_throttle_s)
        if result.world is None:
            self.frames_rejected += 1
            return
        self.last_world = result.world
        plan = self.planner.plan(result.world, self.referee)
        self.commands_pub.publish(conversions.command_list_msg(plan, msg.header.stamp,
                                                               msg.frame_number))
        self.frames_planned += 1
        if plan.reason != self._last_reason:
            self.get_logger().info(f'planner: {plan.reason} (kicker {plan.kicker_id})')
            self._last_reason = plan.reason
        now_s = time.monotonic()
        if now_s - self._last_field_s >= 1.0 / self.config.field_rate_hz:
            self._last_field_s = now_s
            self.publish_field(msg.header.stamp)

    def publish_field(self, stamp) -> None:
        values = self.planner.team_field(self.last_world, self._field_points)
        if values is None:
            values = np.full(self._field_points.shape[:2], np.inf)
        scaled = potential_field.scale_to_occupancy(values, self._field_forbidden)
        self.field_pub.publish(conversions.occupancy_grid_msg(
            scaled, self.config.field_resolution_m, stamp))


def main(args=None):
    sys.exit(run_node(MapsNode, args))


if __name__ == '__main__':
    main()
