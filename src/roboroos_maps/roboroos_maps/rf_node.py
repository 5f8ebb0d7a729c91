"""rf_node: the PC's FM transmitter and the five robot receivers (paper section 2.4).

A shell over transmitter.Transmitter (ROS-free; the arena drives the same object). Subscribes
/vision/frame and /maps/commands. Each command list (one per frame) becomes one packet built from
the vision frame it was planned from and the commands; frame_matcher.FrameMatcher pairs them
(by frame_number; the latest frame when that one is gone). The channel (rf_link.RfChannel) draws
its delay and its losses; after the delay the packet is published to each receiver that got it
on /robot_<id>/rf/packet (RfPacket, header.stamp = transmission time, frame_age = the PC's
estimate, frame_number = the camera frame index of the command list's vision frame).

The vision frames go through this node's own world.WorldTracker: rf_node and maps_node are
separate processes and a CommandList carries no poses, so each tracks /vision/frame itself (the
same input and the same rules give both the same world; the arena does the same).

Timing: the injected delay is measured from the moment the command list arrives here (the PC
hands it to its serial port). Deliveries wait in a heap served by one plain thread sleeping to
absolute time.monotonic() deadlines (no fast rclpy timer); its lateness (actual - due) is
measured for every delivery and logged every accuracy_report_s.
"""
import heapq
import sys
import threading
import time

import numpy as np
from rclpy.node import Node

from roboroos_common import field, stamps, topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config
from roboroos_maps import conversions
from roboroos_maps.parameters import RfNodeConfig
from roboroos_maps.transmitter import Delivery, Sent, Transmitter
from roboroos_msgs.msg import CommandList, RfPacket, VisionFrame


class RfNode(Node):
    """One broadcast packet per command list, delivered late and sometimes not at all."""

    def __init__(self):
        super().__init__('rf_node')
        self.config = declare_config(self, RfNodeConfig)
        self.transmitter = Transmitter(self.config)
        self.receiver_pubs = [
            self.create_publisher(RfPacket,
                                  topics.robot_namespace(i) + '/' + topics.RF_PACKET, 10)
            for i in range(field.TEAM_SIZE)]
        self.create_subscription(VisionFrame, topics.VISION_FRAME, self.on_frame, 10)
        self.create_subscription(CommandList, topics.MAPS_COMMANDS, self.on_commands, 10)
        self._lateness_s: list[float] = []
        self._heap: list = []
        self._wake = threading.Condition()
        self._stopping = False
        self._thread = threading.Thread(target=self._deliver_loop, name='rf_delivery',
                                        daemon=True)
        self._thread.start()
        self.create_timer(self.config.accuracy_report_s, self._report)

    # ---------------------------------------------------------------- inputs

    def on_frame(self, msg: VisionFrame) -> None:
        # the wall clock the capture stamps are on (docs/architecture.md, Timing model)
        self._handle(f'/vision/frame {msg.frame_number}',
                     self.transmitter.on_frame(conversions.frame_from_msg(msg), time.time()))

    def on_commands(self, msg: CommandList) -> None:
        command_list, problems = conversions.command_list_from_msg(msg, time.monotonic())
        self._handle(f'/maps/commands frame {msg.frame_number}',
                     self.transmitter.on_commands(command_list, tuple(problems)))

    def _handle(self, source: str, sent: Sent) -> None:
        throttle_s = self.config.log_throttle_s
        if sent.problems:
            self.get_logger().warning(f'{source}: ' + '; '.join(sent.problems),
                                      throttle_duration_sec=throttle_s)
        for note in sent.notes:
            self.get_logger().warning(note, throttle_duration_sec=throttle_s)
        if not sent.deliveries:
            return
        with self._wake:
            for delivery in sent.deliveries:
                heapq.heappush(self._heap, (delivery.deliver_time_s, delivery.packet.sequence,
                                            delivery))
            self._wake.notify()

    # ---------------------------------------------------------------- delivery

    def _deliver_loop(self) -> None:
        while True:
            with self._wake:
                while not self._stopping:
                    if self._heap:
                        wait_s = self._heap[0][0] - time.monotonic()
                        if wait_s <= 0.0:
                            break
                        self._wake.wait(wait_s)
                    else:
                        self._wake.wait()
                if self._stopping:
                    return
                due_s, _, delivery = heapq.heappop(self._heap)
            self._lateness_s.append(time.monotonic() - due_s)
            try:
                self._publish(delivery)
            except Exception as error:  # a publish racing shutdown must not kill the thread
                if self._stopping:
                    return
                self.get_logger().error(f'rf delivery failed: {error}',
                                        throttle_duration_sec=self.config.log_throttle_s)

    def _publish(self, delivery: Delivery) -> None:
        now_ns = self.get_clock().now().nanoseconds
        msg = conversions.rf_packet_msg(self.transmitter.stamp(delivery, now_ns * 1e-9),
                                        stamps.time_msg(now_ns))
        for receiver in delivery.receivers:
            self.receiver_pubs[receiver].publish(msg)

    def _report(self) -> None:
        lateness, self._lateness_s = self._lateness_s, []
        if not lateness:
            return
        ms = np.array(lateness) * 1000.0
        self.get_logger().info(
            f'rf: {len(ms)} deliveries, lateness median {np.median(ms):.2f} ms, p99 '
            f'{np.percentile(ms, 99):.2f} ms, max {ms.max():.2f} ms; sent '
            f'{self.transmitter.sent}, lost for all {self.transmitter.lost_broadcast}, '
            f'delivered per robot {self.transmitter.delivered}')

    def close(self) -> None:
        """Stop the delivery thread (called by run_node before the node is destroyed)."""
        with self._wake:
            self._stopping = True
            self._wake.notify()
        self._thread.join(timeout=1.0)


def main(args=None):
    sys.exit(run_node(RfNode, args))


if __name__ == '__main__':
    main()
