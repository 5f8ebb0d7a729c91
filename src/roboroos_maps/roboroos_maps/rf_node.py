"""rf_node: the PC's FM transmitter and the five robot receivers (paper section 2.4).

Subscribes /vision/frame and /maps/commands. Each command list (one per frame) becomes one packet
built from the vision frame it was planned from (matched by frame_number; the latest frame when
that one is gone) and the commands. The channel (rf_link.RfChannel) draws its delay and its
losses; after the delay the packet is published to each receiver that got it on
/robot_<id>/rf/packet (RfPacket, header.stamp = transmission time, frame_age = the PC's estimate,
frame_number = the camera frame index of the command list's vision frame).

Timing: the injected delay is measured from the moment the command list arrives here (the PC
hands it to its serial port). Deliveries wait in a heap served by one plain thread sleeping to
absolute time.monotonic() deadlines (no fast rclpy timer); its lateness (actual - due) is
measured for every delivery and logged every accuracy_report_s.
"""
import collections
import dataclasses
import heapq
import math
import sys
import threading
import time

import numpy as np
from rclpy.node import Node

from roboroos_common import field, topics
from roboroos_common.node_main import run_node
from roboroos_common.params import declare_config, param
from roboroos_maps import conversions, rf_codec
from roboroos_maps.rf_link import FRAME_AGE_MODES, ChannelConfig, PacketAssembler, RfChannel
from roboroos_maps.world import WorldState, WorldTracker
from roboroos_msgs.msg import CommandList, RfPacket, VisionFrame


@dataclasses.dataclass(frozen=True)
class RfNodeConfig:
    """rf_node parameters."""

    delay_mean_s: float = param(0.08, 'Mean injected link delay, command list in to packet '
                                      'out (s)')
    delay_jitter_s: float = param(0.01, 'Standard deviation of the link delay (s)')
    jitter_distribution: str = param('gamma', "Delay distribution: 'gamma' or 'normal' "
                                              '(truncated at 0)')
    broadcast_loss_ratio: float = param(0.0, 'Probability a packet is lost for every receiver')
    receiver_loss_ratio: float = param(0.0, 'Probability one receiver misses a packet, '
                                            'independently of the others')
    in_order: bool = param(True, 'A packet never arrives before the previous one')
    seed: int = param(0, 'Seed of the channel random generator')
    frame_age_estimate_mode: str = param('measured', "'measured': transmission - capture stamp;"
                                                     " 'fixed': fixed_frame_age_s")
    fixed_frame_age_s: float = param(0.12, "Frame age sent in 'fixed' mode (s)")
    quantize_packet: bool = param(True, 'Send poses and commands as the 74-byte binary '
                                        'encoding carries them (1 mm, 1.4 deg)')
    position_tolerance_m: float = param(0.05, 'Poses this far off the table are accepted (m)')
    frame_buffer: int = param(16, 'Vision frames kept to match command lists by frame_number')
    accuracy_report_s: float = param(10.0, 'Interval of the delivery timing report (s)')
    log_throttle_s: float = param(2.0, 'Minimum interval of repeated warnings (s)')

    def channel_config(self) -> ChannelConfig:
        return ChannelConfig(self.delay_mean_s, self.delay_jitter_s, self.jitter_distribution,
                             self.broadcast_loss_ratio, self.receiver_loss_ratio,
                             field.TEAM_SIZE, self.in_order, self.seed)

    def validate(self) -> list[str]:
        errors = self.channel_config().validate()
        if self.frame_age_estimate_mode not in FRAME_AGE_MODES:
            errors.append(f'frame_age_estimate_mode={self.frame_age_estimate_mode!r} is not one '
                          f'of {FRAME_AGE_MODES}')
        if not (math.isfinite(self.fixed_frame_age_s) and self.fixed_frame_age_s >= 0.0):
            errors.append(f'fixed_frame_age_s={self.fixed_frame_age_s} s must be >= 0')
        if self.frame_buffer < 1:
            errors.append(f'frame_buffer={self.frame_buffer} must be >= 1')
        for name in ('accuracy_report_s', 'log_throttle_s'):
            if not getattr(self, name) > 0.0:
                errors.append(f'{name}={getattr(self, name)} s must be > 0')
        return errors


