"""The RF packet as the robot's core sees it, and the checks a packet must pass (no ROS).

Paper 2.4: one broadcast packet per vision frame carries every robot's pose, the ball and one
command per robot of ours. A packet with a NaN, an off-table pose, an unknown command or a
sequence number that is not newer than the last accepted one is rejected whole; the robot keeps
going on what it had. Each problem names the field it is about.

Sequence numbers (RfPacket.sequence, uint32: the PC counts modulo 2**32, rf_link.PacketAssembler)
are compared as serial numbers: the forward distance d = (sequence - last accepted) mod 2**32.
A packet is next when 1 <= d <= max_sequence_jump (lost packets leave gaps; 250 packets are 10 s
at 25 Hz), so the count wrapping from 2**32 - 1 to 0 is just the next packet. d = 0 is a
duplicate; a larger d is stale (behind) or a jump no sender makes, and a packet carrying it never
becomes the last accepted one, so one hostile number cannot lock the real sender out. A PC that
restarted counts again from 0: after restart_after_rejects rejected packets in a row that count
up among themselves (each 1..max_sequence_jump past the one before) the gate adopts the new
numbering (the alternative is a robot that never listens again); rejected numbers that do not
count up (a repeated or random hostile sequence) never add up to an adoption.
"""
import math
from dataclasses import dataclass

from roboroos_common import field
from roboroos_common.validation import field_errors
from roboroos_common.vocabulary import CommandKind, Team

_TEAMS = frozenset(int(team) for team in Team)
SEQUENCE_MODULUS = 1 << 32        # RfPacket.sequence is a uint32
_COMMANDS = frozenset(int(kind) for kind in CommandKind)


def capture_time_ns(stamp_ns: int, age_s: float, now_ns: int) -> int:
    """When vision data age_s old at stamp_ns was captured (ns); an unset stamp (0) counts as
    now_ns."""
    return (stamp_ns if stamp_ns > 0 else now_ns) - int(age_s * 1e9)


@dataclass(frozen=True)
class RobotReport:
    """team: the raw wire value (a Team when the checks pass); id 0-4; pose in the field frame."""

    team: int
    id: int
    x_m: float
    y_m: float
    heading_rad: float
    valid: bool


@dataclass(frozen=True)
class BallReport:
    x_m: float
    y_m: float
    valid: bool


@dataclass(frozen=True)
class CommandReport:
    robot_id: int
    command: int
    x: float
    y: float


@dataclass(frozen=True)
class Packet:
    """sequence; stamp_ns: transmission time (wall clock, 0 if unset); frame_age_s: the PC's
    estimate of transmission - capture time; frame_number: the camera frame index of the vision
    data (the frame-age estimator's k)."""

    sequence: int
    stamp_ns: int
    frame_age_s: float
    robots: tuple[RobotReport, ...]
    ball: BallReport
    commands: tuple[CommandReport, ...]
    frame_number: int = 0

    def capture_ns(self, now_ns: int) -> int:
        """Capture time of the vision data by the packet's own fields: stamp_ns - frame_age_s."""
        return capture_time_ns(self.stamp_ns, self.frame_age_s, now_ns)

    def robot(self, team: int, robot_id: int) -> RobotReport | None:
        for report in self.robots:
            if report.team == team and report.id == robot_id:
                return report
        return None

    def command_for(self, robot_id: int) -> CommandReport | None:
        for command in self.commands:
            if command.robot_id == robot_id:
                return command
        return None


@dataclass(frozen=True)
class CheckConfig:
    pose_margin_m: float = 0.05        # vision may put a robot this far beyond the table edge
    max_frame_age_s: float = 1.0
    restart_after_rejects: int = 25
    max_sequence_jump: int = 250       # packets: a sequence further ahead is refused (10 s, 25 Hz)

    def validate(self) -> list[str]:
        errors = field_errors(self, positive=('max_frame_age_s',),
                              non_negative=('pose_margin_m',))
        if self.restart_after_rejects < 1:
            errors.append(f'restart_after_rejects {self.restart_after_rejects} must be >= 1')
        if not 1 <= self.max_sequence_jump < SEQUENCE_MODULUS // 2:
            errors.append(f'max_sequence_jump {self.max_sequence_jump} packets must be in '
                          f'1..{SEQUENCE_MODULUS // 2 - 1}')
        return errors


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def _robot_name(index: int, report: RobotReport) -> str:
    return f'robots[{index}] (team {report.team} id {report.id})'


def _robot_problems(index: int, report: RobotReport, margin_m: float) -> list[str]:
    # the name is made only for a problem: ten robots a packet, 120 packets a simulated second
    if report.team not in _TEAMS:
        return [f'{_robot_name(index, report)}.team {report.team} is not 0 or 1']
    if not report.valid:
        return []                      # not seen this frame: not used, so not checked
    if not _finite(report.x_m, report.y_m, report.heading_rad):
        return [f'{_robot_name(index, report)} pose ({report.x_m}, {report.y_m}, '
                f'{report.heading_rad}) is not finite']
    if not field.in_field(report.x_m, report.y_m, -margin_m):
        return [f'{_robot_name(index, report)} pose ({report.x_m:.3f} m, {report.y_m:.3f} m) '
                'is off the field']
    return []


