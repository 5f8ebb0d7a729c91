"""The referee of a simulated match: clock, stages, goals, score, restarts and drop balls (no ROS).

Field frame (REP 103): metres, radians, origin at the field centre; our team attacks +x, theirs
attacks -x, so a ball past x = +FIELD_LENGTH_M/2 is our goal and past -FIELD_LENGTH_M/2 theirs.
Times are seconds on whatever monotonic clock the caller uses (the node uses the wall clock).

Stages follow roboroos_msgs/RefereeState (paper 2.3: robots are halted and "moved by hand" before
kick-offs; here the simulator's place-objects service is the hand):

    PRE_GAME -start()-> PLACEMENT -> KICKOFF -> PLAY -goal-> HALT -> PLACEMENT -> KICKOFF -> PLAY
    PLAY -ball stuck-> HALT -> PLACEMENT (drop ball at the nearest neutral spot) -> PLAY
    PLAY -half over-> HALF_TIME -> PLACEMENT -> KICKOFF -> PLAY -> ... -> FULL_TIME
    PLAY -simulator restarted-> HALT -> PLACEMENT (drop ball) -> PLAY
    KICKOFF -simulator restarted-> HALT -> PLACEMENT -> KICKOFF (the same side) -> PLAY

- The match clock runs only in PLAY (time_left counts the playing time left in the half).
- A goal: the whole ball past the goal line (|x| > L/2 + r) and its centre between the posts,
  held for goal_debounce_s. It is counted once: after a goal the detector is disarmed until the
  ball has been seen back on the field, so a ball resting in the goal (or a failed placement)
  never counts twice.
- Kickoff: the side that conceded (kickoff_first for the first half, the other side for the
  second) kicks; PLAY starts when the ball has moved kickoff_move_m from where it was placed, or
  after kickoff_timeout_s.
- Drop ball: ball speed below stuck_speed_mps for stuck_timeout_s; the ball goes to the nearest
  neutral spot and robots within drop_clearance_m of it are moved out to that distance.
- Simulator restart: a restarted simulator numbers its ground truth from 0 again and puts the
  world back to its start (FrameNumbering tells that from a late or hostile frame). In PLAY or
  KICKOFF the world jumped under a running game: HALT, then a drop ball (PLAY) or the same
  kickoff again (KICKOFF). In PLACEMENT the placement was made in the old simulator: it is
  requested again and the stage's time starts over. Other stages go on unchanged; the score and
  the half's clock are always kept (docs/referee_opponents.md, "Simulator restart").
"""
import math
from dataclasses import dataclass, replace
from functools import cached_property

from roboroos_common import field, kickoff
from roboroos_common.validation import field_errors
from roboroos_common.vocabulary import BallState, RobotPose, Side, Stage, Team
from roboroos_sim.placements import Placement

# Neutral spots for drop balls: the centre and the four quarter points of the field.
NEUTRAL_SPOTS_M = ((0.0, 0.0),
                   (field.FIELD_LENGTH_M / 4.0, field.FIELD_WIDTH_M / 4.0),
                   (field.FIELD_LENGTH_M / 4.0, -field.FIELD_WIDTH_M / 4.0),
                   (-field.FIELD_LENGTH_M / 4.0, field.FIELD_WIDTH_M / 4.0),
                   (-field.FIELD_LENGTH_M / 4.0, -field.FIELD_WIDTH_M / 4.0))


@dataclass(frozen=True)
class WorldState:
    """Ground truth at one instant: every robot and the ball; time_s is the state time.

    frame_number is the simulator's count of its ground-truth frames (0, 1, 2, ... from its
    start), or None when the source numbers nothing (then no restart can be seen).
    """

    time_s: float
    robots: tuple[RobotPose, ...]
    ball: BallState
    frame_number: int | None = None

    def robot(self, team: Team, robot_id: int) -> RobotPose | None:
        """The pose of one robot (the first listed), or None when it is not in the state."""
        return self._by_robot.get((team, robot_id))

    @cached_property
    def _by_robot(self) -> dict:
        """(team, id) -> pose, made at the first lookup: the opponents look robots up about 36
        times a control tick."""
        index = {}
        for pose in self.robots:
            index.setdefault((pose.team, pose.robot_id), pose)
        return index


