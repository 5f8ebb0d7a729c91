"""What a match did, from its recording: score and goals, shots and kick errors, contacts, the RF
link (packets, losses, frame ages) and the loop rates (field frame, metres, seconds).
"""
import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from roboroos_common import contacts, stamps, topics
from roboroos_common import field as geometry
from roboroos_common.vocabulary import CommandKind, Team
from roboroos_msgs.msg import RobotStatus

KICK_CASE_TRAVERSE = 1          # RobotStatus.kick_case of the paper's first case: the kick itself
HARD_CONTACT_MPS = 0.5          # a contact driven into faster than this is a hard one (issue 15)
TOUCH_MARGIN_M = 0.01           # ball surface within this of a robot's box: it touches the ball
LAST_TOUCH_WINDOW_S = 10.0      # a goal's last touch is looked for this far back
# RobotStatus.mode -> its name, for the hard contacts' listing (decoded messages have no constants)
MODE_NAMES = {getattr(RobotStatus, f'MODE_{name}'): name.lower()
              for name in ('HALTED', 'NAVIGATE', 'KICK', 'KICKOFF', 'GOALKEEPER', 'NO_LINK')}
KICK_DIRECTION_DELAY_S = 0.3    # ball direction is taken this long after a kick starts
# The kick as the kicker's hit (kick_hits; docs/tournaments.md, "Kick direction at the hit"):
KICK_HIT_LEAD_S = 0.6       # the kicker's front touching the ball this soon after it chose case 1
KICK_HIT_WINDOW_S = 0.12    # the ball's direction over this long from that touch (the kicking
                            # study's window, roboroos_eval/metrics.py KICK_DIRECTION_WINDOW_S)
KICK_HIT_MIN_MOVE_M = 0.005  # the ball moved less than this over the window: pinned, no direction


@dataclass
class MatchSummary:
    """One match in numbers (the table of summary.py, summary.json)."""

    score_ours: int = 0
    score_theirs: int = 0
    goals: list[str] = field(default_factory=list)
    final_stage: int = 0
    shots: int = 0
    kick_error_deg_median: float | None = None
    kick_error_deg_p95: float | None = None
    # the kick at the hit (kick_hits): field robots' kicks, from the kicker's first touch
    kicks_hit: int = 0                 # kicks with a direction: in the two numbers below
    kick_hit_error_deg_median: float | None = None
    kick_hit_error_deg_p95: float | None = None
    kicks_contested: int = 0           # of kicks_hit, another robot touched the ball in the window
    kicks_missed: int = 0              # kick case 1 chosen, the front never touched the ball
    kicks_pinned: int = 0              # touched, the ball moved < KICK_HIT_MIN_MOVE_M
    keeper_clears: int = 0             # the keeper's clears (its own rule, no target)
    # contact episodes (roboroos_common.contacts: footprints within 4 mm, as the studies count)
    robot_contacts: int = 0            # between any two robots
    collisions_with_opponents: int = 0  # between one of ours and one of theirs
    contacts_caused_by_ours: int = 0   # ours-theirs where ours closed faster, and ours-ours
    hard_contacts_caused_by_ours: int = 0   # of those, driven into at > HARD_CONTACT_MPS
    hard_contacts: list[str] = field(default_factory=list)   # each: when, who, doing what
    own_goals: int = 0                 # goals against us that one of ours touched last
    packets_transmitted: int = 0
    packets_received: dict[str, int] = field(default_factory=dict)
    packet_loss_ratio: dict[str, float] = field(default_factory=dict)
    frame_age_ms_median: float | None = None
    frame_age_ms_p95: float | None = None
    cognitive_rate_hz_median: dict[str, float] = field(default_factory=dict)
    schema_rate_hz_median: dict[str, float] = field(default_factory=dict)
    node_cpu_percent: dict[str, float] = field(default_factory=dict)
    total_cpu_percent: float = 0.0
    restarts: dict[str, int] = field(default_factory=dict)
    supervisor_events: list[str] = field(default_factory=list)
    recorded_messages: int = 0
    ball_path_m: float = 0.0
    camera_images: int = 0
    vision_frames: int = 0
    vision_processed_ratio: float | None = None
    sim_real_time_factor_median: float | None = None


def _percentile(values, q) -> float | None:
    return float(np.percentile(values, q)) if len(values) else None


