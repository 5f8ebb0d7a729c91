"""The broadcast FM link of paper section 2.4: packet assembly and a seeded channel model.

"The communications network is based on a broadcast system with a single transmitter (the PC) and
five receivers (the robots). The PC transmits packet information each frame [...] Each packet
contains an estimate of the time since the frame was captured, position and heading information
for the 10 robots on the field and the list of planner commands for each of the robots."

Times are seconds; the channel works on whatever clock its caller uses (the node: time.monotonic
for scheduling). Poses are field-frame metres and radians.

Channel model, per transmitted packet (all draws from one seeded numpy Generator, in a fixed order
per packet so a run is reproducible whatever the outcomes):
- delay d >= 0 with mean delay_mean_s and standard deviation delay_jitter_s: 'gamma' (shape
  k = (mean/jitter)^2, scale = jitter^2/mean: non-negative and right-skewed like a queue) or
  'normal' (truncated at 0 by redrawing). The delay is the same for all five receivers: it models
  the PC's serial queue and air time of the one broadcast, which every receiver hears at once.
- broadcast loss: with probability broadcast_loss_ratio the packet is lost for everyone;
- receiver loss: otherwise each receiver independently misses it with probability
  receiver_loss_ratio.
- Order: with in_order=True (default) a packet is never delivered before the previous one
  (deliver = max(send + d, previous deliver)): one transmitter clocks bytes out of one serial
  port, so an FM packet cannot overtake the one before it. in_order=False delivers at send + d.
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Team
from roboroos_maps.planner import Command
from roboroos_maps.world import WorldState

FRAME_AGE_MODES = ('measured', 'fixed')
JITTER_DISTRIBUTIONS = ('gamma', 'normal')


@dataclass(frozen=True)
class PacketRobot:
    """One robot in a packet: field pose (m, rad); valid=False when not seen in this frame."""

    team: Team
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float
    valid: bool
    confidence: float = 0.0


@dataclass(frozen=True)
class PacketBall:
    """The ball in a packet (m, m/s)."""

    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    valid: bool
    confidence: float = 0.0


@dataclass(frozen=True)
class Packet:
    """One broadcast packet. frame_age_s is None until the packet is stamped for transmission.

    sequence counts transmitted packets; frame_number is the camera frame index of the vision
    frame the packet was planned from (VisionFrame.frame_number: every capture counts, so frames
    vision or the link lost leave gaps), what the robot's frame-age estimator needs."""

    sequence: int
    capture_stamp_s: float
    robots: tuple[PacketRobot, ...]     # ours 0..4 then theirs 0..4
    ball: PacketBall
    commands: tuple[Command, ...]       # robots 0..4 of ours
    frame_age_s: float | None = None
    transmit_stamp_s: float | None = None
    frame_number: int = 0


@dataclass(frozen=True)
class FrameAgeConfig:
    """How the PC estimates the frame age it sends (see PacketAssembler)."""

    frame_age_estimate_mode: str = 'measured'
    fixed_frame_age_s: float = 0.12

    def validate(self) -> list[str]:
        errors = []
        if self.frame_age_estimate_mode not in FRAME_AGE_MODES:
            errors.append(f'frame_age_estimate_mode={self.frame_age_estimate_mode!r} is not one '
                          f'of {FRAME_AGE_MODES}')
        if not (math.isfinite(self.fixed_frame_age_s) and self.fixed_frame_age_s >= 0.0):
            errors.append(f'fixed_frame_age_s={self.fixed_frame_age_s} s must be finite and >= 0')
        return errors


