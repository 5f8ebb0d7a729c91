"""vision_node as a real process: rendered images in over DDS, VisionFrames with the truth out."""
import math
import threading
import time

import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image

from roboroos_common import topics
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_msgs.msg import VisionFrame
from roboroos_sim.camera_render import LIGHTING_PROFILES, render_frame

pytestmark = pytest.mark.graph

TRUTH = [RobotPose(Team.OURS, 0, -0.9, 0.1, 0.3), RobotPose(Team.OURS, 1, 0.2, -0.3, -2.5),
         RobotPose(Team.THEIRS, 0, 0.6, 0.4, 1.0)]
BALL = (0.1, 0.2)
IMAGE_QOS = QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE)


def image_msg(pixels: np.ndarray, stamp_s: float, encoding: str = 'rgb8') -> Image:
    msg = Image()
    msg.header.stamp.sec = int(stamp_s)
    msg.header.stamp.nanosec = int(round((stamp_s % 1.0) * 1e9))
    msg.header.frame_id = 'camera'
    msg.height, msg.width = pixels.shape[0], pixels.shape[1]
    msg.encoding = encoding
    msg.step = pixels.shape[1] * 3
    msg.data = pixels.tobytes()
    return msg


class CameraFeed:
    """Publishes rendered images at ~25 Hz from a thread; stamps 1000.00, 1000.04, ..."""

    def __init__(self, graph, lighting='low', bad_every: int = 0):
        self.publisher = graph.publisher(topics.CAMERA_IMAGE, Image, IMAGE_QOS)
        self.pixels = render_frame(TRUTH, BALL, LIGHTING_PROFILES[lighting],
                                   np.random.default_rng(0))
        self.bad_every = bad_every
        self.stamps: list[tuple[int, int]] = []
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        k = 0
        while not self._stop.wait(0.04):
            k += 1
            if self.bad_every and k % self.bad_every == 0:
                self.publisher.publish(image_msg(self.pixels[:100], 999.0))        # wrong size
                self.publisher.publish(image_msg(self.pixels, 999.0, 'bgr8'))     # wrong encoding
                continue
            msg = image_msg(self.pixels, 1000.0 + 0.04 * k)
            self.stamps.append((msg.header.stamp.sec, msg.header.stamp.nanosec))
            self.publisher.publish(msg)

    def __enter__(self):
        self._thread.start()
        return self

    def __exit__(self, *exc):
        self._stop.set()
        self._thread.join(timeout=2.0)


def wait_for_subscriber(graph, topic: str, timeout_s: float = 20.0) -> None:
    deadline = time.monotonic() + timeout_s
    while graph.node.count_subscribers(topic) < 1:
        graph.check_alive()
        assert time.monotonic() < deadline, f'nobody subscribed to {topic} in {timeout_s} s'
        time.sleep(0.1)


def test_rendered_image_becomes_a_frame_with_the_truth_and_the_capture_stamp(graph):
    process = graph.start('roboroos_vision', 'vision_node')
    wait_for_subscriber(graph, topics.CAMERA_IMAGE)
    with CameraFeed(graph, lighting='low') as feed:
        frames = graph.collect(topics.VISION_FRAME, VisionFrame, timeout_s=30.0,
                               until=lambda m: sum(r.valid for r in m.robots) == 3)
    frame = frames[-1]
    assert frame.header.frame_id == 'field'
    assert (frame.header.stamp.sec, frame.header.stamp.nanosec) in feed.stamps
    assert frame.frame_number >= 1
    assert 0 < frame.processing_time.sec * 1e9 + frame.processing_time.nanosec < 1e9
    assert len(frame.robots) == 10
    for truth in TRUTH:
        seen = [r for r in frame.robots if r.valid and r.team == truth.team
                and math.hypot(r.x - truth.x_m, r.y - truth.y_m) < 0.002]
        assert len(seen) == 1, f'{truth} not in the frame'
        if truth.team == Team.OURS:
            assert abs(math.remainder(seen[0].heading - truth.heading_rad, 2 * math.pi)) < 0.02
    assert frame.ball.valid and math.hypot(frame.ball.x - BALL[0], frame.ball.y - BALL[1]) < 0.002
    assert not graph.node.get_publishers_info_by_topic(topics.GROUND_TRUTH)
    ground_truth_readers = graph.node.get_subscriptions_info_by_topic(topics.GROUND_TRUTH)
    assert not ground_truth_readers, 'vision_node must not read the ground truth'
    assert process.alive()


def test_bad_images_are_rejected_with_a_log_line_and_the_node_keeps_going(graph):
    process = graph.start('roboroos_vision', 'vision_node')
    wait_for_subscriber(graph, topics.CAMERA_IMAGE)
    with CameraFeed(graph, lighting='nominal', bad_every=3):
        frames = graph.collect(topics.VISION_FRAME, VisionFrame, count=10, timeout_s=30.0)
    stamps = [f.header.stamp.sec + f.header.stamp.nanosec * 1e-9 for f in frames]
    assert stamps == sorted(stamps) and len(set(stamps)) == len(stamps)
    assert all(s > 999.5 for s in stamps), 'a bad image became a frame'
    log = process.log_tail(200)
    assert 'image rejected' in log
    assert process.alive()
