"""What MAPS and the RF link know of the field: the last good pose of every object, and its age.

Field frame (REP 103, roboroos_common.field): metres, radians, origin at the field centre, +x toward
the opponent goal. Times are seconds on the vision capture clock (the VisionFrame header stamps).

A vision frame reports both teams and the ball; an object can be missing (valid=False), carry NaN
or lie off the table, and a whole frame can arrive out of order. WorldTracker keeps the last good
observation of each object and reports its age honestly (capture time of the newest accepted frame
minus capture time of that object's last good observation), so a consumer can decide when data is
too old. It never raises on input: it returns the problems it found, each naming the field, for
the node shell to log. Paper section 2.2 (shared vision) and 2.4 (what the packet carries).

Ordering: a frame older than the newest accepted one is out of order and dropped, however old (the
tracker never resets its reference to follow a stamp from the past). So that no single frame can
become a reference the real frames never reach, a frame stamped more than max_future_stamp_s
ahead of the receiver's clock (now_s, the caller's) is refused before it touches any state: the
camera, vision, MAPS and RF share one wall clock (docs/architecture.md, Timing model), so a
genuine capture stamp is never ahead of its receiver's time.
"""
import math
from dataclasses import dataclass

from roboroos_common import field
from roboroos_common.vocabulary import Team

_TEAM_VALUES = frozenset(int(team) for team in Team)


@dataclass(frozen=True)
class RobotObs:
    """One robot as a vision frame reports it (not yet checked: team may be no Team value)."""

    team: int
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float
    valid: bool = True
    confidence: float = 1.0


@dataclass(frozen=True)
class BallObs:
    """The ball as a vision frame reports it (not yet checked)."""

    x_m: float
    y_m: float
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    valid: bool = True
    confidence: float = 1.0


@dataclass(frozen=True)
class FrameObs:
    """One vision frame: capture stamp (s), frame number, every robot it lists, the ball."""

    stamp_s: float
    frame_number: int
    robots: tuple[RobotObs, ...]
    ball: BallObs


@dataclass(frozen=True)
class TrackedRobot:
    """Last good pose of one robot; age_s = newest frame stamp - stamp of this pose (s)."""

    team: Team
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float
    age_s: float
    confidence: float = 1.0


@dataclass(frozen=True)
class TrackedBall:
    """Last good ball position and velocity; age_s as for TrackedRobot."""

    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    age_s: float
    confidence: float = 1.0


@dataclass(frozen=True)
class WorldState:
    """Snapshot after one accepted frame. ours/theirs are indexed by robot id; None = never seen."""

    stamp_s: float
    frame_number: int
    ours: tuple[TrackedRobot | None, ...]
    theirs: tuple[TrackedRobot | None, ...]
    ball: TrackedBall | None


@dataclass(frozen=True)
class UpdateResult:
    """What one frame did: the new world (None when the frame was rejected), problems, missing."""

    world: WorldState | None
    problems: tuple[str, ...]
    missing: tuple[str, ...]


def make_world(ours=(), theirs=(), ball=None, stamp_s: float = 0.0,
               frame_number: int = 0) -> WorldState:
    """A WorldState from (x, y, heading) tuples or None per id, fresh (age 0); for tests and tools.

    Args:
        ours: up to TEAM_SIZE entries of (x_m, y_m, heading_rad) or None, index = robot id.
        theirs: same for the opponents.
        ball: (x_m, y_m) or (x_m, y_m, vx_mps, vy_mps), or None.
    """
    def team(entries, team_id):
        robots = [None] * field.TEAM_SIZE
        for robot_id, pose in enumerate(entries):
            if pose is not None:
                robots[robot_id] = TrackedRobot(team_id, robot_id, float(pose[0]), float(pose[1]),
                                                float(pose[2]), 0.0)
        return tuple(robots)

    tracked_ball = None
    if ball is not None:
        vx, vy = (ball[2], ball[3]) if len(ball) >= 4 else (0.0, 0.0)
        tracked_ball = TrackedBall(float(ball[0]), float(ball[1]), float(vx), float(vy), 0.0)
    return WorldState(stamp_s, frame_number, team(ours, Team.OURS), team(theirs, Team.THEIRS),
                      tracked_ball)