class RfNode(Node):
    """One broadcast packet per command list, delivered late and sometimes not at all."""

    def __init__(self):
        super().__init__('rf_node')
        self.config = declare_config(self, RfNodeConfig)
        self.channel = RfChannel(self.config.channel_config())
        self.assembler = PacketAssembler(self.config.frame_age_estimate_mode,
                                         self.config.fixed_frame_age_s)
        self.tracker = WorldTracker(self.config.position_tolerance_m)
        self._frames: collections.OrderedDict[int, WorldState] = collections.OrderedDict()
        self._parked: dict[int, tuple] = {}
        self._empty_world = WorldState(0.0, 0, (None,) * field.TEAM_SIZE,
                                       (None,) * field.TEAM_SIZE, None)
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
        result = self.tracker.update(conversions.frame_from_msg(msg))
        if result.problems:
            self.get_logger().warning(
                f'/vision/frame {msg.frame_number}: ' + '; '.join(result.problems),
                throttle_duration_sec=self.config.log_throttle_s)
        if result.world is not None:
            self._frames[result.world.frame_number] = result.world
            self._frames.move_to_end(result.world.frame_number)
            while len(self._frames) > self.config.frame_buffer:
                self._frames.popitem(last=False)
        # Command lists that overtook their own vision frame (two DDS paths) wait for it; any
        # later frame releases them with the newest frame not after theirs.
        for frame_number in sorted(self._parked):
            if result.world is None or frame_number > result.world.frame_number:
                continue
            parked_msg, commands, send_mono_s = self._parked.pop(frame_number)
            self._transmit(parked_msg, commands, send_mono_s, self._frame_for(frame_number))

    def on_commands(self, msg: CommandList) -> None:
        send_mono_s = time.monotonic()
        commands, problems = conversions.commands_from_msg(msg)
        if problems:
            self.get_logger().warning(f'/maps/commands frame {msg.frame_number}: '
                                      + '; '.join(problems),
                                      throttle_duration_sec=self.config.log_throttle_s)
        world = self._frames.get(msg.frame_number)
        newest = next(reversed(self._frames), None)
        if world is None and newest is not None and msg.frame_number > newest:
            self._parked[msg.frame_number] = (msg, commands, send_mono_s)
            while len(self._parked) > self.config.frame_buffer:
                stale = min(self._parked)
                old_msg, old_commands, old_send = self._parked.pop(stale)
                self._transmit(old_msg, old_commands, old_send, self._frame_for(stale))
            return
        if world is None:
            world = self._frame_for(msg.frame_number)
        self._transmit(msg, commands, send_mono_s, world)

    def _frame_for(self, frame_number: int) -> WorldState:
        """The buffered world of that frame, else the newest one before it, else an empty one."""
        world = self._frames.get(frame_number)
        if world is not None:
            return world
        earlier = [n for n in self._frames if n <= frame_number]
        if earlier:
            chosen = max(earlier)
        elif self._frames:
            chosen = next(reversed(self._frames))
        else:
            self.get_logger().warning(
                f'/maps/commands frame {frame_number}: no vision frame yet, poses sent invalid',
                throttle_duration_sec=self.config.log_throttle_s)
            return self._empty_world
        self.get_logger().warning(
            f'/maps/commands frame {frame_number}: that vision frame is not here; using frame '
            f'{chosen}', throttle_duration_sec=self.config.log_throttle_s)
        return self._frames[chosen]

    def _transmit(self, msg: CommandList, commands, send_mono_s: float,
                  world: WorldState) -> None:
        # the command list's frame number and stamp, like its capture time: the frame it was
        # planned from (world is that frame, or the newest before it when it is gone)
        packet = self.assembler.assemble(world, commands,
                                         conversions.time_to_s(msg.header.stamp),
                                         msg.frame_number)
        transmission = self.channel.transmit(send_mono_s)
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
        now = self.get_clock().now()
        now_s = now.nanoseconds * 1e-9
        stamped = self.assembler.stamp(packet, now_s)
        if self.config.quantize_packet:
            decoded = rf_codec.decode(rf_codec.encode(stamped))
            stamped = dataclasses.replace(stamped, robots=decoded.robots, ball=decoded.ball,
                                          commands=decoded.commands)
        msg = conversions.rf_packet_msg(stamped, now.to_msg())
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
