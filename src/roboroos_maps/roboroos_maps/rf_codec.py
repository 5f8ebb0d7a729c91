"""A compact 1998-style binary encoding of the broadcast packet, and the link budget it implies.

Paper section 2.4: one single-channel FM transmitter (Radiometrix SIL series, 418/433 MHz) on the
PC's spare serial port, a packet each frame. The encoding is ours (the paper gives no layout); it
is what an 8-bit microcontroller of the time would parse easily. Little-endian:

    offset size  field
    0      1     sync byte 0xA5
    1      1     sequence number mod 256
    2      1     frame-age estimate, ms, saturated at 255
    3      2     validity bits: bit i = robot i seen (ours 0-4, theirs 5-9), bit 10 = ball
    5      50    10 robots x (x int16 mm, y int16 mm, heading uint8 in 2*pi/256 steps)
    55     4     ball x, y int16 mm
    59     4     ball vx, vy int16 mm/s (our addition: the paper's robots derive ball velocity
                 from the previous two reported positions; drop these 4 bytes to match it)
    63     10    5 commands x uint16: kind in bits 15-14, 14-bit argument
                   HALT    0
                   GOTO    col << 4 | row              (5 + 4 bits, the 30x15 grid)
                   KICK    xq << 7 | yq, 7 bits each over the field length / width
                           (21.6 mm x 12.0 mm steps)
                   KICKOFF angle in 2*pi/16384 steps
    73     1     checksum: sum of bytes 0..72 mod 256
    total  74 bytes

Quantisation: 1 mm in position (+-0.5 mm error), 1.41 deg in heading (+-0.7 deg, well under the
+-15 deg vision noise of section 2.2), 1 mm/s in ball velocity.
"""
import math
import struct
from dataclasses import replace

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Team
from roboroos_maps.planner import Command
from roboroos_maps.rf_link import Packet, PacketBall, PacketRobot

SYNC_BYTE = 0xA5
_HEADER = struct.Struct('<BBBH')
_ROBOT = struct.Struct('<hhB')
_BALL = struct.Struct('<hhhh')
_COMMAND = struct.Struct('<H')
PACKET_BYTES = (_HEADER.size + 2 * field.TEAM_SIZE * _ROBOT.size + _BALL.size
                + field.TEAM_SIZE * _COMMAND.size + 1)
_KICK_STEPS = 127
_ANGLE_STEPS = 1 << 14


class PacketFormatError(ValueError):
    """Bytes that are not a packet of this encoding (length, sync or checksum)."""


def _mm(value_m: float) -> int:
    return max(-32768, min(32767, int(round(value_m * 1000.0))))


def _heading_code(heading_rad: float) -> int:
    return int(round(field.wrap_angle(heading_rad) / (2.0 * math.pi) * 256.0)) % 256


def _heading_rad(code: int) -> float:
    return field.wrap_angle(code * 2.0 * math.pi / 256.0)


def encode_command(command: Command) -> int:
    """The 16-bit code of one command.

    Raises:
        ValueError: a GOTO cell outside the 30x15 grid.
    """
    kind = CommandKind(command.kind)
    if kind == CommandKind.HALT:
        argument = 0
    elif kind == CommandKind.GOTO:
        col, row = int(command.x), int(command.y)
        if not (0 <= col < field.GRID_COLS and 0 <= row < field.GRID_ROWS):
            raise ValueError(f'GOTO cell ({col}, {row}) is outside the '
                             f'{field.GRID_COLS}x{field.GRID_ROWS} grid')
        argument = col << 4 | row
    elif kind == CommandKind.KICK:
        xq = round((command.x + field.HALF_LENGTH_M) / field.FIELD_LENGTH_M * _KICK_STEPS)
        yq = round((command.y + field.HALF_WIDTH_M) / field.FIELD_WIDTH_M * _KICK_STEPS)
        argument = min(max(int(xq), 0), _KICK_STEPS) << 7 | min(max(int(yq), 0), _KICK_STEPS)
    else:
        argument = int(round(field.wrap_angle(command.x) / (2.0 * math.pi)
                             * _ANGLE_STEPS)) % _ANGLE_STEPS
    return int(kind) << 14 | argument


