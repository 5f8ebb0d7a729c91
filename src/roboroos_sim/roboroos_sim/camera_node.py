"""camera_node: the overhead colour CCD (paper 2.2), 376x217 rgb8 at 25 Hz on /camera/image_raw.

Captures on a regular 1/rate_hz grid (capture_grid.CaptureGrid): each /sim/ground_truth state is
offered as it arrives; every capture deadline it passes is rendered (roboroos_sim.camera_render)
at once, the scene interpolated between that state and the previous one to the deadline. The
image's header.stamp is the deadline (the capture time), frame_id 'camera'. Lighting is a
named profile (LIGHTING_PROFILES) with optional overrides (a negative override keeps the
profile's value); flicker and noise come from a generator seeded by `seed`. Only the camera may
subscribe to the ground truth among the nodes a robot team would have.
"""
import sys

import numpy as np
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image

from roboroos_common import node_main, params, stamps, topics
from roboroos_msgs.msg import VisionFrame
from roboroos_sim import camera_render, conversions
from roboroos_sim.capture_grid import CaptureGrid, Scene
from roboroos_sim.parameters import CameraConfig

param = params.param


class CameraNode(Node):
    """Renders the ground truth on a regular rate_hz grid and publishes it as sensor_msgs/Image."""

    def __init__(self):
        super().__init__('camera_node')
        self._config: CameraConfig = params.declare_config(self, CameraConfig)
        params.watch_config(self, lambda: self._config, self._apply)
        self._rng = np.random.default_rng(self._config.seed)
        self._lighting = self._config.lighting()
        self._grid = CaptureGrid(self._config.rate_hz, self._config.max_gap_s)
        self._frames = 0
        self._missed_logged = 0
        self._publisher = self.create_publisher(
            Image, topics.CAMERA_IMAGE, QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE))
        self.create_subscription(VisionFrame, topics.GROUND_TRUTH, self._on_truth,
                                 QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE))
        self.create_timer(self._config.stats_period_s, self._log_counts)
        self.get_logger().info(f'{self._config.rate_hz:.1f} Hz capture grid, lighting '
                               f'{self._lighting}')

    def _apply(self, config: CameraConfig) -> None:
        if config.rate_hz != self._config.rate_hz:
            self._grid.set_rate(config.rate_hz)
        self._grid.max_gap_s = config.max_gap_s
        self._config = config
        self._lighting = config.lighting()

    def _on_truth(self, frame: VisionFrame) -> None:
        robots, ball_xy = conversions.render_inputs(frame)
        scene = Scene(stamps.to_s(frame.header.stamp), tuple(robots), ball_xy)
        for capture in self._grid.offer(scene):
            self._publish(capture)

    def _publish(self, capture: Scene) -> None:
        try:
            pixels = camera_render.render_frame(capture.robots, capture.ball_xy_m,
                                                self._lighting, self._rng)
        except camera_render.RenderError as error:
            self.get_logger().warning(f'cannot render: {error}', throttle_duration_sec=5.0)
            return
        self._publisher.publish(conversions.image_msg(pixels,
                                                      stamps.time_msg_s(capture.stamp_s)))
        self._frames += 1

    def _log_counts(self) -> None:
        counts = self._grid.counts()
        text = (f'{self._frames} images published, {counts.captured} frames captured; '
                f'{counts.missed_deadlines} lost in gaps of the ground truth longer than '
                f'{self._grid.max_gap_s:.2f} s; {counts.stale} stale ground-truth states')
        if counts.missed_deadlines > self._missed_logged:
            self.get_logger().warning(text)
        else:
            self.get_logger().info(text)
        self._missed_logged = counts.missed_deadlines


def main(args=None):
    sys.exit(node_main.run_node(CameraNode, args))


if __name__ == '__main__':
    main()
