"""vision_node: /camera/image_raw (rgb8) in, /vision/frame (roboroos_msgs/VisionFrame) out.

A thin shell over vision_core.VisionCore (tracker.Tracker, paper section 2.2, with the referee's
kickoffs and our robots' odometry; ROS-free, and the arena drives the same object). The image
callback only validates the stamp and stores the image in a rotating buffer (frame_buffer.py); a
worker thread takes the newest frame, runs the tracker and publishes the VisionFrame with
header.stamp = the image's capture stamp, frame_id 'field', the camera frame number (counted from
the capture stamps on the camera's camera_rate_hz grid, so dropped frames leave gaps:
tracker.camera_frame_index), the processing time (image received -> frame published) and all ten
robots (valid=false for those not seen) and the ball. Every TrackEvent (new or lost track,
suspected swap, recovery) goes on the frame and into the log.

Optional identity evidence: with use_odometry, each of our robots' /robot_<id>/joint_states
(wheel speeds, the robot's own encoders, not vision) gives its forward speed and yaw rate, which
the tracker compares with the tracks' motion to resolve suspected swaps. The node never
subscribes to /sim/ground_truth.
"""
import statistics
import sys
import threading
import time

import cv2
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image, JointState

from roboroos_common import field, node_main, params, stamps, topics
from roboroos_common.camera_model import CameraModel
from roboroos_msgs.msg import RefereeState, VisionFrame
from roboroos_vision import conversions
from roboroos_vision.frame_buffer import FrameBuffer
from roboroos_vision.parameters import VisionNodeConfig
from roboroos_vision.tracker import LOST_TRACK, NEW_TRACK, BadImage
from roboroos_vision.vision_core import VisionCore

param = params.param


class VisionNode(Node):
    """Camera images in, tracked robots and ball out; processing on a worker thread."""

    def __init__(self):
        super().__init__('vision_node')
        # the worker is the one core vision gets (paper: one PC); no OpenCV thread pool on top
        cv2.setNumThreads(1)
        self._config: VisionNodeConfig = params.declare_config(self, VisionNodeConfig)
        self._camera = CameraModel()
        self._core = VisionCore(self._config, self._camera)
        self._tracker_lock = threading.Lock()
        params.watch_config(self, lambda: self._config, self._apply)
        self._buffer = FrameBuffer(self._config.buffer_slots)
        self._rejected = 0
        self._processing_s: list[float] = []
        self._odometry_lock = threading.Lock()
        self._publisher = self.create_publisher(
            VisionFrame, topics.VISION_FRAME,
            QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE))
        self.create_subscription(
            Image, topics.CAMERA_IMAGE, self._on_image,
            QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE))
        if self._config.use_odometry:
            for robot_id in range(field.TEAM_SIZE):
                name = topics.robot_namespace(robot_id) + '/' + topics.JOINT_STATES
                self.create_subscription(
                    JointState, name, lambda msg, i=robot_id: self._on_joint_state(i, msg),
                    QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
        if self._config.use_kickoff_formation:
            self.create_subscription(
                RefereeState, topics.REFEREE_STATE, self._on_referee,
                QoSProfile(depth=5, reliability=ReliabilityPolicy.RELIABLE))
        self._stats_timer = self.create_timer(self._config.stats_period_s, self._log_stats)
        self._running = True
        self._worker = threading.Thread(target=self._work, name='vision_worker', daemon=True)
        self._worker.start()

    def _apply(self, config: VisionNodeConfig) -> None:
        with self._tracker_lock, self._odometry_lock:
            self._core.configure(config)
        self._config = config

    # ----------------------------------------------------------------- input
    def _on_image(self, msg: Image) -> None:
        received_s = time.monotonic()
        try:
            pixels = conversions.image_to_array(msg, self._camera.width_px,
                                                self._camera.height_px)
        except BadImage as error:
            self._rejected += 1
            self.get_logger().warning(f'image rejected ({self._rejected} so far): {error}',
                                      throttle_duration_sec=2.0)
            return
        stamp_s = stamps.to_s(msg.header.stamp)
        # camera and vision share the wall clock (docs/architecture.md, Timing model): a capture
        # stamp ahead of it is not genuine, and kept as the newest it would make the buffer
        # refuse every real image after it as "late"
        ahead_s = stamp_s - time.time()
        if ahead_s > self._config.max_future_stamp_s:
            self._rejected += 1
            self.get_logger().warning(
                f'image rejected ({self._rejected} so far): header.stamp {stamp_s:.3f} s is '
                f'{ahead_s:.3f} s ahead of this node\'s clock (max_future_stamp_s '
                f'{self._config.max_future_stamp_s} s)', throttle_duration_sec=2.0)
            return
        if not self._buffer.put((pixels, msg.header.stamp), stamp_s, received_s):
            self.get_logger().warning(
                f'late image (capture {stamp_s:.3f} s is not newer than the last one): dropped',
                throttle_duration_sec=2.0)

    def _on_referee(self, msg: RefereeState) -> None:
        """At the start of a kickoff the robots stand in the formation: restart the tracks."""
        with self._tracker_lock:
            restarted = self._core.on_referee(msg.stage, msg.kickoff_side)
        if restarted:
            self.get_logger().info('kickoff: every track restarts from the kickoff formation')

    def _on_joint_state(self, robot_id: int, msg: JointState) -> None:
        try:
            odometry = conversions.odometry_from_joint_state(msg)
        except ValueError as error:
            self.get_logger().warning(f'robot {robot_id} joint_states: {error}',
                                      throttle_duration_sec=5.0)
            return
        with self._odometry_lock:
            self._core.on_odometry(robot_id, odometry, time.monotonic())

    # ---------------------------------------------------------------- worker
    def _work(self) -> None:
        while self._running:
            frame = self._buffer.take(timeout_s=0.2)
            if frame is None or not self._running:
                continue
            pixels, stamp = frame.payload
            with self._odometry_lock:
                odometry = self._core.fresh_odometry(time.monotonic())
            try:
                with self._tracker_lock:
                    result = self._core.tracker.process(pixels, frame.stamp_s, odometry)
            except BadImage as error:
                self.get_logger().warning(f'image rejected by the tracker: {error}',
                                          throttle_duration_sec=2.0)
                continue
            for event in result.events:
                text = f'{event.kind} {event.team.label} {list(event.ids)}: {event.detail}'
                if event.kind in (NEW_TRACK, LOST_TRACK):
                    self.get_logger().info(text)
                else:
                    self.get_logger().warning(text)
            processing_s = time.monotonic() - frame.received_s
            self._publisher.publish(conversions.frame_to_msg(result, stamp, processing_s))
            self._processing_s.append(processing_s)

    def _log_stats(self) -> None:
        counts = self._buffer.counts()
        times, self._processing_s = self._processing_s, []
        median_ms = 1000.0 * statistics.median(times) if times else float('nan')
        self.get_logger().info(
            f'{counts.taken} frames processed, {counts.dropped} dropped, {counts.late} late, '
            f'{self._rejected} rejected; {len(times)} in the last '
            f'{self._config.stats_period_s:.0f} s, median processing {median_ms:.1f} ms')

    def close(self) -> None:
        """Stop the worker (run_node calls this before destroying the node)."""
        self._running = False
        self._buffer.close()
        self._worker.join(timeout=2.0)


def main(args=None):
    sys.exit(node_main.run_node(VisionNode, args))


if __name__ == '__main__':
    main()
