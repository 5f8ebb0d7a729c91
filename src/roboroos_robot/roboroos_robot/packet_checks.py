"""The RF packet as the robot's core sees it, and the checks a packet must pass (no ROS).

Paper 2.4: one broadcast packet per vision frame carries every robot's pose, the ball and one
command per robot of ours. A packet with a NaN, an off-table pose, an unknown command or a
sequence number that is not newer than the last accepted one is rejected whole; the robot keeps
going on what it had. Each problem names the field it is about.

Sequence numbers: a packet is stale (or a duplicate) when sequence <= the last accepted one. A PC
that restarted starts again from a low number; after restart_after_rejects consecutive stale
packets the gate accepts the new numbering (the alternative is a robot that never listens again).
"""
import math
from dataclasses import dataclass

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Team

from .validation import field_errors

_TEAMS = frozenset(int(team) for team in Team)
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

    def validate(self) -> list[str]:
        errors = field_errors(self, positive=('max_frame_age_s',),
                              non_negative=('pose_margin_m',))
        if self.restart_after_rejects < 1:
            errors.append(f'restart_after_rejects {self.restart_after_rejects} must be >= 1')
        return errors


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def _robot_problems(index: int, report: RobotReport, margin_m: float) -> list[str]:
    name = f'robots[{index}] (team {report.team} id {report.id})'
    if report.team not in _TEAMS:
        return [f'{name}.team {report.team} is not 0 or 1']
    if not report.valid:
        return []                      # not seen this frame: not used, so not checked
    if not _finite(report.x_m, report.y_m, report.heading_rad):
        return [f'{name} pose ({report.x_m}, {report.y_m}, {report.heading_rad}) is not finite']
    if not field.in_field(report.x_m, report.y_m, -margin_m):
        return [f'{name} pose ({report.x_m:.3f} m, {report.y_m:.3f} m) is off the field']
    return []


def _ball_problems(ball: BallReport, margin_m: float) -> list[str]:
    if not ball.valid:
        return []
    if not _finite(ball.x_m, ball.y_m):
        return [f'ball position ({ball.x_m}, {ball.y_m}) is not finite']
    in_goal = (field.in_goal_mouth_y(ball.y_m)
               and abs(ball.x_m) <= field.FIELD_LENGTH_M / 2.0 + field.GOAL_DEPTH_M)
    if not (field.in_field(ball.x_m, ball.y_m, -margin_m) or in_goal):
        return [f'ball position ({ball.x_m:.3f} m, {ball.y_m:.3f} m) is off the field']
    return []


def _command_problems(index: int, command: CommandReport) -> list[str]:
    name = f'commands[{index}] (robot {command.robot_id})'
    if command.command not in _COMMANDS:
        return [f'{name}.command {command.command} is unknown']
    if not _finite(command.x, command.y):
        return [f'{name} x, y ({command.x}, {command.y}) are not finite']
    if command.command == CommandKind.GOTO:
        col, row = command.x, command.y
        if (col != int(col) or row != int(row) or not 0 <= col < field.GRID_COLS
                or not 0 <= row < field.GRID_ROWS):
            return [f'{name} GOTO cell ({col}, {row}) is not a cell of the '
                    f'{field.GRID_COLS}x{field.GRID_ROWS} grid']
    if command.command == CommandKind.KICK and not (
            abs(command.x) <= field.FIELD_LENGTH_M / 2.0 + field.GOAL_DEPTH_M
            and abs(command.y) <= field.FIELD_WIDTH_M / 2.0):
        return [f'{name} KICK target ({command.x:.3f} m, {command.y:.3f} m) is off the field']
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
    """Accepts strictly increasing sequence numbers; adopts a new numbering after a restart."""

    def __init__(self, restart_after_rejects: int):
        self._restart_after = restart_after_rejects
        self.last: int | None = None
        self._stale_in_a_row = 0

    def check(self, sequence: int) -> str | None:
        """None if the sequence is acceptable (does not record it), else the problem."""
        if self.last is None or sequence > self.last:
            return None
        if self._stale_in_a_row + 1 >= self._restart_after:
            return None
        kind = 'a duplicate' if sequence == self.last else 'stale'
        return f'sequence {sequence} is {kind} (last accepted {self.last})'

    def accept(self, sequence: int) -> None:
        self.last = sequence
        self._stale_in_a_row = 0

    def reject(self) -> None:
        self._stale_in_a_row += 1


class LinkWatchdog:
    """No accepted packet for timeout_s (or none yet): the link is down and the robot halts."""

    def __init__(self, timeout_s: float):
        self.timeout_s = timeout_s
        self._last_s: float | None = None

    def feed(self, now_s: float) -> None:
        self._last_s = now_s

    def expired(self, now_s: float) -> bool:
        return self._last_s is None or now_s - self._last_s > self.timeout_s