def _ball_problems(ball: BallReport, margin_m: float) -> list[str]:
    if not ball.valid:
        return []
    if not _finite(ball.x_m, ball.y_m):
        return [f'ball position ({ball.x_m}, {ball.y_m}) is not finite']
    in_goal = (field.in_goal_mouth_y(ball.y_m)
               and abs(ball.x_m) <= field.HALF_LENGTH_M + field.GOAL_DEPTH_M)
    if not (field.in_field(ball.x_m, ball.y_m, -margin_m) or in_goal):
        return [f'ball position ({ball.x_m:.3f} m, {ball.y_m:.3f} m) is off the field']
    return []


def _command_name(index: int, command: CommandReport) -> str:
    return f'commands[{index}] (robot {command.robot_id})'


def _command_problems(index: int, command: CommandReport) -> list[str]:
    if command.command not in _COMMANDS:
        return [f'{_command_name(index, command)}.command {command.command} is unknown']
    if not _finite(command.x, command.y):
        return [f'{_command_name(index, command)} x, y ({command.x}, {command.y}) are not '
                'finite']
    if command.command == CommandKind.GOTO:
        col, row = command.x, command.y
        if (col != int(col) or row != int(row) or not 0 <= col < field.GRID_COLS
                or not 0 <= row < field.GRID_ROWS):
            return [f'{_command_name(index, command)} GOTO cell ({col}, {row}) is not a cell '
                    f'of the {field.GRID_COLS}x{field.GRID_ROWS} grid']
    if command.command == CommandKind.KICK and not (
            abs(command.x) <= field.HALF_LENGTH_M + field.GOAL_DEPTH_M
            and abs(command.y) <= field.HALF_WIDTH_M):
        return [f'{_command_name(index, command)} KICK target ({command.x:.3f} m, '
                f'{command.y:.3f} m) is off the field']
    return []


def packet_problems(packet: Packet, config: CheckConfig) -> list[str]:
    """Everything wrong with a packet's content (empty: good). Sequence is checked separately."""
    problems = []
    if not (math.isfinite(packet.frame_age_s)
            and 0.0 <= packet.frame_age_s <= config.max_frame_age_s):
        problems.append(f'frame_age {packet.frame_age_s} s is not in 0..{config.max_frame_age_s} s')
    for index, report in enumerate(packet.robots):
        problems += _robot_problems(index, report, config.pose_margin_m)
    problems += _ball_problems(packet.ball, config.pose_margin_m)
    for index, command in enumerate(packet.commands):
        problems += _command_problems(index, command)
    return problems


class SequenceGate:
    """Accepts the next sequence numbers (serial arithmetic modulo 2**32, within
    max_sequence_jump); adopts a new numbering after a restart (see the module docstring)."""

    def __init__(self, restart_after_rejects: int,
                 max_sequence_jump: int = CheckConfig.max_sequence_jump):
        self._restart_after = restart_after_rejects
        self._max_jump = max_sequence_jump
        self.last: int | None = None
        self._rejected_last: int | None = None    # the newest rejected sequence ...
        self._rejected_run = 0                    # ... and how many rejected ones counted up to it

    def _follows(self, sequence: int, previous: int) -> bool:
        return 1 <= (sequence - previous) % SEQUENCE_MODULUS <= self._max_jump

    def _run_with(self, sequence: int) -> int:
        """Length of the counting-up run of rejected packets if sequence were rejected now."""
        if self._rejected_last is not None and self._follows(sequence, self._rejected_last):
            return self._rejected_run + 1
        return 1

    def check(self, sequence: int) -> str | None:
        """None if the sequence is acceptable (does not record it), else the problem."""
        if not 0 <= sequence < SEQUENCE_MODULUS:
            return f'sequence {sequence} is not a uint32'
        if self.last is None or self._follows(sequence, self.last):
            return None
        if self._run_with(sequence) >= self._restart_after:
            return None
        ahead = (sequence - self.last) % SEQUENCE_MODULUS
        if ahead == 0:
            return f'sequence {sequence} is a duplicate (last accepted {self.last})'
        if ahead >= SEQUENCE_MODULUS // 2:
            return f'sequence {sequence} is stale (last accepted {self.last})'
        return (f'sequence {sequence} is {ahead} packets ahead of the last accepted {self.last} '
                f'(more than max_sequence_jump {self._max_jump})')

    def accept(self, sequence: int) -> None:
        self.last = sequence
        self._rejected_last = None
        self._rejected_run = 0

    def reject(self, sequence: int) -> None:
        """The packet with this sequence was refused by check()."""
        if 0 <= sequence < SEQUENCE_MODULUS:
            self._rejected_run = self._run_with(sequence)
            self._rejected_last = sequence


class LinkWatchdog:
    """No accepted packet for timeout_s (or none yet): the link is down and the robot halts."""

    def __init__(self, timeout_s: float):
        self.timeout_s = timeout_s
        self._last_s: float | None = None

    def feed(self, now_s: float) -> None:
        self._last_s = now_s

    def expired(self, now_s: float) -> bool:
        return self._last_s is None or now_s - self._last_s > self.timeout_s
