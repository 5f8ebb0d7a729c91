"""What the navigation, kicking and latency studies measure, from ground-truth trails (no ROS).

The studies (docs/results.md) measure, per run: time to goal, path length, collisions,
boundary-effect events and navigation efficiency (the time-optimal lower bound over the achieved
time); per kick: success and kick-direction error; per latency run: pose error at the moment of
use. The definitions:

- Lower bound: the shortest path for the robot's centre that keeps every obstacle centre at
  least OBSTACLE_CLEARANCE_M away (the closest two of our 150 x 120 mm robots can be: side by
  side), into the goal cell, driven from rest at 3.6 m/s^2 up to the 1 m/s playing speed, after
  turning on the spot to the path's first direction with the wheels at the same limits. Both
  approximations make it shorter (obstacles as inscribed polygons, no turn time at the path's
  corners and no need to stop), so the bound stays a bound.
- Collision: an episode of roboroos_common.contacts (rectangles within CONTACT_GAP_M), split
  by who drove into whom.
- Boundary-effect event (section 4.1: "abrupt changes of heading direction"): an abrupt heading
  change of the robot (a turning episode, |turn rate| > ABRUPT_TURN_RATE_RADPS, of at least
  ABRUPT_TURN_RAD) followed within ZIGZAG_WINDOW_S by one the other way: the zig-zag that
  wandering into a neighbouring cell and back produces.
- Kick direction: the ball's direction of travel over KICK_DIRECTION_WINDOW_S from the hit
  (its velocity changing by KICK_VELOCITY_CHANGE_MPS) after the robot's front, driving forward,
  first comes within KICK_TOUCH_GAP_M of it, against the direction from the ball (at that
  touch) to the target.
Units: metres, seconds, radians; field frame.
"""
import bisect
import heapq
import itertools
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field, robot_hardware
from roboroos_common.contacts import (  # noqa: F401 - the studies' words, defined there
    CONTACT_GAP_M,
    Contact,
    Sample,
    contact_episodes,
    footprint_gap_m,
    point_segment_distance,
)

OBSTACLE_CLEARANCE_M = 2.0 * (field.ROBOT_WIDTH_M / 2.0)
ABRUPT_TURN_RATE_RADPS = 2.0
ABRUPT_TURN_RAD = math.radians(20.0)
ZIGZAG_WINDOW_S = 0.6
KICK_DIRECTION_WINDOW_S = 0.12
KICK_MIN_ROBOT_SPEED_MPS = 0.4
KICK_TOUCH_GAP_M = 0.04         # front-to-ball gap counted as a touch (a 100 Hz step at 3 m/s)
KICK_VELOCITY_CHANGE_MPS = 0.3  # the hit: the ball's velocity changes by this much
KICK_HIT_WITHIN_S = 0.3         # after the touch, or it was no kick
# A touch counts as the kick only this soon after the robot reported kick case 1 (its thump;
# the Traverse from the kick point to the ball takes about 0.25 s): a robot circling the ball
# can brush it with a front corner on the way, and that is no kick (docs/results.md, "Arena").
KICK_CASE_LEAD_S = 0.6
POLYGON_SIDES = 24
WALL_MARGIN_M = field.ROBOT_WIDTH_M / 2.0


# --- the time-optimal lower bound ------------------------------------------------------------

def _segment_clear(a, b, discs: np.ndarray) -> bool:
    """Whether the segment a-b keeps out of every disc (rows x, y, radius)."""
    return bool(np.all(point_segment_distance(discs[:, 0], discs[:, 1], *a, *b)
                       >= discs[:, 2] - 1e-9))


def _nearest_in_box(point, box) -> tuple[float, float]:
    x0, y0, x1, y1 = box
    return (min(max(point[0], x0), x1), min(max(point[1], y0), y1))


