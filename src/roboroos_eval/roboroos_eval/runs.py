"""One trial of each study on a running engine (engines.EvalEngine: the graph or the arena),
measured with metrics.py (docs/results.md).

A trial: HALT, place everything by hand, wait until vision sees the robot where it was put and
it stands still, record, command, wait for the outcome, HALT. Every wait and pause is on the
engine's clock (wall on the graph, simulated on the arena). Times are the ground truth's (the
sim's state stamps); a trial starts when the first packet with its command reaches the robot
(the packet's delivery stamp), so the RF delay counts against the robot.
"""
import math
from dataclasses import asdict, dataclass

from roboroos_common import field, stamps
from roboroos_common.vocabulary import CommandKind, RobotPose, Stage, Team
from roboroos_robot.kicking import KickCase

from . import metrics as em
from . import moving_reference
from .engines import EvalEngine
from .evaluator import EvalError, Recording
from .scenarios import (
    BALL_OUT_OF_THE_WAY,
    EVAL_ROBOT_ID,
    PARKED_THEIRS,
    KickTrial,
    NavigationTrial,
)

ME = (Team.OURS, EVAL_ROBOT_ID)   # the robot under test: its key in Recording.robots
SETTLE_S = 0.3
BALL_PARKED = (-1.3, -0.7)   # a corner no scenario puts a robot in, while robots are placed
# where the robot under test waits while the others move: in our defence area beside our
# goalkeeper, where no suite puts a robot and wanderers do not go
HOLDING_SPOT = (-1.25, 0.3, math.pi / 2.0)
ROLL_SEEN_S = 0.2   # a rolling ball is set off this long before the KICK (two frames + RF)


def _moved(graph: EvalEngine, pose: RobotPose) -> bool:
    """Whether the ground truth has the robot away from pose (or not at all)."""
    now = graph.truth_pose(pose.team, pose.robot_id)
    return now is None or math.hypot(now.x_m - pose.x_m, now.y_m - pose.y_m) > 0.01 \
        or abs(field.wrap_angle(now.heading_rad - pose.heading_rad)) > 0.02


def _place_and_see(graph: EvalEngine, pose: RobotPose, attempts: int = 3,
                   required: bool = True) -> None:
    """Place one robot and wait until vision sees it there; again if a wandering robot
    pushed it off its place meanwhile. Not required: one try, and on without it if vision
    does not name it again (see _prepare)."""
    for attempt in range(attempts if required else 1):
        graph.place([pose])
        try:
            graph.wait_seen_at(pose.team, pose.robot_id, pose.x_m, pose.y_m,
                               timeout_s=2.0 if required else 0.5)
            return
        except EvalError:
            if required and attempt == attempts - 1:
                raise


def _prepare(graph: EvalEngine, placement: list[RobotPose], ball: tuple) -> None:
    """Put everything in place without dropping a robot onto another.

    Vision keeps a robot's track across a placement only when one robot moves at a time (a
    robot moved by hand is lost, and taken up again only when it is the only one lost,
    roboroos_vision.tracker._acquire): each is moved alone and waited for at its new place
    before the next. Ours must be seen again; theirs are waited for briefly only (vision takes a
    lost one of theirs up again by the nearest detection, guess_lost_opponents; the study
    reports the share seen, NavigationResult.theirs_seen). Moved together, as before the
    tracker guessed for theirs, all four stayed lost for the rest of the run. The robot under
    test waits at HOLDING_SPOT (free in every suite) while the others move. Theirs wait on
    their bench (PARKED_THEIRS) while ours move, so that no wanderer stopped by PLACEMENT stands
    on a place of ours, then go to their places; the ball waits in a corner until the end.
    """
    graph.command(CommandKind.HALT)
    graph.announce(Stage.PLACEMENT)   # the opponents stop
    graph.sleep(SETTLE_S)               # HALT packets reach the robot
    graph.place([], BALL_PARKED)
    me = placement[0]
    if (me.team, me.robot_id) != ME:
        raise ValueError(f'placement must start with the robot under test {ME}, '
                         f'not {(me.team, me.robot_id)}')
    if _moved(graph, me):
        _place_and_see(graph, RobotPose(*ME, *HOLDING_SPOT))
    # a wanderer stopped by PLACEMENT may stand where one of ours goes: theirs wait on their
    # bench along the upper wall while ours move, then go to their places
    for pose in PARKED_THEIRS:
        if _moved(graph, pose):
            _place_and_see(graph, pose, required=False)
    for pose in placement[1:]:
        if pose.team == Team.OURS and _moved(graph, pose):
            _place_and_see(graph, pose)
    for pose in placement:
        if pose.team == Team.THEIRS and _moved(graph, pose):
            _place_and_see(graph, pose, required=False)
    if _moved(graph, me):
        _place_and_see(graph, me)
    graph.place([], ball)
    graph.wait_ball_seen_at(*ball[:2])   # the first command's packet must not show the old ball
    graph.wait_stopped()
    graph.announce(Stage.PLAY)