def robot_position_ok(x_m: float, y_m: float, tolerance_m: float) -> bool:
    """A robot centre must be on the table, within tolerance_m beyond its edge at most.

    The same rule as the robot's packet check (roboroos_robot.packet_checks, pose_margin_m), so
    a pose accepted here never gets a whole packet rejected on the robot.
    """
    return field.in_field(x_m, y_m, margin_m=-tolerance_m)


def ball_position_ok(x_m: float, y_m: float, tolerance_m: float) -> bool:
    """The ball can be on the table (within tolerance_m) or inside either goal."""
    if field.in_field(x_m, y_m, margin_m=-tolerance_m):
        return True
    return (math.isfinite(x_m) and field.in_goal_mouth_y(y_m)
            and abs(x_m) <= field.HALF_LENGTH_M + field.GOAL_DEPTH_M)


@dataclass(frozen=True)
class TrackerConfig:
    """WorldTracker settings: the default of every node that tracks /vision/frame."""

    position_tolerance_m: float = 0.05   # poses this far off the table are accepted (m)
    max_future_stamp_s: float = 0.25     # capture stamps this far ahead of now are accepted (s)

    def validate(self) -> list[str]:
        errors = []
        if not (math.isfinite(self.position_tolerance_m) and self.position_tolerance_m >= 0.0):
            errors.append(f'position_tolerance_m={self.position_tolerance_m} m must be >= 0')
        if not (math.isfinite(self.max_future_stamp_s) and self.max_future_stamp_s >= 0.0):
            errors.append(f'max_future_stamp_s={self.max_future_stamp_s} s must be >= 0')
        return errors