def shortest_path(start: tuple[float, float], goal_box: tuple[float, float, float, float],
                  obstacles: list[tuple[float, float]],
                  clearance_m: float = OBSTACLE_CLEARANCE_M) -> tuple[float, list]:
    """Length and waypoints of the shortest path from start into goal_box (x0, y0, x1, y1)
    keeping clearance_m from each obstacle centre (visibility graph over inscribed polygons,
    so never longer than the true shortest path). Raises ValueError when there is none."""
    inner = clearance_m * math.cos(math.pi / POLYGON_SIDES)
    discs = np.array([(x, y, inner) for x, y in obstacles], dtype=float).reshape(-1, 3)
    half_x = field.HALF_LENGTH_M - WALL_MARGIN_M
    half_y = field.HALF_WIDTH_M - WALL_MARGIN_M
    nodes = [tuple(start)]
    for x, y in obstacles:
        for k in range(POLYGON_SIDES):
            angle = 2.0 * math.pi * k / POLYGON_SIDES
            vx, vy = x + clearance_m * math.cos(angle), y + clearance_m * math.sin(angle)
            if abs(vx) <= half_x and abs(vy) <= half_y and all(
                    math.hypot(vx - ox, vy - oy) >= inner - 1e-9 for ox, oy in obstacles):
                nodes.append((vx, vy))
    best = {0: 0.0}
    previous: dict[int, int] = {}
    done = set()
    queue = [(0.0, 0)]
    result = (math.inf, None)
    while queue:
        cost, index = heapq.heappop(queue)
        if index in done:
            continue
        done.add(index)
        if cost >= result[0]:
            break
        here = nodes[index]
        entry = _nearest_in_box(here, goal_box)
        if _segment_clear(here, entry, discs):
            total = cost + math.hypot(entry[0] - here[0], entry[1] - here[1])
            if total < result[0]:
                result = (total, (index, entry))
        for other in range(len(nodes)):
            if other in done:
                continue
            there = nodes[other]
            step = cost + math.hypot(there[0] - here[0], there[1] - here[1])
            if step < best.get(other, math.inf) and _segment_clear(here, there, discs):
                best[other] = step
                previous[other] = index
                heapq.heappush(queue, (step, other))
    if result[1] is None:
        raise ValueError(f'no path from {start} into {goal_box}')
    index, entry = result[1]
    waypoints = [entry]
    while index != 0:
        waypoints.append(nodes[index])
        index = previous[index]
    waypoints.append(nodes[0])
    return result[0], waypoints[::-1]


def drive_time_s(length_m, accel_mps2: float = robot_hardware.FIELD_MAX_ACCEL_MPS2,
                 speed_mps: float = robot_hardware.PLAYING_SPEED_MPS):
    """Fastest time over length_m from rest (no need to stop at the end): a float for a float,
    an array for an array (moving_reference's lattice), the same value either way."""
    ramp_m = speed_mps ** 2 / (2.0 * accel_mps2)
    length = np.asarray(length_m, dtype=float)
    time_s = np.where(length <= ramp_m, np.sqrt(2.0 * length / accel_mps2),
                      speed_mps / accel_mps2 + (length - ramp_m) / speed_mps)
    return _float_if_scalar(time_s)


def turn_time_s(angle_rad, accel_mps2: float = robot_hardware.FIELD_MAX_ACCEL_MPS2,
                speed_mps: float = robot_hardware.PLAYING_SPEED_MPS,
                track_m: float = robot_hardware.WHEEL_TRACK_M):
    """Fastest turn on the spot by angle_rad, rest to rest, wheels at +-accel and +-speed: a
    float for a float, an array for an array, the same value either way."""
    alpha = 2.0 * accel_mps2 / track_m
    omega = 2.0 * speed_mps / track_m
    angle = np.abs(np.asarray(angle_rad, dtype=float))
    time_s = np.where(angle <= omega ** 2 / alpha, 2.0 * np.sqrt(angle / alpha),
                      omega / alpha + angle / omega)
    return _float_if_scalar(time_s)


def _float_if_scalar(result: np.ndarray):
    """A 0-d result (from a number) as a float, others as the arrays they are."""
    return float(result) if result.ndim == 0 else result


