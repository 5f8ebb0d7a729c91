"""camera_node: the overhead colour CCD (paper 2.2), 376x217 rgb8 at 25 Hz on /camera/image_raw.

Renders (roboroos_sim.camera_render) the newest /sim/ground_truth state it has received; the
image's header.stamp is that state's time (the capture time), frame_id 'camera'. Lighting is a
named profile (LIGHTING_PROFILES) with optional overrides (a negative override keeps the
profile's value); flicker and noise come from a generator seeded by `seed`. Only the camera may
subscribe to the ground truth among the nodes a robot team would have.
"""
import dataclasses
import math
import sys
import time
from dataclasses import dataclass

import numpy as np
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image

from roboroos_common import node_main, params, topics
from roboroos_msgs.msg import VisionFrame
from roboroos_sim import camera_render, conversions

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
    max_state_age_s: float = param(0.5, 'Skip frames when the newest ground truth is older (s)')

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
        if not self.max_state_age_s > 0.0:
            errors.append(f'max_state_age_s {self.max_state_age_s} must be > 0')
        return errors + self.lighting().validate()


class CameraNode(Node):
    """Renders the newest ground truth at rate_hz and publishes it as sensor_msgs/Image."""

    def __init__(self):
        super().__init__('camera_node')
        self._config: CameraConfig = params.declare_config(self, CameraConfig)
        params.watch_config(self, lambda: self._config, self._apply)
        self._rng = np.random.default_rng(self._config.seed)
        self._lighting = self._config.lighting()
        self._latest: VisionFrame | None = None
        self._latest_received_s = 0.0
        self._frames = 0
        self._last_rendered: VisionFrame | None = None
        self._repeats_skipped = 0
        self._publisher = self.create_publisher(
            Image, topics.CAMERA_IMAGE, QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE))
        self.create_subscription(VisionFrame, topics.GROUND_TRUTH, self._on_truth,
                                 QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE))
        self._timer = self.create_timer(1.0 / self._config.rate_hz, self._on_timer)
        self.get_logger().info(f'lighting {self._lighting}')

    def _apply(self, config: CameraConfig) -> None:
        if config.rate_hz != self._config.rate_hz:
            self._timer.cancel()
            self._timer = self.create_timer(1.0 / config.rate_hz, self._on_timer)
        self._config = config
        self._lighting = config.lighting()

    def _on_truth(self, msg: VisionFrame) -> None:
        self._latest = msg
        self._latest_received_s = time.monotonic()

    def _on_timer(self) -> None:
        if self._latest is None:
            return
        age_s = time.monotonic() - self._latest_received_s
        if age_s > self._config.max_state_age_s:
            self.get_logger().warning(f'no ground truth for {age_s:.1f} s: not rendering',
                                      throttle_duration_sec=5.0)
            return
        frame = self._latest
        if frame is self._last_rendered:
            # no new world state since the last capture (a stall upstream): a second image of
            # the same instant would only be dropped by vision as not newer than the last
            self._repeats_skipped += 1
            self.get_logger().info(
                f'{self._repeats_skipped} captures skipped so far: no new world state since '
                f'the last one ({self._frames} images published)', throttle_duration_sec=10.0)
            return
        self._last_rendered = frame
        robots, ball_xy = conversions.render_inputs(frame)
        try:
            pixels = camera_render.render_frame(robots, ball_xy, self._lighting, self._rng)
        except camera_render.RenderError as error:
            self.get_logger().warning(f'cannot render: {error}', throttle_duration_sec=5.0)
            return
        image = Image()
        image.header.stamp = frame.header.stamp
        image.header.frame_id = 'camera'
        image.height, image.width = pixels.shape[0], pixels.shape[1]
        image.encoding = 'rgb8'
        image.is_bigendian = 0
        image.step = pixels.shape[1] * 3
        image.data = pixels.tobytes()
        self._publisher.publish(image)
        self._frames += 1


def main(args=None):
    sys.exit(node_main.run_node(CameraNode, args))


if __name__ == '__main__':
    main()
