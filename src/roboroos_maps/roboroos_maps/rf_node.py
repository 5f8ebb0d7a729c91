"""rf_node: the PC's FM transmitter and the five robot receivers (paper section 2.4).

Subscribes /vision/frame and /maps/commands. Each command list (one per frame) becomes one packet
built from the vision frame it was planned from and the commands; frame_matcher.FrameMatcher
pairs them (by frame_number; the latest frame when that one is gone). The channel
(rf_link.RfChannel) draws its delay and its losses; after the delay the packet is published to
each receiver that got it on /robot_<id>/rf/packet (RfPacket, header.stamp = transmission time,
frame_age = the PC's estimate, frame_number = the camera frame index of the command list's vision
frame).

The vision frames go through this node's own world.WorldTracker: rf_node and maps_node are
separate processes and a CommandList carries no poses, so each tracks /vision/frame itself (the
same input and the same rules give both the same world; a single-process driver can feed one
tracker's worlds to the planner and the matcher alike).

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
from roboroos_maps import conversions, rf_codec
from roboroos_maps.frame_matcher import FrameMatcher, Match
from roboroos_maps.parameters import RfNodeConfig
from roboroos_maps.rf_link import PacketAssembler, RfChannel
from roboroos_maps.world import WorldTracker
from roboroos_msgs.msg import CommandList, RfPacket, VisionFrame


class RfNode(Node):
    """One broadcast packet per command list, delivered late and sometimes not at all."""

    def __init__(self):
        super().__init__('rf_node')
        self.config = declare_config(self, RfNodeConfig)
        self.channel = RfChannel(self.config.channel_config())
        self.assembler = PacketAssembler(self.config.frame_age_estimate_mode,
                                         self.config.fixed_frame_age_s)
        self.tracker = WorldTracker(self.config.position_tolerance_m,
                                    self.config.max_future_stamp_s)
        self.matcher = FrameMatcher(self.config.frame_buffer)
        self.receiver_pubs = [
            self.create_publisher(RfPacket,
                                  topics.robot_namespace(i) + '/' + topics.RF_PACKET, 10)
            for i in range(field.TEAM_SIZE)]
        self.create_subscription(VisionFrame, topics.VISION_FRAME, self.on_frame, 10)
        self.create_subscription(CommandList, topics.MAPS_COMMANDS, self.on_commands, 10)
        self.sent = 0
        self.lost_broadcast = 0
        self.delivered = [0] * field.TEAM_SIZE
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
        result = self.tracker.update(conversions.frame_from_msg(msg), time.time())
        if result.problems:
            self.get_logger().warning(
                f'/vision/frame {msg.frame_number}: ' + '; '.join(result.problems),
                throttle_duration_sec=self.config.log_throttle_s)
        if result.world is not None:
            for match in self.matcher.add_world(result.world):
                self._transmit(match)

    def on_commands(self, msg: CommandList) -> None:
        command_list, problems = conversions.command_list_from_msg(msg, time.monotonic())
        if problems:
            self.get_logger().warning(f'/maps/commands frame {msg.frame_number}: '
                                      + '; '.join(problems),
                                      throttle_duration_sec=self.config.log_throttle_s)
        for match in self.matcher.add_commands(command_list):
            self._transmit(match)

    def _transmit(self, match: Match) -> None:
        command_list = match.command_list
        if match.world_frame_number is None:
            self.get_logger().warning(
                f'/maps/commands frame {command_list.frame_number}: no vision frame yet, poses '
                'sent invalid', throttle_duration_sec=self.config.log_throttle_s)
        elif not match.exact:
            self.get_logger().warning(
                f'/maps/commands frame {command_list.frame_number}: that vision frame is not '
                f'here; using frame {match.world_frame_number}',
                throttle_duration_sec=self.config.log_throttle_s)
        # the command list's frame number and stamp, like its capture time: the frame it was
        # planned from (the world is that frame, or the newest before it when it is gone)
        packet = self.assembler.assemble(match.world, command_list.commands,
                                         command_list.capture_stamp_s, command_list.frame_number)
        transmission = self.channel.transmit(command_list.received_s)
        self.sent += 1
        if transmission.broadcast_lost:
            self.lost_broadcast += 1
            return
        if not transmission.receivers:
            return
        with self._wake:
            heapq.heappush(self._heap, (transmission.deliver_time_s, packet.sequence,
                                        transmission.receivers, packet))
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
                due_s, _, receivers, packet = heapq.heappop(self._heap)
            self._lateness_s.append(time.monotonic() - due_s)
            try:
                self._publish(packet, receivers)
            except Exception as error:  # a publish racing shutdown must not kill the thread
                if self._stopping:
                    return
                self.get_logger().error(f'rf delivery failed: {error}',
                                        throttle_duration_sec=self.config.log_throttle_s)

    def _publish(self, packet, receivers) -> None:
        now_ns = self.get_clock().now().nanoseconds
        stamped = self.assembler.stamp(packet, now_ns * 1e-9)
        if self.config.quantize_packet:
            stamped = rf_codec.quantize(stamped)
        msg = conversions.rf_packet_msg(stamped, stamps.time_msg(now_ns))
        for receiver in receivers:
            self.receiver_pubs[receiver].publish(msg)
            self.delivered[receiver] += 1

    def _report(self) -> None:
        lateness, self._lateness_s = self._lateness_s, []
        if not lateness:
            return
        ms = np.array(lateness) * 1000.0
        self.get_logger().info(
            f'rf: {len(ms)} deliveries, lateness median {np.median(ms):.2f} ms, p99 '
            f'{np.percentile(ms, 99):.2f} ms, max {ms.max():.2f} ms; sent {self.sent}, '
            f'lost for all {self.lost_broadcast}, delivered per robot {self.delivered}')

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