class PacketAssembler:
    """Numbers packets and fills the PC's frame-age estimate.

    frame_age_estimate_mode 'measured': transmission time - capture stamp, both on the capture
    clock (what a PC that stamps its frames and knows when its serial port finished sending would
    compute); 'fixed': fixed_frame_age_s whatever happened (the paper's "estimate" as a constant).
    """

    def __init__(self, frame_age_estimate_mode: str = FrameAgeConfig.frame_age_estimate_mode,
                 fixed_frame_age_s: float = FrameAgeConfig.fixed_frame_age_s):
        errors = FrameAgeConfig(frame_age_estimate_mode, fixed_frame_age_s).validate()
        if errors:
            raise ValueError('; '.join(errors))
        self.mode = frame_age_estimate_mode
        self.fixed_frame_age_s = fixed_frame_age_s
        self._next_sequence = 0

    def assemble(self, world: WorldState, commands, capture_stamp_s: float,
                 frame_number: int = 0) -> Packet:
        """A packet from the world after one frame and that frame's commands; numbers it.

        Args:
            world: last good poses; an object counts as valid when it was seen in this frame.
            commands: Commands for robots 0..4 (missing ids are sent as HALT).
            capture_stamp_s: capture time of the frame the commands were planned from (s).
            frame_number: camera frame index of that frame (copied into the packet).
        """
        robots = []
        for team, tracked in ((Team.OURS, world.ours), (Team.THEIRS, world.theirs)):
            for robot_id in range(field.TEAM_SIZE):
                robot = tracked[robot_id] if robot_id < len(tracked) else None
                if robot is None:
                    robots.append(PacketRobot(team, robot_id, 0.0, 0.0, 0.0, False))
                else:
                    fresh = robot.age_s <= 0.0
                    robots.append(PacketRobot(team, robot_id, robot.x_m, robot.y_m,
                                              robot.heading_rad, fresh,
                                              robot.confidence if fresh else 0.0))
        if world.ball is None:
            ball = PacketBall(0.0, 0.0, 0.0, 0.0, False)
        else:
            fresh = world.ball.age_s <= 0.0
            ball = PacketBall(world.ball.x_m, world.ball.y_m, world.ball.vx_mps,
                              world.ball.vy_mps, fresh, world.ball.confidence if fresh else 0.0)
        by_id = {c.robot_id: c for c in commands}
        ordered = tuple(by_id.get(i, Command(i, CommandKind.HALT)) for i in range(field.TEAM_SIZE))
        packet = Packet(self._next_sequence, capture_stamp_s, tuple(robots), ball, ordered,
                        frame_number=int(frame_number) & 0xFFFFFFFF)
        self._next_sequence = (self._next_sequence + 1) % (1 << 32)
        return packet

    def frame_age_s(self, capture_stamp_s: float, transmit_stamp_s: float) -> float:
        """The PC's estimate of transmission time - capture time (s), never negative."""
        if self.mode == 'fixed':
            return self.fixed_frame_age_s
        return max(0.0, transmit_stamp_s - capture_stamp_s)

    def stamp(self, packet: Packet, transmit_stamp_s: float) -> Packet:
        """The packet with its transmission stamp and frame-age estimate filled in."""
        return replace(packet, transmit_stamp_s=transmit_stamp_s,
                       frame_age_s=self.frame_age_s(packet.capture_stamp_s, transmit_stamp_s))


@dataclass(frozen=True)
class ChannelConfig:
    """Channel parameters (see the module docstring)."""

    delay_mean_s: float = 0.08
    delay_jitter_s: float = 0.01
    jitter_distribution: str = 'gamma'
    broadcast_loss_ratio: float = 0.0
    receiver_loss_ratio: float = 0.0
    receivers: int = field.TEAM_SIZE
    in_order: bool = True
    seed: int = 0

    def validate(self) -> list[str]:
        errors = []
        for name in ('delay_mean_s', 'delay_jitter_s'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                errors.append(f'{name}={value} s must be finite and >= 0')
        if self.jitter_distribution not in JITTER_DISTRIBUTIONS:
            errors.append(f'jitter_distribution={self.jitter_distribution!r} is not one of '
                          f'{JITTER_DISTRIBUTIONS}')
        if (self.jitter_distribution == 'gamma' and self.delay_jitter_s > 0.0
                and self.delay_mean_s <= 0.0):
            errors.append('gamma jitter needs delay_mean_s > 0')
        for name in ('broadcast_loss_ratio', 'receiver_loss_ratio'):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.0 <= value <= 1.0):
                errors.append(f'{name}={value} must be in [0, 1]')
        if self.receivers < 1:
            errors.append(f'receivers={self.receivers} must be >= 1')
        if self.seed < 0:
            errors.append(f'seed={self.seed} must be >= 0')
        return errors


@dataclass(frozen=True)
class Transmission:
    """What the channel did with one packet: its delay, delivery time and who receives it."""

    send_time_s: float
    delay_s: float               # the sampled delay
    deliver_time_s: float        # send + delay, pushed later if in_order demands it
    receivers: tuple[int, ...]   # receiver indices 0..receivers-1 that get it
    broadcast_lost: bool


class RfChannel:
    """Seeded delay and loss for each broadcast packet."""

    def __init__(self, config: ChannelConfig):
        errors = config.validate()
        if errors:
            raise ValueError('invalid channel: ' + '; '.join(errors))
        self.config = config
        self._rng = np.random.default_rng(config.seed)
        self._last_deliver_s = -math.inf

    def sample_delay_s(self) -> float:
        """One delay draw (s), >= 0, mean delay_mean_s, standard deviation delay_jitter_s."""
        mean, jitter = self.config.delay_mean_s, self.config.delay_jitter_s
        if jitter <= 0.0:
            return mean
        if self.config.jitter_distribution == 'gamma':
            shape = (mean / jitter) ** 2
            return float(self._rng.gamma(shape, jitter * jitter / mean))
        while True:
            delay = float(self._rng.normal(mean, jitter))
            if delay >= 0.0:
                return delay

    def transmit(self, send_time_s: float) -> Transmission:
        """Decide the fate of one packet sent at send_time_s (s, caller's clock)."""
        delay = self.sample_delay_s()
        broadcast_lost = bool(self._rng.random() < self.config.broadcast_loss_ratio)
        receiver_draws = self._rng.random(self.config.receivers)
        deliver = send_time_s + delay
        if self.config.in_order:
            deliver = max(deliver, self._last_deliver_s)
        if broadcast_lost:
            receivers: tuple[int, ...] = ()
        else:
            receivers = tuple(int(i) for i in np.flatnonzero(
                receiver_draws >= self.config.receiver_loss_ratio))
            self._last_deliver_s = deliver
        return Transmission(send_time_s, delay, deliver, receivers, broadcast_lost)
