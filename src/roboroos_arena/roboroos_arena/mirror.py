"""The second roboroos team's view of the field: the world turned by pi about the centre (no ROS).

Every core of the team is written for a team that attacks +x (REP 103, docs/architecture.md,
"Frames and units"). The second team, the world's Team.THEIRS, attacks -x; rather than teach
any core about it, the arena turns what that team perceives at the one boundary where the
world enters its MAPS and RF (its vision frames, the referee's state), so it plays toward +x
exactly as ours does:

    (x, y) -> (-x, -y),  heading -> heading + pi,  (vx, vy) -> (-vx, -vy)
    team   -> the other one (its own robots are 'ours' to it; its tracker already says so)
    id     -> ROBOT_ID_MAP[id]
    referee: score_ours <-> score_theirs, kickoff side OURS <-> THEIRS

The turn is a rotation, not a reflection, so the robot's own motion keeps its sense: a left
turn in the world is a left turn in the view, and the wheel encoders, the PWM and the odometry
(all body-frame) need nothing. The robots act only on the packet's poses and their own
odometry, so their commands need nothing either. Every map here is an involution: applied twice
it gives back what it was given.

ROBOT_ID_MAP: the kickoff formation (roboroos_common.kickoff) is mirrored across the half-way
line, not turned: their robot 2 stands at (+0.45, +0.40) where ours stands at (-0.45, +0.40),
which the turn takes to (-0.45, -0.40), the place of our robot 3. So the second team's robot k
is the world's robot ROBOT_ID_MAP[k], found from the formation itself (each of our formation
places turned onto theirs): after every kickoff placement the second team's robots stand,
in its view, where ours of the same ids stand, in the same roles. (Its tracker names its robots
by the world's ids, VisionCore(world_team=THEIRS); frame_result maps them.)
(The simulator's start line-up, before the first placement, is turned, not mirrored; everyone
is halted until that placement.)
"""
import copy
import dataclasses
import math

from roboroos_common import field, kickoff
from roboroos_common.vocabulary import RobotPose, Side, Team
from roboroos_sim.capture_grid import Scene
from roboroos_vision.tracker import BallEstimate, FrameResult, RobotEstimate, TrackEvent

FORMATION_TOLERANCE_M = 1e-9


def _formation_id_map() -> tuple[int, ...]:
    """k -> the id of theirs whose formation place, turned by pi, is our robot k's place.

    Raises:
        RuntimeError: the formation has no such pairing (a changed kickoff rule).
    """
    mapping = []
    for kicking in (None, Team.OURS, Team.THEIRS):
        poses = kickoff.kickoff_formation(kicking)
        turned_kicking = None if kicking is None else other_team(kicking)
        turned = kickoff.kickoff_formation(turned_kicking)
        ours = {p.robot_id: p for p in poses if p.team == Team.OURS}
        theirs = {p.robot_id: p for p in turned if p.team == Team.THEIRS}
        ids = []
        for robot_id in range(field.TEAM_SIZE):
            place = ours[robot_id]
            match = [j for j, p in theirs.items()
                     if math.hypot(p.x_m + place.x_m, p.y_m + place.y_m) < FORMATION_TOLERANCE_M]
            if len(match) != 1:
                raise RuntimeError(f'mirror: our formation place {robot_id} turned by pi is '
                                   f'not one place of theirs (kicking {kicking})')
            ids.append(match[0])
        mapping.append(tuple(ids))
    if len(set(mapping)) != 1 or sorted(mapping[0]) != list(range(field.TEAM_SIZE)):
        raise RuntimeError(f'mirror: the formations pair the robots differently: {mapping}')
    return mapping[0]


def other_team(team: Team) -> Team:
    return Team.THEIRS if team == Team.OURS else Team.OURS


ROBOT_ID_MAP = _formation_id_map()   # (0, 1, 3, 2, 4) for the formation of 2026-12


def robot_id(robot_id_: int) -> int:
    """A robot's id in the other frame (the same map both ways)."""
    return ROBOT_ID_MAP[robot_id_]


def heading(heading_rad: float) -> float:
    return field.wrap_angle(heading_rad + math.pi)


def pose(robot: RobotPose) -> RobotPose:
    """A robot's pose in the other frame: turned, the other team, its id mapped."""
    return RobotPose(other_team(Team(robot.team)), robot_id(robot.robot_id), -robot.x_m,
                     -robot.y_m, heading(robot.heading_rad))


def scene(capture: Scene) -> Scene:
    """A camera capture as the second team's vision model sees it."""
    ball = None if capture.ball_xy_m is None else (-capture.ball_xy_m[0], -capture.ball_xy_m[1])
    return Scene(capture.stamp_s, tuple(pose(robot) for robot in capture.robots), ball)


def frame_result(result: FrameResult) -> FrameResult:
    """The second team's tracker's frame in its own frame.

    Its tracker (VisionCore(world_team=THEIRS)) already reports its own robots as ours, but in
    the camera's (the world's) field frame and by the world's ids: the poses are turned and
    the ids mapped, the teams kept; the robots again ours 0..4, then theirs 0..4.
    """
    robots = sorted((RobotEstimate(Team(r.team), robot_id(r.robot_id), -r.x_m, -r.y_m,
                                   heading(r.heading_rad), r.confidence, r.valid)
                     for r in result.robots), key=lambda r: (int(r.team), r.robot_id))
    ball = result.ball
    events = tuple(TrackEvent(e.kind, e.team, tuple(robot_id(i) for i in e.ids), e.detail)
                   for e in result.events)
    return dataclasses.replace(
        result, robots=tuple(robots), events=events,
        ball=BallEstimate(-ball.x_m, -ball.y_m, -ball.vx_mps, -ball.vy_mps, ball.confidence,
                          ball.valid))


def referee_msg(msg):
    """A RefereeState message as the second team hears it: the scores and the kickoff side
    swapped (a copy; an unknown side value is passed on for the receivers to refuse)."""
    turned = copy.deepcopy(msg)
    turned.score_ours, turned.score_theirs = msg.score_theirs, msg.score_ours
    if msg.kickoff_side in (Side.OURS, Side.THEIRS):
        turned.kickoff_side = int(Side(msg.kickoff_side).other)
    return turned