def summarise(recording: dict, robot_count: int, camera_images: int = 0) -> MatchSummary:
    """Everything a recording (recording.read_recording) tells about the match; camera_images:
    the images the camera sent (the recording holds none), for the share vision processed."""
    summary = MatchSummary()
    summary.recorded_messages = sum(len(v) for v in recording.values())
    referee = [m for _, m in recording.get(topics.REFEREE_STATE, [])]
    if referee:
        last = referee[-1]
        summary.score_ours, summary.score_theirs = last.score_ours, last.score_theirs
        summary.final_stage = last.stage
        previous = (0, 0)
        for state in referee:
            if (state.score_ours, state.score_theirs) != previous:
                previous = (state.score_ours, state.score_theirs)
                summary.goals.append(f'half {state.half}, {state.time_left.sec} s left: '
                                     f'{state.last_event} ({previous[0]}:{previous[1]})')

    summary.vision_frames = len(recording.get(topics.VISION_FRAME, []))
    summary.camera_images = camera_images
    if camera_images:
        summary.vision_processed_ratio = summary.vision_frames / camera_images
    factors = [float(value.value) for _, array in recording.get(topics.DIAGNOSTICS, [])
               for status in array.status for value in status.values
               if value.key == 'real_time_factor']
    summary.sim_real_time_factor_median = _percentile(factors, 50)

    truth = [m for _, m in recording.get(topics.GROUND_TRUTH, [])]
    whole = _whole_frames(truth)
    _count_contacts(whole, summary, _statuses(recording, robot_count))
    summary.own_goals = _own_goals(recording.get(topics.REFEREE_STATE, []), whole)
    balls = np.array([(m.ball.x, m.ball.y) for m in truth]) if truth else np.zeros((0, 2))
    if len(balls) > 1:
        summary.ball_path_m = float(np.sum(np.linalg.norm(np.diff(balls, axis=0), axis=1)))

    sequences = set()
    ages_ms = []
    for robot_id in range(robot_count):
        namespace = topics.robot_namespace(robot_id)
        packets = [m for _, m in recording.get(f'{namespace}/{topics.RF_PACKET}', [])]
        summary.packets_received[namespace] = len(packets)
        sequences.update(p.sequence for p in packets)
        ages_ms.extend(stamps.to_ns(p.frame_age) * 1e-6 for p in packets)
        statuses = [m for _, m in recording.get(f'{namespace}/{topics.ROBOT_STATUS}', [])]
        if statuses:
            summary.cognitive_rate_hz_median[namespace] = float(
                np.median([s.cognitive_rate_hz for s in statuses]))
            summary.schema_rate_hz_median[namespace] = float(
                np.median([s.schema_rate_hz for s in statuses]))
    if sequences:
        summary.packets_transmitted = max(sequences) - min(sequences) + 1
        for namespace, count in summary.packets_received.items():
            summary.packet_loss_ratio[namespace] = 1.0 - count / summary.packets_transmitted
    summary.frame_age_ms_median = _percentile(ages_ms, 50)
    summary.frame_age_ms_p95 = _percentile(ages_ms, 95)

    kicks = _Kicks.of(recording, whole, robot_count)
    errors = _kick_errors_deg(kicks)
    summary.shots = len(errors)
    summary.kick_error_deg_median = _percentile(errors, 50)
    summary.kick_error_deg_p95 = _percentile(errors, 95)
    _kick_hits(kicks, summary)
    return summary


ROBOT_KEYS = frozenset((team, robot_id) for team in (Team.OURS, Team.THEIRS)
                       for robot_id in range(geometry.TEAM_SIZE))


def _whole_frames(truth: list) -> list:
    """The ground-truth frames that hold the same robots as the first well-formed one, each
    once and nothing else, every pose and the ball finite (a hostile message on the topic is
    recorded too and is left out): the contact trails are sampled frame by frame and must line
    up, and the kick measures take cosines of the headings."""
    robots = None
    kept = []
    for frame in truth:
        keys = [(r.team, r.id) for r in frame.robots]
        if len(set(keys)) != len(keys) or not set(keys) <= ROBOT_KEYS:
            continue
        if not all(math.isfinite(v) for r in frame.robots for v in (r.x, r.y, r.heading)) \
                or not (math.isfinite(frame.ball.x) and math.isfinite(frame.ball.y)):
            continue
        if robots is None:
            robots = set(keys)
        if set(keys) == robots:
            kept.append(frame)
    return kept