@dataclass(frozen=True)
class RefereeConfig:
    """Rules and pauses of a match (seconds, metres, m/s)."""

    half_length_s: float = 60.0
    halves: int = 2
    kickoff_first: Side = Side.OURS
    goal_debounce_s: float = 0.05
    goal_pause_s: float = 1.0
    placement_s: float = 1.0
    half_time_s: float = 3.0
    kickoff_timeout_s: float = 10.0
    kickoff_move_m: float = 0.05
    stuck_timeout_s: float = 10.0
    stuck_speed_mps: float = 0.02
    drop_pause_s: float = 0.5
    drop_clearance_m: float = 0.20
    place_robots: bool = True
    restart_backstep_frames: int = 10
    restart_confirm_s: float = 0.2

    def validate(self) -> list[str]:
        """Errors in the values (empty when usable)."""
        errors = []
        positive = ('half_length_s', 'placement_s', 'kickoff_timeout_s', 'kickoff_move_m',
                    'stuck_timeout_s', 'stuck_speed_mps', 'restart_confirm_s')
        non_negative = ('goal_debounce_s', 'goal_pause_s', 'half_time_s', 'drop_pause_s',
                        'drop_clearance_m')
        errors += field_errors(self, positive=positive, non_negative=non_negative)
        if self.halves < 1:
            errors.append(f'halves {self.halves} must be >= 1')
        if self.restart_backstep_frames < 1:
            errors.append(f'restart_backstep_frames {self.restart_backstep_frames} must be >= 1')
        if self.kickoff_first not in (Side.OURS, Side.THEIRS):
            errors.append(f'kickoff_first {self.kickoff_first!r} must be OURS or THEIRS')
        return errors


@dataclass(frozen=True)
class RefereeState:
    """What the referee announces (mirrors roboroos_msgs/RefereeState)."""

    stage: Stage = Stage.PRE_GAME
    half: int = 1
    score_ours: int = 0
    score_theirs: int = 0
    time_left_s: float = 0.0
    kickoff_side: Side = Side.NONE
    last_event: str = ''

    def same_announcement(self, other: 'RefereeState') -> bool:
        """True when everything but the running clock is equal."""
        return replace(self, time_left_s=0.0) == replace(other, time_left_s=0.0)


@dataclass(frozen=True)
class RefereeOutput:
    """Result of one update: the state, a placement to apply now (or None), the events."""

    state: RefereeState
    placement: Placement | None = None
    events: tuple[str, ...] = ()


def kickoff_formation(kickoff_side: Side) -> tuple[RobotPose, ...]:
    """Both teams' poses for a kickoff by kickoff_side (roboroos_common.kickoff has the rule)."""
    return kickoff.kickoff_formation(kickoff_side.team)


def nearest_neutral_spot(x_m: float, y_m: float) -> tuple[float, float]:
    """The neutral spot nearest to (x, y)."""
    return min(NEUTRAL_SPOTS_M, key=lambda spot: math.hypot(spot[0] - x_m, spot[1] - y_m))


def drop_ball_placement(world: WorldState, clearance_m: float,
                        spot_xy_m: tuple[float, float] | None = None) -> Placement:
    """Ball to spot_xy_m (m; default: the neutral spot nearest the ball); robots closer than
    clearance_m (m) to it pushed out radially."""
    spot = spot_xy_m if spot_xy_m is not None else nearest_neutral_spot(world.ball.x_m,
                                                                          world.ball.y_m)
    moved = []
    for pose in world.robots:
        dx, dy = pose.x_m - spot[0], pose.y_m - spot[1]
        distance = math.hypot(dx, dy)
        if distance >= clearance_m:
            continue
        if distance < 1e-6:   # on the spot: step back toward its own goal
            dx, dy, distance = (-1.0 if pose.team == Team.OURS else 1.0), 0.0, 1.0
        moved.append(replace(pose, x_m=spot[0] + dx / distance * clearance_m,
                             y_m=spot[1] + dy / distance * clearance_m))
    return Placement(robots=tuple(moved), ball_xy_m=spot)


