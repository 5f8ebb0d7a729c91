"""camera_node: the overhead colour CCD (paper 2.2), 376x217 rgb8 at 25 Hz on /camera/image_raw.

Captures on a regular 1/rate_hz grid (capture_grid.CaptureGrid): each /sim/ground_truth state is
offered as it arrives; every capture deadline it passes is rendered (roboroos_sim.camera_render)
at once, the scene interpolated between that state and the previous one to the deadline. The
image's header.stamp is the deadline (the capture time), frame_id 'camera'. Lighting is a
named profile (LIGHTING_PROFILES) with optional overrides (a negative override keeps the
profile's value); flicker and noise come from a generator seeded by `seed`. Only the camera may
subscribe to the ground truth among the nodes a robot team would have.
"""
import dataclasses
import math
import sys
from dataclasses import dataclass

import numpy as np
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image

from roboroos_common import node_main, params, stamps, topics
from roboroos_msgs.msg import VisionFrame
from roboroos_sim import camera_render, conversions
from roboroos_sim.capture_grid import CaptureGrid, Scene

param = params.param


@dataclass(frozen=True)
class CameraConfig:
    """camera_node parameters (config/camera_node.yaml lists the defaults)."""

    rate_hz: float = param(25.0, 'Frame rate (Hz)')
    lighting_profile: str = param('nominal', 'Lighting profile: nominal, low, bright, ...')
    level_ratio: float = param(-1.0, 'Override of the overall brightness ratio (<0: profile)')
    gradient_ratio: float = param(-9.0, 'Override of the left-right brightness change (<-2: '
                                        'profile)')
    flicker_ratio: float = param(-1.0, 'Override of the per-frame level amplitude (<0: profile)')
    noise_std: float = param(-1.0, 'Override of the sensor noise, 0-255 units (<0: profile)')
    seed: int = param(0, 'Seed of flicker and noise')
    max_gap_s: float = param(0.1, 'Longer gaps between ground-truth states lose their frames '
                                  '(s)')
    stats_period_s: float = param(10.0, 'Period of the capture-count log line (s)')

    def lighting(self) -> camera_render.Lighting:
        base = camera_render.LIGHTING_PROFILES.get(self.lighting_profile,
                                                   camera_render.Lighting())
        changes = {}
        for name in ('level_ratio', 'flicker_ratio', 'noise_std'):
            if getattr(self, name) >= 0.0:
                changes[name] = getattr(self, name)
        if self.gradient_ratio > -2.0:
            changes['gradient_ratio'] = self.gradient_ratio
        return dataclasses.replace(base, **changes)

    def validate(self) -> list[str]:
        errors = []
        if not (math.isfinite(self.rate_hz) and 0.0 < self.rate_hz <= 200.0):
            errors.append(f'rate_hz {self.rate_hz} must be in (0, 200]')
        if self.lighting_profile not in camera_render.LIGHTING_PROFILES:
            errors.append(f'lighting_profile {self.lighting_profile!r} is not one of '
                          + ', '.join(camera_render.LIGHTING_PROFILES))
        if not (math.isfinite(self.max_gap_s) and self.max_gap_s > 0.0):
            errors.append(f'max_gap_s {self.max_gap_s} must be > 0')
        if not (math.isfinite(self.stats_period_s) and self.stats_period_s > 0.0):
            errors.append(f'stats_period_s {self.stats_period_s} must be > 0')
        return errors + self.lighting().validate()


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
        image = Image()
        image.header.stamp = stamps.time_msg_s(capture.stamp_s)
        image.header.frame_id = 'camera'
        image.height, image.width = pixels.shape[0], pixels.shape[1]
        image.encoding = 'rgb8'
        image.is_bigendian = 0
        image.step = pixels.shape[1] * 3
        image.data = pixels.tobytes()
        self._publisher.publish(image)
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