def _statuses(recording: dict, robot_count: int) -> dict[int, tuple[list, list]]:
    """Our robot id -> (header stamps in s, RobotStatus messages) in recording order."""
    table = {}
    for robot_id in range(robot_count):
        listed = [m for _, m in recording.get(
            f'{topics.robot_namespace(robot_id)}/{topics.ROBOT_STATUS}', [])]
        table[robot_id] = ([stamps.to_s(m.header.stamp) for m in listed], listed)
    return table


def _doing(statuses: dict, robot_id: int, t_s: float) -> str:
    """What one of ours reported doing at t_s (its newest status by then): mode and kick case."""
    times, listed = statuses.get(robot_id, ([], []))
    index = bisect.bisect_right(times, t_s) - 1
    if index < 0:
        return 'no status yet'
    status = listed[index]
    mode = MODE_NAMES.get(status.mode, f'mode {status.mode}')
    return f'{mode}, kick case {status.kick_case}' if status.kick_case else mode


def _count_contacts(whole: list, summary: MatchSummary, statuses: dict) -> None:
    """Every contact episode between two robots (contacts.contact_episodes over the whole
    ground-truth frames), into summary's contact counts, and each hard one ours drove into
    described (match time from the first frame, who drove in doing what, the closing speeds,
    where). Teams are made Team once per robot, not once per sample (an Enum call costs 9 us:
    0.6 s a match)."""
    raw: dict[tuple[int, int], list[contacts.Sample]] = {}
    for frame in whole:
        t_s = stamps.to_s(frame.header.stamp)
        for robot in frame.robots:
            raw.setdefault((robot.team, robot.id), []).append(
                contacts.Sample(t_s, robot.x, robot.y, robot.heading))
    trails = {(Team(team), robot_id): trail for (team, robot_id), trail in raw.items()}
    keys = sorted(trails)          # ours (0) before theirs (1): a pair's first is ours if any is
    hard = []                      # (t_s, description), in time order at the end
    for index, first in enumerate(keys):
        later = {f'{key[0].label} {key[1]}': key for key in keys[index + 1:]}
        for episode in contacts.contact_episodes(
                trails[first], {name: trails[key] for name, key in later.items()}):
            summary.robot_contacts += 1
            if first[0] != Team.OURS:
                continue
            opponent = later[episode.other][0] == Team.THEIRS
            summary.collisions_with_opponents += opponent
            if episode.ours_drove_in or not opponent:   # ours-ours: one of ours drove in
                summary.contacts_caused_by_ours += 1
                driver_mps = max(episode.ours_closing_mps, episode.theirs_closing_mps)
                if driver_mps > HARD_CONTACT_MPS:
                    summary.hard_contacts_caused_by_ours += 1
                    hard.append((episode.t_s, _hard_contact(
                        episode, first, later[episode.other], trails, statuses,
                        trails[first][0].t_s)))
    summary.hard_contacts = [text for _, text in sorted(hard)]


def _hard_contact(episode: contacts.Contact, first: tuple, other: tuple, trails: dict,
                  statuses: dict, start_s: float) -> str:
    """One hard contact for the summary: the one of ours that drove in first (of two of ours,
    the faster), what it was doing, both closing speeds and where it was."""
    driver, hit = first, other
    driver_mps, hit_mps = episode.ours_closing_mps, episode.theirs_closing_mps
    if not episode.ours_drove_in:                  # two of ours, the second the faster
        driver, hit, driver_mps, hit_mps = other, first, hit_mps, driver_mps
    trail = trails[driver]
    times = [sample.t_s for sample in trail]
    where = trail[max(bisect.bisect_right(times, episode.t_s) - 1, 0)]
    return (f'{episode.t_s - start_s:.1f} s: {driver[0].label} {driver[1]} '
            f'({_doing(statuses, driver[1], episode.t_s)}) into {hit[0].label} {hit[1]} at '
            f'{driver_mps:.2f} m/s (it {hit_mps:.2f} m/s), at ({where.x_m:+.2f}, '
            f'{where.y_m:+.2f}) m')