def goal_side(ball: BallState) -> Side:
    """Which side's goal the whole ball is in right now (OURS: we scored at +x), else NONE."""
    if not field.in_goal_mouth_y(ball.y_m):
        return Side.NONE
    past_line_m = field.HALF_LENGTH_M + field.BALL_RADIUS_M
    if ball.x_m > past_line_m:
        return Side.OURS
    if ball.x_m < -past_line_m:
        return Side.THEIRS
    return Side.NONE


class FrameNumbering:
    """Follows the simulator's frame numbering and tells a restart from a late or hostile frame.

    A frame within backstep_frames of the highest number seen continues the numbering followed.
    Any other frame starts (or continues) a candidate numbering, which replaces the followed one
    only once it has counted up for confirm_s with no frame of the followed numbering in between:
    the real simulator's next frame cancels a hostile one-off (a small number, a burst of small
    numbers, or a huge number that would make the real numbering look like a restart). A
    replacement below the followed numbering is a restart; one above (frames lost, or this
    node stalled) is adopted silently. Times in seconds, frame numbers as published.
    """

    def __init__(self, backstep_frames: int, confirm_s: float):
        self.backstep_frames = backstep_frames
        self.confirm_s = confirm_s
        self._last: int | None = None
        self._candidate_first = 0
        self._candidate_last = 0
        self._candidate_since_s: float | None = None

    def observe(self, frame_number: int, now_s: float) -> bool:
        """Take one frame's number seen at now_s (s); True once, when a restart is confirmed."""
        if self._last is None or abs(frame_number - self._last) <= self.backstep_frames:
            self._last = frame_number if self._last is None else max(self._last, frame_number)
            self._candidate_since_s = None
            return False
        if (self._candidate_since_s is None
                or abs(frame_number - self._candidate_last) > self.backstep_frames):
            self._candidate_first = self._candidate_last = frame_number
            self._candidate_since_s = now_s
            return False
        self._candidate_last = max(self._candidate_last, frame_number)
        if (now_s - self._candidate_since_s < self.confirm_s
                or self._candidate_last == self._candidate_first):
            return False
        restarted = self._candidate_first < self._last
        self._last = self._candidate_last
        self._candidate_since_s = None
        return restarted


@dataclass
class _Timers:
    stage_entered_s: float = 0.0
    clock_last_s: float | None = None
    goal_candidate: Side = Side.NONE
    goal_since_s: float = 0.0
    goal_armed: bool = True
    slow_since_s: float | None = None
    kickoff_ball_xy_m: tuple[float, float] = (0.0, 0.0)
    after_placement: Stage = Stage.KICKOFF
    halt_s: float = 0.0
    halt_reason: str = 'kickoff'   # 'kickoff' (a kickoff follows) or 'drop' (a drop ball)
    drop_spot_xy_m: tuple[float, float] = (0.0, 0.0)