def cell_box(cell: field.Cell) -> tuple[float, float, float, float]:
    x, y = field.cell_centre(cell)
    half_x, half_y = field.CELL_LENGTH_M / 2.0, field.CELL_WIDTH_M / 2.0
    return (x - half_x, y - half_y, x + half_x, y + half_y)


def time_bound_s(start: Sample, goal: field.Cell, obstacles: list[tuple[float, float]]
                 ) -> tuple[float, float]:
    """(lower-bound time, shortest path length) from start into the goal cell."""
    length_m, waypoints = shortest_path((start.x_m, start.y_m), cell_box(goal), obstacles)
    turn_rad = 0.0
    if length_m > 0.0:
        (x0, y0), (x1, y1) = waypoints[0], waypoints[1]
        turn_rad = field.wrap_angle(math.atan2(y1 - y0, x1 - x0) - start.heading_rad)
    return turn_time_s(turn_rad) + drive_time_s(length_m), length_m


# --- trails --------------------------------------------------------------------------------

def path_length_m(trail: list[Sample]) -> float:
    pairs = itertools.pairwise(trail)
    return float(sum(math.hypot(b.x_m - a.x_m, b.y_m - a.y_m) for a, b in pairs))


def abrupt_turns(trail: list[Sample], rate_radps: float = ABRUPT_TURN_RATE_RADPS,
                 min_turn_rad: float = ABRUPT_TURN_RAD) -> list[tuple[float, float]]:
    """(time, signed heading change) of each turning episode faster than rate_radps that turns
    by at least min_turn_rad; one sign per episode (a reversal starts a new one)."""
    turns = []
    current = None   # [start time, accumulated change, sign]
    for a, b in itertools.pairwise(trail):
        dt = b.t_s - a.t_s
        if dt <= 0.0:
            continue
        change = field.wrap_angle(b.heading_rad - a.heading_rad)
        fast = abs(change) / dt > rate_radps
        sign = math.copysign(1.0, change)
        if fast and current is not None and current[2] == sign:
            current[1] += change
            continue
        if current is not None and abs(current[1]) >= min_turn_rad:
            turns.append((current[0], current[1]))
        current = [a.t_s, change, sign] if fast else None
    if current is not None and abs(current[1]) >= min_turn_rad:
        turns.append((current[0], current[1]))
    return turns


def boundary_events(trail: list[Sample], window_s: float = ZIGZAG_WINDOW_S) -> list[float]:
    """Times of zig-zags: an abrupt turn answered within window_s by one the other way."""
    turns = abrupt_turns(trail)
    events = []
    index = 0
    while index + 1 < len(turns):
        (t0, d0), (t1, d1) = turns[index], turns[index + 1]
        if t1 - t0 <= window_s and d0 * d1 < 0.0:
            events.append(t0)
            index += 2
        else:
            index += 1
    return events


def first_time_in_cell(trail: list[Sample], goal: field.Cell) -> float | None:
    for sample in trail:
        if field.in_field(sample.x_m, sample.y_m) and \
                field.world_to_cell(sample.x_m, sample.y_m) == goal:
            return sample.t_s
    return None


# --- kicks ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class BallSample:
    t_s: float
    x_m: float
    y_m: float


@dataclass(frozen=True)
class Kick:
    """The first kick of a trail: when, where the ball was, its direction (rad) after."""

    t_s: float
    ball_xy_m: tuple[float, float]
    direction_rad: float
    speed_mps: float


def _ball_touches_front(robot: Sample, ball: BallSample,
                        gap_m: float = KICK_TOUCH_GAP_M) -> bool:
    c, s = math.cos(robot.heading_rad), math.sin(robot.heading_rad)
    dx, dy = ball.x_m - robot.x_m, ball.y_m - robot.y_m
    along, across = dx * c + dy * s, -dx * s + dy * c
    return (0.0 < along <= field.ROBOT_LENGTH_M / 2.0 + field.BALL_RADIUS_M + gap_m
            and abs(across) <= field.ROBOT_WIDTH_M / 2.0 + field.BALL_RADIUS_M)