def touches_ball(robot, ball) -> bool:
    """The ball's surface within TOUCH_MARGIN_M of the robot's box (pose at its centre)."""
    c, s = math.cos(robot.heading), math.sin(robot.heading)
    dx, dy = ball.x - robot.x, ball.y - robot.y
    along, across = abs(dx * c + dy * s), abs(-dx * s + dy * c)
    reach = geometry.BALL_RADIUS_M + TOUCH_MARGIN_M
    out_along = max(along - geometry.ROBOT_LENGTH_M / 2.0, 0.0)
    out_across = max(across - geometry.ROBOT_WIDTH_M / 2.0, 0.0)
    return math.hypot(out_along, out_across) <= reach


def last_touch(truth: list, truth_times: np.ndarray, before_s: float):
    """(team, id) of the robot that touched the ball last before before_s (within
    LAST_TOUCH_WINDOW_S), or None; two touching in one frame: the nearer one."""
    end = int(np.searchsorted(truth_times, before_s, side='right'))
    start = int(np.searchsorted(truth_times, before_s - LAST_TOUCH_WINDOW_S))
    for frame in reversed(truth[start:end]):
        touching = [r for r in frame.robots if touches_ball(r, frame.ball)]
        if touching:
            nearest = min(touching, key=lambda r: math.hypot(r.x - frame.ball.x,
                                                             r.y - frame.ball.y))
            return Team(nearest.team), nearest.id
    return None


def _own_goals(referee: list, truth: list) -> int:
    """Goals against us (score_theirs going up) whose last touch, in the whole ground-truth
    frames truth, was one of ours."""
    if not truth:
        return 0
    truth_times = np.array([stamps.to_s(m.header.stamp) for m in truth])
    own = 0
    against = 0
    for _, state in referee:
        if state.score_theirs > against:
            toucher = last_touch(truth, truth_times, stamps.to_s(state.header.stamp))
            own += toucher is not None and toucher[0] == Team.OURS
        against = state.score_theirs
    return own


@dataclass(frozen=True)
class _Kicks:
    """What both kick measures read: every kick start (a robot's status entering kick case 1)
    with the ground truth and the command lists, and their times, worked out once."""

    starts: list            # (robot_id, RobotStatus), in each robot's order
    truth: list
    truth_times: np.ndarray
    commands: list
    command_times: np.ndarray

    @classmethod
    def of(cls, recording: dict, truth: list, robot_count: int) -> '_Kicks':
        starts = []
        if truth:
            for robot_id in range(robot_count):
                previous_case = 0
                for _, status in recording.get(
                        f'{topics.robot_namespace(robot_id)}/{topics.ROBOT_STATUS}', []):
                    if (status.kick_case == KICK_CASE_TRAVERSE
                            and previous_case != KICK_CASE_TRAVERSE):
                        starts.append((robot_id, status))
                    previous_case = status.kick_case
        commands = [m for _, m in recording.get(topics.MAPS_COMMANDS, [])]
        return cls(starts, truth, np.array([stamps.to_s(m.header.stamp) for m in truth]),
                   commands, np.array([stamps.to_s(m.header.stamp) for m in commands]))


def _kick_errors_deg(kicks: _Kicks) -> list[float]:
    """Per kick: angle between the ball's direction after the kick and the commanded target."""
    errors = []
    for robot_id, status in kicks.starts:
        error = _one_kick_error(stamps.to_s(status.header.stamp), robot_id, kicks.truth,
                                kicks.truth_times, kicks.commands, kicks.command_times)
        if error is not None:
            errors.append(error)
    return errors


def _one_kick_error(kick_s, robot_id, truth, truth_times, commands, command_times):
    if not len(command_times):
        return None
    command_list = commands[int(np.clip(np.searchsorted(command_times, kick_s), 0,
                                        len(commands) - 1))]
    target = next(((c.x, c.y) for c in command_list.commands
                   if c.robot_id == robot_id and c.command == CommandKind.KICK), None)
    start = int(np.searchsorted(truth_times, kick_s))
    end = int(np.searchsorted(truth_times, kick_s + KICK_DIRECTION_DELAY_S))
    if target is None or end >= len(truth) or start >= end:
        return None
    before, after = truth[start].ball, truth[end].ball
    moved = math.hypot(after.x - before.x, after.y - before.y)
    if moved < 0.05:
        return None   # the ball was not hit
    ball_direction = math.atan2(after.y - before.y, after.x - before.x)
    target_direction = math.atan2(target[1] - before.y, target[0] - before.x)
    return abs(math.degrees(geometry.wrap_angle(ball_direction - target_direction)))


