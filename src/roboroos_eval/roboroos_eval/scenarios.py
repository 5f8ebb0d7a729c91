"""Seeded scenario suites of the evaluation studies (docs/results.md), plain Python.

Every suite is a pure function of its seed, so a failing run can be replayed. Our other robots
stand parked at PARKED_OURS (the goalkeeper in its defence area, three along the lower wall) and
their goalkeeper in its own area; the ball waits in a corner unless a study needs it. Poses are
roboroos_common.vocabulary.RobotPose in the field frame; a start is (x_m, y_m, heading_rad).
"""
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Team

EVAL_ROBOT_ID = 1   # the robot under test; the others stand where they are put
PARKED_OURS = (RobotPose(Team.OURS, 0, -1.25, 0.0, 0.0), RobotPose(Team.OURS, 2, -0.6, -0.66, 0.0),
               RobotPose(Team.OURS, 3, 0.0, -0.66, 0.0), RobotPose(Team.OURS, 4, 0.6, -0.66, 0.0))
THEIR_KEEPER = RobotPose(Team.THEIRS, 0, 1.25, 0.0, math.pi)
PARKED_THEIRS = tuple(RobotPose(Team.THEIRS, robot_id, -0.9 + 0.45 * robot_id, 0.66, 0.0)
                      for robot_id in range(1, field.TEAM_SIZE))   # along the upper wall
BALL_OUT_OF_THE_WAY = (-1.3, -0.7)   # a corner, in nobody's way
OBSTACLE_SPACING_M = 0.30     # between obstacle centres
ENDPOINT_CLEARANCE_M = 0.35   # obstacle centre to start or goal


@dataclass(frozen=True)
class NavigationTrial:
    """Robot EVAL_ROBOT_ID from start to the goal cell among obstacles."""

    name: str
    start: tuple[float, float, float]
    goal: field.Cell
    obstacles: tuple[RobotPose, ...]      # their robots 1-4 (moving ones start here)
    moving: bool

    def placement(self) -> list[RobotPose]:
        return [RobotPose(Team.OURS, EVAL_ROBOT_ID, *self.start), *PARKED_OURS, THEIR_KEEPER,
                *self.obstacles]


def _spread_points(rng, count: int, box, keep_away: list[tuple[float, float]]):
    points = []
    while len(points) < count:
        x, y = rng.uniform(box[0], box[2]), rng.uniform(box[1], box[3])
        if all(math.hypot(x - px, y - py) >= OBSTACLE_SPACING_M for px, py in points) and all(
                math.hypot(x - px, y - py) >= ENDPOINT_CLEARANCE_M for px, py in keep_away):
            points.append((float(x), float(y)))
    return points


def navigation_suite(seed: int, trials: int, moving: bool) -> list[NavigationTrial]:
    """Crossings from our half into theirs with four of their robots in between."""
    rng = np.random.default_rng([seed, 1 if moving else 0])
    suite = []
    for index in range(trials):
        start = (float(rng.uniform(-1.0, -0.85)), float(rng.uniform(-0.45, 0.45)),
                 float(rng.uniform(-math.pi, math.pi)))
        goal_xy = (float(rng.uniform(0.85, 1.0)), float(rng.uniform(-0.45, 0.45)))
        points = _spread_points(rng, 4, (-0.55, -0.5, 0.55, 0.5), [start[:2], goal_xy])
        obstacles = tuple(RobotPose(Team.THEIRS, robot_id, x, y,
                                    float(rng.uniform(-math.pi, math.pi)))
                          for robot_id, (x, y) in enumerate(points, start=1))
        kind = 'moving' if moving else 'static'
        suite.append(NavigationTrial(f'{kind}-{index:02d}', start,
                                     field.world_to_cell(*goal_xy), obstacles, moving))
    return suite