def _record_until(graph: EvalEngine, done, timeout_s: float, linger_s: float) -> Recording:
    """Wait for done() or timeout_s, record linger_s longer, HALT and hand back the recording
    (start_recording and the command come first)."""
    graph.wait_until(done, timeout_s)
    graph.sleep(linger_s)
    graph.command(CommandKind.HALT)
    return graph.evaluator.stop_recording()


# The packet carries a KICK target in 21.6 x 12.0 mm steps (rf_codec): match within a step.
_ARGUMENT_TOLERANCE = {CommandKind.GOTO: 1e-3, CommandKind.KICK: 0.025}


def _first_delivery_s(recording: Recording, command: int, x: float, y: float) -> float | None:
    tolerance = _ARGUMENT_TOLERANCE[command]
    for delivered_s, packet in recording.packets:
        for c in packet.commands:
            if c.robot_id == EVAL_ROBOT_ID and c.command == command \
                    and abs(c.x - x) < tolerance and abs(c.y - y) < tolerance:
                return delivered_s
    return None


def _window(trail: list[em.Sample], t0: float, t1: float) -> list[em.Sample]:
    return [s for s in trail if t0 <= s.t_s <= t1]


def _status_delta(recording: Recording, t0: float, t1: float, name: str) -> int:
    inside = [s for s in recording.statuses
              if t0 <= stamps.to_s(s.header.stamp) <= t1 + 0.1]
    if len(inside) < 2:
        return 0
    return int(getattr(inside[-1], name)) - int(getattr(inside[0], name))


@dataclass
class NavigationResult:
    name: str
    reached: bool
    time_s: float            # first packet of the GOTO -> centre inside the goal cell
    bound_s: float           # time-optimal lower bound (moving suite: the straight line)
    efficiency: float        # reference_s / time_s, 0 when not reached
    path_m: float
    shortest_m: float
    collisions: int          # contact episodes with another robot
    collisions_ours: int     # of them, ours driving into the other
    boundary_events: int
    aligns: int
    twitches: int
    # moving suite: the oracle that knows the others' trails (moving_reference); static: bound_s
    reference_s: float = math.nan
    efficiency_straight: float = 0.0   # bound_s / time_s: the moving suite's old figure
    # of their robots 1-4 in the packets the robot got while driving, the share reported valid
    # (vision's tracker reports a robot invalid while it is lost)
    theirs_seen: float = math.nan
    contacts_unseen: int = 0   # contacts with a robot the last packet before reported invalid

    def row(self) -> dict:
        return asdict(self)


def run_navigation(graph: EvalEngine, trial: NavigationTrial, timeout_s: float = 12.0
                   ) -> tuple[NavigationResult, Recording]:
    _prepare(graph, trial.placement(), BALL_OUT_OF_THE_WAY)
    graph.evaluator.start_recording()
    graph.command(CommandKind.GOTO, trial.goal.col, trial.goal.row)

    def arrived():
        pose = graph.truth_pose(*ME)
        return (pose is not None and field.in_field(pose.x_m, pose.y_m)
                and field.world_to_cell(pose.x_m, pose.y_m) == trial.goal)
    recording = _record_until(graph, arrived, timeout_s, linger_s=0.1)
    return measure_navigation(trial, recording), recording


def measure_navigation(trial: NavigationTrial, recording: Recording) -> NavigationResult:
    t0 = _first_delivery_s(recording, CommandKind.GOTO, trial.goal.col, trial.goal.row)
    me = recording.robots.get(ME, [])
    if t0 is None or not me:
        return NavigationResult(trial.name, False, math.nan, math.nan, 0.0, math.nan,
                                math.nan, 0, 0, 0, 0, 0)
    start = em.interpolate_pose(me, t0) or me[0]
    arrival = em.first_time_in_cell([s for s in me if s.t_s >= t0], trial.goal)
    t1 = arrival if arrival is not None else me[-1].t_s
    obstacles = [] if trial.moving else [
        (trail[0].x_m, trail[0].y_m) for key, trail in recording.robots.items() if key != ME]
    bound_s, shortest_m = em.time_bound_s(start, trial.goal, obstacles)
    reference_s = bound_s if not trial.moving else moving_reference.reference_time_s(
        start, trial.goal, [samples for key, samples in recording.robots.items() if key != ME])
    trail = _window(me, t0, t1)
    others = {f'{team.name.lower()} {robot_id}': _window(samples, t0, t1)
              for (team, robot_id), samples in recording.robots.items() if (team, robot_id) != ME}
    contacts = em.contact_episodes(trail, others)
    packets = [(t_s, packet) for t_s, packet in recording.packets if t0 <= t_s <= t1]
    theirs = [r.valid for _, packet in packets for r in packet.robots
              if r.team == Team.THEIRS and r.id != 0]
    unseen = sum(not _seen_before(packets, contact) for contact in contacts)
    reached = arrival is not None
    time_s = t1 - t0
    timed = reached and time_s > 0

    def efficiency(reference: float) -> float:
        return reference / time_s if timed and not math.isnan(reference) else 0.0
    return NavigationResult(
        trial.name, reached, time_s if reached else math.nan, bound_s, efficiency(reference_s),
        em.path_length_m(trail), shortest_m,
        len(contacts), sum(c.ours_drove_in for c in contacts), len(em.boundary_events(trail)),
        _status_delta(recording, t0, t1, 'aligns_started'),
        _status_delta(recording, t0, t1, 'aligns_same_target'), reference_s,
        efficiency(bound_s), sum(theirs) / len(theirs) if theirs else math.nan, unseen)