def front_touches_ball(robot, ball) -> bool:
    """touches_ball on the robot's front: the ball's centre ahead of the robot's centre and
    within the front's width plus a ball radius across."""
    c, s = math.cos(robot.heading), math.sin(robot.heading)
    dx, dy = ball.x - robot.x, ball.y - robot.y
    return (dx * c + dy * s > 0.0
            and abs(-dx * s + dy * c) <= geometry.ROBOT_WIDTH_M / 2.0 + geometry.BALL_RADIUS_M
            and touches_ball(robot, ball))


def _kick_hits(kicks: _Kicks, summary: MatchSummary) -> None:
    """Every kick of a field robot measured at its hit, into summary's kick_hit_* and kick
    counts (docs/tournaments.md, "Kick direction at the hit"). A kick starts when the robot's
    status enters kick case 1 in mode KICK; its target is the KICK of the command list the
    robot acted on (captured at pose_stamp - frame_age), not a later one MAPS planned after
    the ball moved; the kick is the first ground-truth frame within KICK_HIT_LEAD_S in which
    the kicker's front touches the ball (none: missed); its direction is the ball's over
    KICK_HIT_WINDOW_S from there (the ball hardly moving: pinned). A kick during which another
    robot touches the ball keeps its direction error (contested, counted too). The keeper's
    clears (mode GOALKEEPER) follow its own rule, not the target, and are counted apart."""
    errors = []
    for robot_id, status in kicks.starts:
        if status.mode == RobotStatus.MODE_GOALKEEPER:
            summary.keeper_clears += 1
            continue
        if status.mode != RobotStatus.MODE_KICK:
            continue
        chosen_s = stamps.to_s(status.pose_stamp)
        target = _acted_on_target(kicks.commands, kicks.command_times, robot_id,
                                  chosen_s - status.frame_age)
        if target is not None:
            outcome = _kick_at_hit(kicks.truth, kicks.truth_times, robot_id, chosen_s, target)
            if outcome == 'missed':
                summary.kicks_missed += 1
            elif outcome == 'pinned':
                summary.kicks_pinned += 1
            elif outcome is not None:
                errors.append(outcome[0])
                summary.kicks_contested += outcome[1]
    summary.kicks_hit = len(errors)
    summary.kick_hit_error_deg_median = _percentile(errors, 50)
    summary.kick_hit_error_deg_p95 = _percentile(errors, 95)


def _acted_on_target(commands, command_times, robot_id, capture_s):
    """The KICK target (m) robot_id acted on: its command in the newest command list captured
    by capture_s (1 ms slack for the stamps' rounding) that has one for it (a list without
    one leaves the robot's previous command, roboroos_robot/cognition.py); None if that
    command is no KICK or there is none."""
    for index in range(int(np.searchsorted(command_times, capture_s + 1e-3)) - 1, -1, -1):
        command = next((c for c in commands[index].commands if c.robot_id == robot_id), None)
        if command is not None:
            return (command.x, command.y) if command.command == CommandKind.KICK else None
    return None


def _kick_at_hit(truth, truth_times, robot_id, chosen_s, target):
    """'missed', 'pinned', (error deg, contested) or None (the recording ends first)."""
    start = int(np.searchsorted(truth_times, chosen_s))
    end = int(np.searchsorted(truth_times, chosen_s + KICK_HIT_LEAD_S))
    hit = next((k for k in range(start, min(end, len(truth)))
                if any(r.team == Team.OURS and r.id == robot_id
                       and front_touches_ball(r, truth[k].ball) for r in truth[k].robots)),
               None)
    if hit is None:
        return 'missed' if end < len(truth) else None
    last = int(np.searchsorted(truth_times, truth_times[hit] + KICK_HIT_WINDOW_S + 1e-6)) - 1
    if last >= len(truth) - 1 and truth_times[-1] - truth_times[hit] < KICK_HIT_WINDOW_S:
        return None
    before, after = truth[hit].ball, truth[last].ball
    if math.hypot(after.x - before.x, after.y - before.y) < KICK_HIT_MIN_MOVE_M:
        return 'pinned'
    contested = any(touches_ball(r, frame.ball) for frame in truth[hit:last + 1]
                    for r in frame.robots if not (r.team == Team.OURS and r.id == robot_id))
    direction = math.atan2(after.y - before.y, after.x - before.x)
    aim = math.atan2(target[1] - before.y, target[0] - before.x)
    return abs(math.degrees(geometry.wrap_angle(direction - aim))), contested