# A parked robot of theirs beside ours, and a goal behind ours: the turn it needs sweeps our
# corners past the other's side (issue 15: "parked robots are clipped when ours turns beside
# them"; the grid keeps robot_clearance_m, 0.15 m, centre to centre, two robots turning side by
# side need about 0.19 m). Their other robots stand along the upper wall (PARKED_THEIRS).
BESIDE_DISTANCE_M = (0.13, 0.16)     # centre to centre, across our heading
BESIDE_ALONG_M = 0.04                # and up to this far ahead of or behind our centre
BESIDE_GOAL_M = (0.6, 0.9)           # our centre to the goal cell's centre
BESIDE_GOAL_TURN_RAD = (math.radians(100.0), math.pi)   # the goal's bearing off our heading
BESIDE_KEEP_AWAY_M = 0.3             # goal from any other robot


def beside_suite(seed: int, trials: int) -> list[NavigationTrial]:
    """Turns in place beside a parked robot: ours within |x| <= 0.5 m and |y| <= 0.3 m, their
    robot 1 beside it (on either side, heading within 0.2 rad of ours), the goal behind ours."""
    rng = np.random.default_rng([seed, 2])
    suite = []
    keep_away = [(p.x_m, p.y_m) for p in (*PARKED_OURS, THEIR_KEEPER, *PARKED_THEIRS[1:])]
    while len(suite) < trials:
        x, y, heading = (float(rng.uniform(-0.5, 0.5)), float(rng.uniform(-0.3, 0.3)),
                         float(rng.uniform(-math.pi, math.pi)))
        side = 1.0 if rng.uniform() < 0.5 else -1.0
        across = float(rng.uniform(*BESIDE_DISTANCE_M))
        along = float(rng.uniform(-BESIDE_ALONG_M, BESIDE_ALONG_M))
        cos_h, sin_h = math.cos(heading), math.sin(heading)
        other = (x + along * cos_h - side * across * sin_h,
                 y + along * sin_h + side * across * cos_h)
        bearing = heading + (1.0 if rng.uniform() < 0.5 else -1.0) * float(
            rng.uniform(*BESIDE_GOAL_TURN_RAD))
        distance = float(rng.uniform(*BESIDE_GOAL_M))
        goal_xy = (x + distance * math.cos(bearing), y + distance * math.sin(bearing))
        if not (abs(goal_xy[0]) < 1.0 and abs(goal_xy[1]) < 0.45) or any(
                math.hypot(goal_xy[0] - px, goal_xy[1] - py) < BESIDE_KEEP_AWAY_M
                for px, py in [other, *keep_away]):
            continue
        parked = RobotPose(Team.THEIRS, 1, other[0], other[1],
                           field.wrap_angle(heading + float(rng.uniform(-0.2, 0.2))))
        suite.append(NavigationTrial(f'beside-{len(suite):02d}', (x, y, heading),
                                     field.world_to_cell(*goal_xy),
                                     (parked, *PARKED_THEIRS[1:]), False))
    return suite


# The jam traced on the graph (docs/results.md, "Moving robots", the graph test's run that did
# not reach): theirs parked across our front, ours pinned facing it (ground truth at 4 s), so
# that it cannot turn; the static strategy holds theirs there (pinned_static_poses).
PINNED_THEIRS = RobotPose(Team.THEIRS, 1, 0.105, 0.413, 2.86)
PINNED = NavigationTrial('pinned', (0.097, 0.27, 1.0), field.world_to_cell(0.9, 0.0),
                         (PINNED_THEIRS, *PARKED_THEIRS[1:]), True)


def pinned_static_poses() -> list[float]:
    """The static strategy's poses (x, y, heading per robot 0-4) that hold PINNED's robots."""
    poses = [THEIR_KEEPER, PINNED_THEIRS, *PARKED_THEIRS[1:]]
    return [value for pose in poses for value in (pose.x_m, pose.y_m, pose.heading_rad)]


KICK_CASES = ('stationary', 'toward', 'across')
# (ball motion, where the robot starts): far away (the routine starts in case 4, navigate), at
# the kick point aligned (case 1) or misaligned (case 2), on the line of a ball rolling at it
# (case 3, wait); section 3.2.2's four cases, so each is measured from its own start.
KICK_STARTS = (('stationary', 'far'), ('stationary', 'aligned'), ('stationary', 'misaligned'),
               ('toward', 'far'), ('toward', 'waiting'), ('across', 'far'))
KICK_STANDOFF_M = 0.17        # robot_node kick_standoff_m: the kick point behind the ball