def _seen_before(packets: list, contact: em.Contact) -> bool:
    """Whether the last packet delivered before the contact reported the other robot valid
    (contact.other is 'ours 2', 'theirs 3'; True when there was no packet before)."""
    team_name, robot_id = contact.other.split()
    team = Team[team_name.upper()]
    before = [packet for t_s, packet in packets if t_s <= contact.t_s]
    if not before:
        return True
    return any(r.valid for r in before[-1].robots if r.team == team and r.id == int(robot_id))


@dataclass
class KickResult:
    name: str
    ball_motion: str
    start_kind: str
    first_case: int          # the kick case the robot reported first (paper section 3.2.2)
    kicked: bool
    time_s: float            # command -> kick
    error_deg: float         # signed kick-direction error, nan when no kick
    ball_speed_mps: float

    def row(self) -> dict:
        return asdict(self)


def run_kick(graph: EvalEngine, trial: KickTrial, timeout_s: float = 8.0
             ) -> tuple[KickResult, Recording]:
    _prepare(graph, trial.placement(), trial.ball[:2])
    if trial.ball[2] or trial.ball[3]:
        graph.place([], trial.ball)                # set it rolling only now, and let the
        graph.sleep(ROLL_SEEN_S)                   # robot's packets show it rolling
    graph.evaluator.start_recording()
    graph.command(CommandKind.KICK, *trial.target)
    start_ball = trial.ball[:2]

    def kicked():
        frame = graph.evaluator.latest_truth
        return frame is not None and math.hypot(frame.ball.x - start_ball[0],
                                                frame.ball.y - start_ball[1]) > 0.8
    recording = _record_until(graph, kicked, timeout_s, linger_s=0.3)
    return measure_kick(trial, recording), recording


def measure_kick(trial: KickTrial, recording: Recording) -> KickResult:
    t0 = _first_delivery_s(recording, CommandKind.KICK, *trial.target)
    me = recording.robots.get(ME, [])
    cases = [s.kick_case for s in recording.statuses if s.kick_case]
    first_case = cases[0] if cases else 0
    thumps = sorted(stamps.to_s(s.header.stamp) for s in recording.statuses
                    if s.kick_case == KickCase.KICK)
    kick = em.find_kick(me, recording.ball, thump_times_s=thumps) if me else None
    if kick is None or t0 is None:
        return KickResult(trial.name, trial.ball_motion, trial.start_kind, first_case, False,
                          math.nan, math.nan, math.nan)
    return KickResult(trial.name, trial.ball_motion, trial.start_kind, first_case, True,
                      kick.t_s - t0,
                      math.degrees(em.kick_error_rad(kick, trial.target)), kick.speed_mps)


@dataclass
class PoseErrors:
    """Compensated pose at its use against the ground truth then (section 3.3)."""

    position_m: list[float]
    heading_deg: list[float]
    frame_age_s: list[float]     # the age each pose was compensated for


def measure_pose_errors(trial: NavigationTrial, recording: Recording) -> PoseErrors:
    """Every status of the run (while navigating, from the first GOTO packet to the goal):
    its compensated_pose against the ground truth at its pose_stamp."""
    t0 = _first_delivery_s(recording, CommandKind.GOTO, trial.goal.col, trial.goal.row)
    me = recording.robots.get(ME, [])
    errors = PoseErrors([], [], [])
    if t0 is None or not me:
        return errors
    arrival = em.first_time_in_cell([s for s in me if s.t_s >= t0], trial.goal)
    t1 = arrival if arrival is not None else me[-1].t_s
    seen = set()
    for status in recording.statuses:
        used_s = stamps.to_s(status.pose_stamp)
        if not t0 < used_s <= t1 or used_s in seen:
            continue
        seen.add(used_s)                          # one status per packet use
        truth = em.interpolate_pose(me, used_s)
        if truth is None:
            continue
        pose = status.compensated_pose
        errors.position_m.append(math.hypot(pose.x - truth.x_m, pose.y - truth.y_m))
        errors.heading_deg.append(abs(math.degrees(field.wrap_angle(pose.theta
                                                                    - truth.heading_rad))))
        errors.frame_age_s.append(float(status.frame_age))
    return errors