def decode_command(robot_id: int, code: int) -> Command:
    """The Command a 16-bit code stands for."""
    kind = CommandKind(code >> 14)
    argument = code & 0x3FFF
    if kind == CommandKind.HALT:
        return Command(robot_id, kind)
    if kind == CommandKind.GOTO:
        return Command(robot_id, kind, float(argument >> 4), float(argument & 0xF))
    if kind == CommandKind.KICK:
        x = (argument >> 7) / _KICK_STEPS * field.FIELD_LENGTH_M - field.HALF_LENGTH_M
        y = (argument & 0x7F) / _KICK_STEPS * field.FIELD_WIDTH_M - field.HALF_WIDTH_M
        return Command(robot_id, kind, x, y)
    return Command(robot_id, kind, field.wrap_angle(argument * 2.0 * math.pi / _ANGLE_STEPS), 0.0)


def encode(packet: Packet) -> bytes:
    """The packet as PACKET_BYTES bytes (frame_age_s None is sent as 0 ms)."""
    age_ms = 0 if packet.frame_age_s is None else int(round(packet.frame_age_s * 1000.0))
    valid_bits = 0
    for index, robot in enumerate(packet.robots):
        valid_bits |= int(robot.valid) << index
    valid_bits |= int(packet.ball.valid) << 10
    body = bytearray(_HEADER.pack(SYNC_BYTE, packet.sequence % 256, min(max(age_ms, 0), 255),
                                  valid_bits))
    for robot in packet.robots:
        body += _ROBOT.pack(_mm(robot.x_m), _mm(robot.y_m), _heading_code(robot.heading_rad))
    ball = packet.ball
    body += _BALL.pack(_mm(ball.x_m), _mm(ball.y_m), _mm(ball.vx_mps), _mm(ball.vy_mps))
    for command in packet.commands:
        body += _COMMAND.pack(encode_command(command))
    body.append(sum(body) % 256)
    return bytes(body)


def decode(data: bytes, capture_stamp_s: float = 0.0) -> Packet:
    """A Packet from bytes made by encode(); sequence is mod 256, frame age in whole ms.

    Raises:
        PacketFormatError: wrong length, sync byte or checksum.
    """
    if len(data) != PACKET_BYTES:
        raise PacketFormatError(f'packet is {len(data)} bytes, expected {PACKET_BYTES}')
    if data[0] != SYNC_BYTE:
        raise PacketFormatError(f'sync byte 0x{data[0]:02X}, expected 0x{SYNC_BYTE:02X}')
    if sum(data[:-1]) % 256 != data[-1]:
        raise PacketFormatError('checksum mismatch')
    _, sequence, age_ms, valid_bits = _HEADER.unpack_from(data, 0)
    offset = _HEADER.size
    robots = []
    for index in range(2 * field.TEAM_SIZE):
        x_mm, y_mm, heading = _ROBOT.unpack_from(data, offset)
        offset += _ROBOT.size
        valid = bool(valid_bits >> index & 1)
        team = Team.OURS if index < field.TEAM_SIZE else Team.THEIRS
        robots.append(PacketRobot(team, index % field.TEAM_SIZE, x_mm / 1000.0, y_mm / 1000.0,
                                  _heading_rad(heading), valid, 1.0 if valid else 0.0))
    x_mm, y_mm, vx, vy = _BALL.unpack_from(data, offset)
    offset += _BALL.size
    ball_valid = bool(valid_bits >> 10 & 1)
    ball = PacketBall(x_mm / 1000.0, y_mm / 1000.0, vx / 1000.0, vy / 1000.0, ball_valid,
                      1.0 if ball_valid else 0.0)
    commands = []
    for robot_id in range(field.TEAM_SIZE):
        (code,) = _COMMAND.unpack_from(data, offset)
        offset += _COMMAND.size
        commands.append(decode_command(robot_id, code))
    return Packet(sequence, capture_stamp_s, tuple(robots), ball, tuple(commands),
                  frame_age_s=age_ms / 1000.0)


def quantize(packet: Packet) -> Packet:
    """The packet with its poses, ball and commands as this encoding carries them.

    Sequence, frame number, stamps and frame age keep their full precision (the RfPacket topic
    carries them whole; docs/maps_rf.md, quantize_packet).
    """
    decoded = decode(encode(packet))
    return replace(packet, robots=decoded.robots, ball=decoded.ball, commands=decoded.commands)


def link_utilisation(packet_bytes: int, rate_hz: float, bit_rate_bps: float,
                     bits_per_byte: float = 10.0) -> float:
    """Fraction of a link's capacity one packet per frame needs (UART 8N1: 10 bits a byte)."""
    return packet_bytes * bits_per_byte * rate_hz / bit_rate_bps