@dataclass(frozen=True)
class KickTrial:
    """Robot EVAL_ROBOT_ID kicks the ball toward target; ball = (x, y, vx, vy)."""

    name: str
    ball_motion: str            # one of KICK_CASES
    start_kind: str             # far | aligned | misaligned | waiting
    start: tuple[float, float, float]
    ball: tuple[float, float, float, float]
    target: tuple[float, float]

    def placement(self) -> list[RobotPose]:
        return [RobotPose(Team.OURS, EVAL_ROBOT_ID, *self.start), *PARKED_OURS, THEIR_KEEPER,
                *PARKED_THEIRS]


def _kick_start(rng, kind: str, bx: float, by: float, aim: float, speed: float):
    """The robot's start pose for one start kind (see KICK_STARTS)."""
    if kind == 'far':
        bearing = aim + math.pi + float(rng.uniform(-1.6, 1.6))     # from the ball
        distance = float(rng.uniform(0.3, 0.7))
        rx = max(-1.0, min(1.0, bx + distance * math.cos(bearing)))
        ry = max(-0.45, min(0.45, by + distance * math.sin(bearing)))
        return rx, ry, float(rng.uniform(-math.pi, math.pi))
    behind = KICK_STANDOFF_M + float(rng.uniform(-0.01, 0.01))
    if kind == 'waiting':
        behind += speed * float(rng.uniform(0.8, 1.2))     # where the ball will be then
    across = float(rng.uniform(-0.01, 0.01))
    rx = bx - behind * math.cos(aim) - across * math.sin(aim)
    ry = by - behind * math.sin(aim) + across * math.cos(aim)
    if kind == 'misaligned':
        off = math.copysign(float(rng.uniform(math.radians(20.0), math.radians(50.0))),
                            float(rng.uniform(-1.0, 1.0)))
    else:
        off = float(rng.uniform(math.radians(-3.0), math.radians(3.0)))
    return rx, ry, field.wrap_angle(aim + off)


def kicking_suite(seed: int, trials_per_start: int) -> list[KickTrial]:
    """Kicks at their goal's centre, trials_per_start for each of KICK_STARTS.

    stationary: ball at rest. toward: the ball rolls at 0.3-0.6 m/s toward the robot's side of
    it (against the kick direction). across: it rolls at 0.3-0.6 m/s across the kick line.
    """
    rng = np.random.default_rng([seed, 2])
    target = (field.HALF_LENGTH_M, 0.0)
    suite = []
    for motion, kind in KICK_STARTS:
        for index in range(trials_per_start):
            bx, by = float(rng.uniform(-0.3, 0.4)), float(rng.uniform(-0.35, 0.35))
            aim = math.atan2(target[1] - by, target[0] - bx)
            speed = float(rng.uniform(0.3, 0.6)) if motion != 'stationary' else 0.0
            if motion == 'toward':
                direction = aim + math.pi
            else:
                direction = aim + math.copysign(math.pi / 2.0, float(rng.uniform(-1, 1)))
            ball = (bx, by, speed * math.cos(direction), speed * math.sin(direction))
            suite.append(KickTrial(f'{motion}-{kind}-{index:02d}', motion, kind,
                                   _kick_start(rng, kind, bx, by, aim, speed), ball, target))
    return suite


def latency_suite(seed: int, trials: int) -> list[NavigationTrial]:
    """Back-and-forth crossings of the field with one obstacle near the middle: long runs
    where every Align toward the cell already being driven to is a twitch (section 3.3)."""
    rng = np.random.default_rng([seed, 3])
    suite = []
    for index in range(trials):
        left = index % 2 == 0
        sx = -1.0 if left else 1.0
        start = (sx, float(rng.uniform(-0.4, 0.4)), 0.0 if left else math.pi)
        goal_xy = (-0.95 * sx, float(rng.uniform(-0.4, 0.4)))
        mid = (float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-0.3, 0.3)))
        obstacles = (RobotPose(Team.THEIRS, 1, *mid, 0.0),) + PARKED_THEIRS[1:]
        suite.append(NavigationTrial(f'latency-{index:02d}', start,
                                     field.world_to_cell(*goal_xy), obstacles, False))
    return suite
