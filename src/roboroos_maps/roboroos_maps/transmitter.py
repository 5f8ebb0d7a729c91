"""The PC's transmitter (paper 2.4) as one object: frames and command lists in, deliveries out.

No ROS and no clock: rf_node (wall clock over DDS, deliveries served by its own thread) and the
arena (simulated clock, deliveries on its event queue) call the same steps:
- on_frame(frame, now_s): the vision frame through this transmitter's world.WorldTracker (now_s:
  the receiver's clock the capture stamps are on) and into the frame_matcher.FrameMatcher;
- on_commands(command_list): a command list (its received_s on the channel's clock) to the
  matcher;
each returns the deliveries the matched lists became: the packet (rf_link.PacketAssembler)
with the channel's fate (rf_link.RfChannel: delay, broadcast and per-receiver loss), due at
deliver_time_s on the channel's clock, for the receivers that get it; lost broadcasts are only
counted. stamp(delivery, now_s) is the packet as it goes on the air at now_s: transmission stamp
and frame-age estimate filled in, quantised as the 74-byte encoding carries it (rf_codec) when
quantize_packet.
"""
from dataclasses import dataclass

from roboroos_common import field
from roboroos_maps import rf_codec
from roboroos_maps.frame_matcher import CommandListIn, FrameMatcher, Match
from roboroos_maps.parameters import RfNodeConfig
from roboroos_maps.rf_link import Packet, PacketAssembler, RfChannel
from roboroos_maps.world import FrameObs, WorldTracker


@dataclass(frozen=True)
class Delivery:
    """One packet for receivers (robot ids) at deliver_time_s (s, the channel's clock)."""

    deliver_time_s: float
    receivers: tuple[int, ...]
    packet: Packet


@dataclass(frozen=True)
class Sent:
    """What one input did: problems with it, notes on its matching, the deliveries it made."""

    problems: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()
    deliveries: tuple[Delivery, ...] = ()


class Transmitter:
    """Tracker, matcher, assembler and channel of rf_node, in one plain object."""

    def __init__(self, config: RfNodeConfig):
        errors = config.validate()
        if errors:
            raise ValueError('; '.join(errors))
        self.config = config
        self.channel = RfChannel(config.channel_config())
        self.assembler = PacketAssembler(config.frame_age_estimate_mode,
                                         config.fixed_frame_age_s)
        self.tracker = WorldTracker(config.position_tolerance_m, config.max_future_stamp_s)
        self.matcher = FrameMatcher(config.frame_buffer)
        self.sent = 0
        self.lost_broadcast = 0
        self.delivered = [0] * field.TEAM_SIZE

    def on_frame(self, frame: FrameObs, now_s: float) -> Sent:
        """One vision frame, received at now_s (the clock of the capture stamps)."""
        result = self.tracker.update(frame, now_s)
        matches = () if result.world is None else self.matcher.add_world(result.world)
        return self._send(matches, tuple(result.problems))

    def on_commands(self, command_list: CommandListIn, problems: tuple[str, ...] = ()) -> Sent:
        """One command list (problems: what its conversion refused, carried into the result)."""
        return self._send(self.matcher.add_commands(command_list), tuple(problems))

    def _send(self, matches: tuple[Match, ...], problems: tuple[str, ...]) -> Sent:
        notes, deliveries = [], []
        for match in matches:
            command_list = match.command_list
            if match.world_frame_number is None:
                notes.append(f'/maps/commands frame {command_list.frame_number}: no vision '
                             'frame yet, poses sent invalid')
            elif not match.exact:
                notes.append(f'/maps/commands frame {command_list.frame_number}: that vision '
                             f'frame is not here; using frame {match.world_frame_number}')
            # the command list's frame number and stamp, like its capture time: the frame it was
            # planned from (the world is that frame, or the newest before it when it is gone)
            packet = self.assembler.assemble(match.world, command_list.commands,
                                             command_list.capture_stamp_s,
                                             command_list.frame_number)
            transmission = self.channel.transmit(command_list.received_s)
            self.sent += 1
            if transmission.broadcast_lost:
                self.lost_broadcast += 1
            elif transmission.receivers:
                deliveries.append(Delivery(transmission.deliver_time_s, transmission.receivers,
                                           packet))
        return Sent(problems, tuple(notes), tuple(deliveries))

    def stamp(self, delivery: Delivery, now_s: float) -> Packet:
        """The delivery's packet as transmitted at now_s (s, the clock of the capture stamps);
        counts it as delivered to each of its receivers."""
        stamped = self.assembler.stamp(delivery.packet, now_s)
        for receiver in delivery.receivers:
            self.delivered[receiver] += 1
        return rf_codec.quantize(stamped) if self.config.quantize_packet else stamped