def find_kick(robot: list[Sample], ball: list[BallSample],
              window_s: float = KICK_DIRECTION_WINDOW_S,
              thump_times_s: list[float] | None = None) -> Kick | None:
    """The first time the robot's front meets the ball while driving forward faster than
    KICK_MIN_ROBOT_SPEED_MPS, and the ball's direction over window_s after (robot and ball
    sampled at the same times). With thump_times_s (sorted times the robot reported kick case 1),
    only a touch within KICK_CASE_LEAD_S after one of them counts."""
    for i in range(1, len(robot)):
        a, b = robot[i - 1], robot[i]
        dt = b.t_s - a.t_s
        if dt <= 0.0:
            continue
        forward = ((b.x_m - a.x_m) * math.cos(b.heading_rad)
                   + (b.y_m - a.y_m) * math.sin(b.heading_rad)) / dt
        if forward < KICK_MIN_ROBOT_SPEED_MPS or not _ball_touches_front(b, ball[i]):
            continue
        if thump_times_s is not None and not _thumping(thump_times_s, b.t_s):
            continue
        contact = ball[i]
        start = _hit_index(ball, i)
        if start is None:
            return None
        first = ball[start]
        end = [s for s in ball[start:] if s.t_s - first.t_s <= window_s][-1]
        if end.t_s - first.t_s < 0.5 * window_s:
            return None
        dx, dy = end.x_m - first.x_m, end.y_m - first.y_m
        return Kick(contact.t_s, (contact.x_m, contact.y_m), math.atan2(dy, dx),
                    math.hypot(dx, dy) / (end.t_s - first.t_s))
    return None


def _thumping(thump_times_s: list[float], t_s: float) -> bool:
    """A kick-case-1 report within KICK_CASE_LEAD_S before t_s."""
    before = bisect.bisect_right(thump_times_s, t_s)
    return before > 0 and t_s - thump_times_s[before - 1] <= KICK_CASE_LEAD_S


def _velocity(a: BallSample, b: BallSample) -> tuple[float, float]:
    dt = max(b.t_s - a.t_s, 1e-6)
    return (b.x_m - a.x_m) / dt, (b.y_m - a.y_m) / dt


def _hit_index(ball: list[BallSample], touch: int) -> int | None:
    """The first sample after the ball's velocity changed by KICK_VELOCITY_CHANGE_MPS from
    its velocity before the touch (within KICK_HIT_WITHIN_S), one sample on (the impact)."""
    before = _velocity(ball[max(touch - 3, 0)], ball[touch]) if touch > 0 else (0.0, 0.0)
    for j in range(touch, len(ball) - 2):
        if ball[j].t_s - ball[touch].t_s > KICK_HIT_WITHIN_S:
            return None
        vx, vy = _velocity(ball[j], ball[j + 1])
        if math.hypot(vx - before[0], vy - before[1]) > KICK_VELOCITY_CHANGE_MPS:
            return j + 2
    return None


def kick_error_rad(kick: Kick, target_xy_m: tuple[float, float]) -> float:
    """Signed angle from the ball-to-target direction to the kick's direction."""
    aim = math.atan2(target_xy_m[1] - kick.ball_xy_m[1], target_xy_m[0] - kick.ball_xy_m[0])
    return field.wrap_angle(kick.direction_rad - aim)


def interpolate_pose(trail: list[Sample], t_s: float) -> Sample | None:
    """The pose at t_s by linear interpolation (heading unwrapped), None outside the trail."""
    if not trail or t_s < trail[0].t_s or t_s > trail[-1].t_s:
        return None
    times = [s.t_s for s in trail]
    j = int(np.searchsorted(times, t_s))
    if j == 0:
        return trail[0]
    a, b = trail[j - 1], trail[j]
    w = 0.0 if b.t_s == a.t_s else (t_s - a.t_s) / (b.t_s - a.t_s)
    heading = a.heading_rad + w * field.wrap_angle(b.heading_rad - a.heading_rad)
    return Sample(t_s, a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m),
                  field.wrap_angle(heading))