class Referee:
    """The match state machine; feed it update(world) with a non-decreasing time."""

    def __init__(self, config: RefereeConfig):
        errors = config.validate()
        if errors:
            raise ValueError('invalid referee config: ' + '; '.join(errors))
        self.config = config
        self._state = RefereeState(time_left_s=config.half_length_s)
        self._timers = _Timers()
        self._numbering = FrameNumbering(config.restart_backstep_frames, config.restart_confirm_s)
        self._start_requested = False
        self._pending_placement: Placement | None = None
        self._pending_events: list[str] = []

    @property
    def state(self) -> RefereeState:
        return self._state

    def start(self) -> None:
        """Begin the match at the next update (PRE_GAME only; ignored later)."""
        self._start_requested = True

    def reconfigure(self, config: RefereeConfig) -> None:
        """Take new rules; the running half keeps its clock unless it is longer than the new half.

        Raises:
            ValueError: config.validate() reports errors.
        """
        errors = config.validate()
        if errors:
            raise ValueError('invalid referee config: ' + '; '.join(errors))
        self.config = config
        self._numbering.backstep_frames = config.restart_backstep_frames
        self._numbering.confirm_s = config.restart_confirm_s
        if self._state.time_left_s > config.half_length_s:
            self._state = replace(self._state, time_left_s=config.half_length_s)

    def update(self, world: WorldState) -> RefereeOutput:
        """Advance to world.time_s and judge the state; returns the state and any placement."""
        now = world.time_s
        self._tick_clock(now)
        if world.frame_number is not None and self._numbering.observe(world.frame_number, now):
            self._simulator_restarted(now, world)
        stage = self._state.stage
        elapsed = now - self._timers.stage_entered_s
        self._rearm_goal(world.ball)
        if stage == Stage.PRE_GAME:
            if self._start_requested:
                self._begin_kickoff(now, self.config.kickoff_first, 'match start')
        elif stage == Stage.HALT:
            if elapsed >= self._timers.halt_s:
                self._leave_halt(now, world)
        elif stage == Stage.PLACEMENT:
            if elapsed >= self.config.placement_s:
                next_stage = self._timers.after_placement
                if next_stage == Stage.KICKOFF:
                    self._timers.kickoff_ball_xy_m = (world.ball.x_m, world.ball.y_m)
                    self._enter(now, Stage.KICKOFF, kickoff_side=self._state.kickoff_side)
                else:
                    self._enter(now, Stage.PLAY, kickoff_side=Side.NONE)
        elif stage == Stage.KICKOFF:
            kx, ky = self._timers.kickoff_ball_xy_m
            moved = math.hypot(world.ball.x_m - kx, world.ball.y_m - ky)
            if moved >= self.config.kickoff_move_m:
                self._enter(now, Stage.PLAY, kickoff_side=Side.NONE, event='kickoff taken')
            elif elapsed >= self.config.kickoff_timeout_s:
                self._enter(now, Stage.PLAY, kickoff_side=Side.NONE, event='kickoff timeout')
        elif stage == Stage.PLAY:
            self._judge_play(now, world)
        elif stage == Stage.HALF_TIME:
            if elapsed >= self.config.half_time_s:
                self._state = replace(self._state, half=self._state.half + 1,
                                      time_left_s=self.config.half_length_s)
                self._begin_kickoff(now, self.config.kickoff_first.other,
                                    f'half {self._state.half} start')
        output = RefereeOutput(self._state, self._pending_placement, tuple(self._pending_events))
        self._pending_placement = None
        self._pending_events = []
        return output

    # --- stages -------------------------------------------------------------------------

    def _tick_clock(self, now: float) -> None:
        last = self._timers.clock_last_s
        self._timers.clock_last_s = now
        if last is None or self._state.stage != Stage.PLAY:
            return
        step = max(0.0, now - last)
        self._state = replace(self._state, time_left_s=max(0.0, self._state.time_left_s - step))

    def _enter(self, now: float, stage: Stage, kickoff_side: Side | None = None,
               event: str | None = None) -> None:
        changes = {'stage': stage}
        if kickoff_side is not None:
            changes['kickoff_side'] = kickoff_side
        if event is not None:
            changes['last_event'] = event
            self._pending_events.append(event)
        self._state = replace(self._state, **changes)
        self._timers.stage_entered_s = now
        self._timers.slow_since_s = None
        self._timers.goal_candidate = Side.NONE

    def _kickoff_placement(self, kicking: Side) -> Placement:
        robots = kickoff_formation(kicking) if self.config.place_robots else ()
        return Placement(robots=robots, ball_xy_m=(0.0, 0.0))

    def _drop_placement(self, world: WorldState, spot_xy_m: tuple[float, float]) -> Placement:
        placement = drop_ball_placement(world, self.config.drop_clearance_m, spot_xy_m)
        return placement if self.config.place_robots else replace(placement, robots=())

    def _begin_kickoff(self, now: float, kicking: Side, event: str) -> None:
        self._pending_placement = self._kickoff_placement(kicking)
        self._timers.after_placement = Stage.KICKOFF
        self._enter(now, Stage.PLACEMENT, kickoff_side=kicking, event=event)

    def _simulator_restarted(self, now: float, world: WorldState) -> None:
        event = 'simulator restarted'
        stage = self._state.stage
        if stage in (Stage.PLAY, Stage.KICKOFF):
            # PLAY: nobody is owed the ball, so a drop ball; KICKOFF: the kick was not taken yet,
            # so the same side kicks off again (the side is kept through HALT)
            self._timers.halt_s = self.config.drop_pause_s
            self._timers.halt_reason = 'drop' if stage == Stage.PLAY else 'kickoff'
            self._enter(now, Stage.HALT,
                        kickoff_side=Side.NONE if stage == Stage.PLAY else None, event=event)
            return
        self._pending_events.append(event)
        if stage == Stage.PLACEMENT:
            # the placement went to the old simulator: ask the new one, and give it the time
            if self._timers.after_placement == Stage.KICKOFF:
                self._pending_placement = self._kickoff_placement(self._state.kickoff_side)
            else:
                self._pending_placement = self._drop_placement(world,
                                                               self._timers.drop_spot_xy_m)
            self._timers.stage_entered_s = now

    def _leave_halt(self, now: float, world: WorldState) -> None:
        if self._timers.halt_reason == 'drop':
            spot = nearest_neutral_spot(world.ball.x_m, world.ball.y_m)
            placement = self._drop_placement(world, spot)
            self._pending_placement = placement
            self._timers.after_placement = Stage.PLAY
            self._timers.drop_spot_xy_m = spot
            self._enter(now, Stage.PLACEMENT, kickoff_side=Side.NONE,
                        event='drop ball at ({:.2f}, {:.2f}) m'.format(*placement.ball_xy_m))
        else:
            self._begin_kickoff(now, self._state.kickoff_side,
                                'kickoff ' + self._state.kickoff_side.label)

    def _judge_play(self, now: float, world: WorldState) -> None:
        scorer = self._detect_goal(now, world.ball)
        if scorer != Side.NONE:
            if scorer == Side.OURS:
                self._state = replace(self._state, score_ours=self._state.score_ours + 1)
            else:
                self._state = replace(self._state, score_theirs=self._state.score_theirs + 1)
            self._timers.goal_armed = False
            self._timers.halt_s, self._timers.halt_reason = self.config.goal_pause_s, 'kickoff'
            score = f'{self._state.score_ours}:{self._state.score_theirs}'
            self._enter(now, Stage.HALT, kickoff_side=scorer.other,
                        event=f'goal {scorer.label} ({score})')
            return
        if self._state.time_left_s <= 0.0:
            if self._state.half < self.config.halves:
                self._enter(now, Stage.HALF_TIME, kickoff_side=Side.NONE,
                            event=f'half {self._state.half} over')
            else:
                self._enter(now, Stage.FULL_TIME, kickoff_side=Side.NONE, event='full time')
            return
        if world.ball.speed_mps < self.config.stuck_speed_mps:
            if self._timers.slow_since_s is None:
                self._timers.slow_since_s = now
            elif now - self._timers.slow_since_s >= self.config.stuck_timeout_s:
                self._timers.halt_s, self._timers.halt_reason = self.config.drop_pause_s, 'drop'
                self._enter(now, Stage.HALT, kickoff_side=Side.NONE, event='ball stuck')
        else:
            self._timers.slow_since_s = None

    def _detect_goal(self, now: float, ball: BallState) -> Side:
        if not self._timers.goal_armed:
            return Side.NONE
        side = goal_side(ball)
        if side != self._timers.goal_candidate:
            self._timers.goal_candidate = side
            self._timers.goal_since_s = now
        if side != Side.NONE and now - self._timers.goal_since_s >= self.config.goal_debounce_s:
            return side
        return Side.NONE

    def _rearm_goal(self, ball: BallState) -> None:
        # The detector is re-armed only once the ball is back on the table.
        if not self._timers.goal_armed and field.in_field(ball.x_m, ball.y_m):
            self._timers.goal_armed = True