class WorldTracker:
    """Keeps the last good observation of the 10 robots and the ball across vision frames."""

    def __init__(self, position_tolerance_m: float = TrackerConfig.position_tolerance_m,
                 max_future_stamp_s: float = TrackerConfig.max_future_stamp_s):
        self.configure(TrackerConfig(position_tolerance_m, max_future_stamp_s))
        self._last_stamp_s: float | None = None
        # (team, id) -> (RobotObs, stamp_s of that observation)
        self._robots: dict[tuple[int, int], tuple[RobotObs, float]] = {}
        self._ball: tuple[BallObs, float] | None = None

    def configure(self, config: TrackerConfig) -> None:
        """A runtime update of the settings; the tracked objects are kept.

        Raises:
            ValueError: config.validate() found problems (each names its field).
        """
        errors = config.validate()
        if errors:
            raise ValueError('; '.join(errors))
        self._tolerance_m = config.position_tolerance_m
        self._max_future_s = config.max_future_stamp_s

    @property
    def last_stamp_s(self) -> float | None:
        """Capture stamp of the newest accepted frame (s), None before the first."""
        return self._last_stamp_s

    def update(self, frame: FrameObs, now_s: float) -> UpdateResult:
        """Take in one frame; returns the world after it, or world=None if it was rejected.

        Args:
            frame: as received.
            now_s: the receiver's time on the capture stamps' clock (the wall clock, s).
        """
        if not math.isfinite(frame.stamp_s):
            return UpdateResult(None, (f'header.stamp={frame.stamp_s} is not finite',), ())
        if frame.stamp_s - now_s > self._max_future_s:
            return UpdateResult(None, (
                f'header.stamp={frame.stamp_s:.3f} s is {frame.stamp_s - now_s:.3f} s ahead of '
                f'the receiver clock ({now_s:.3f} s; max_future_stamp_s={self._max_future_s} s): '
                f'frame {frame.frame_number} ignored',), ())
        if self._last_stamp_s is not None and frame.stamp_s < self._last_stamp_s:
            return UpdateResult(None, (
                f'header.stamp={frame.stamp_s:.3f} s is older than the last frame '
                f'({self._last_stamp_s:.3f} s): out of order, frame {frame.frame_number} '
                'ignored',), ())
        problems: list[str] = []
        missing: list[str] = []
        seen: set[tuple[int, int]] = set()
        for index, robot in enumerate(frame.robots):
            label = f'robots[{index}]'
            if robot.team not in _TEAM_VALUES:
                problems.append(f'{label}.team={robot.team} is not 0 (ours) or 1 (theirs)')
                continue
            if not 0 <= robot.robot_id < field.TEAM_SIZE:
                problems.append(f'{label}.id={robot.robot_id} is outside 0..{field.TEAM_SIZE - 1}')
                continue
            key = (Team(robot.team), robot.robot_id)
            name = f'{label} ({key[0].label} {robot.robot_id})'
            if key in seen:
                problems.append(f'{name}: duplicate of an earlier entry, ignored')
                continue
            seen.add(key)
            if not robot.valid:
                missing.append(name)
                continue
            bad = _robot_problem(robot, self._tolerance_m)
            if bad:
                problems.append(f'{name}.{bad}')
                continue
            self._robots[key] = (robot, frame.stamp_s)
        for team in Team:
            for robot_id in range(field.TEAM_SIZE):
                if (team, robot_id) not in seen:
                    missing.append(f'{team.label} {robot_id} (not listed)')
        ball = frame.ball
        if not ball.valid:
            missing.append('ball')
        else:
            bad = _ball_problem(ball, self._tolerance_m)
            if bad:
                problems.append(f'ball.{bad}')
            else:
                self._ball = (ball, frame.stamp_s)
        self._last_stamp_s = frame.stamp_s
        return UpdateResult(self._snapshot(frame), tuple(problems), tuple(missing))

    def _snapshot(self, frame: FrameObs) -> WorldState:
        teams = []
        for team in Team:
            robots = []
            for robot_id in range(field.TEAM_SIZE):
                entry = self._robots.get((team, robot_id))
                if entry is None:
                    robots.append(None)
                    continue
                obs, stamp_s = entry
                robots.append(TrackedRobot(team, robot_id, obs.x_m, obs.y_m,
                                           field.wrap_angle(obs.heading_rad),
                                           frame.stamp_s - stamp_s, obs.confidence))
            teams.append(tuple(robots))
        tracked_ball = None
        if self._ball is not None:
            obs, stamp_s = self._ball
            tracked_ball = TrackedBall(obs.x_m, obs.y_m, obs.vx_mps, obs.vy_mps,
                                       frame.stamp_s - stamp_s, obs.confidence)
        return WorldState(frame.stamp_s, frame.frame_number, teams[0], teams[1], tracked_ball)


def _robot_problem(robot: RobotObs, tolerance_m: float) -> str:
    for name, value in (('x', robot.x_m), ('y', robot.y_m), ('heading', robot.heading_rad)):
        if not math.isfinite(value):
            return f'{name}={value} is not finite'
    if not robot_position_ok(robot.x_m, robot.y_m, tolerance_m):
        return (f'(x, y)=({robot.x_m:.3f}, {robot.y_m:.3f}) m is outside the '
                f'{field.FIELD_LENGTH_M} x {field.FIELD_WIDTH_M} m field')
    return ''


def _ball_problem(ball: BallObs, tolerance_m: float) -> str:
    for name, value in (('x', ball.x_m), ('y', ball.y_m), ('vx', ball.vx_mps),
                        ('vy', ball.vy_mps)):
        if not math.isfinite(value):
            return f'{name}={value} is not finite'
    if not ball_position_ok(ball.x_m, ball.y_m, tolerance_m):
        return (f'(x, y)=({ball.x_m:.3f}, {ball.y_m:.3f}) m is outside the field and the goals')
    return ''
