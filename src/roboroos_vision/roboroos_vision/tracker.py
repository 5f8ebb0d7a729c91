"""Frame-to-frame tracker of our five identical robots, the five opponents and the ball (paper 2.2).

Each frame (image + capture stamp):
1. the light is estimated from the table green (lighting.py) and the shared masks are built;
2. every live track of ours predicts its position with constant velocity over the measured frame
   interval; the prediction seeds stage 1 (regions.grow_region) and stage 2 finds the robots in the
   region (one, or several touching);
3. when any track is new or lost, a global search (connected components of the whole dark mask)
   adds the robots found anywhere;
4. detections are assigned to live tracks by the minimum total cost
   cost = |position - prediction| + heading_cost_m_per_rad * |heading - predicted heading|
   over all one-to-one assignments within each track's gate (missing is allowed at miss_cost_m),
   so identity is carried by motion: position, velocity and heading continuity. Unclaimed
   detections go to lost tracks (where that is no guess, and then to their robots still lost,
   nearest last known position first: _acquire) or, at start-up and after a
   placement, to new tracks: nearest their formation place (set_formation / place, e.g. the
   kickoff formation) or, without one, in order of x (id 0 nearest our goal);
5. identity-swap guard: when two of our tracks come within ambiguity_distance_m an encounter starts
   (SUSPECTED_SWAP); while it lasts both carry lower confidence and, if wheel odometry of both
   robots is supplied every frame, each robot is dead-reckoned from its pose at the start with its
   own forward speed and yaw rate. When the two are release_distance_m apart again the encounter
   ends: the ids are exchanged if the tracks fit the exchanged dead-reckoned poses clearly better
   (SWAP_RECOVERED, 're-assigned'), otherwise kept (SWAP_RECOVERED, 'confirmed'); the detail
   carries the evidence (metres). Without odometry the per-frame assignment is all there is.
6. opponents are tracked the same way (heading modulo pi, resolved by continuity), the ball by
   its colour in a window around its prediction (whole image when lost). Opponents that wear
   front/back markers too (another roboroos team: RegionConfig.opponents_have_markers) are found
   by steps 2-3 beside ours, seeded by their own tracks, and keep full headings.

Frame numbers: FrameResult.frame_number is the camera's frame index, not a count of processed
frames. The camera captures on a regular grid of period T = nominal_frame_interval_s, so
consecutive processed frames are k' = k + round((stamp' - stamp) / T) (at least k + 1): a frame
the buffer dropped, or one the camera lost, leaves a gap (camera_frame_index). The first is 1.

Field frame (REP 103), metres, radians, seconds. No ROS in here.
"""
import math
from dataclasses import dataclass, replace

import numpy as np

from roboroos_common import appearance
from roboroos_common import field as field_geometry
from roboroos_common.camera_model import CameraModel
from roboroos_common.field import wrap_angle
from roboroos_common.vocabulary import Team
from roboroos_vision import lighting
from roboroos_vision.regions import (
    DEFAULT_CAMERA,
    PreparedFrame,
    RegionConfig,
    RobotDetection,
    detect_ours_in_region,
    find_ball,
    find_opponents,
    find_regions,
    grow_region,
    prepare_frame,
)

NEW_TRACK = 'new_track'
LOST_TRACK = 'lost_track'
SUSPECTED_SWAP = 'suspected_swap'
SWAP_RECOVERED = 'swap_recovered'

_TRACKED, _COASTING, _LOST, _NEW = 'tracked', 'coasting', 'lost', 'new'
VELOCITY_BLEND = 0.6   # weight of the newest frame difference in a track's velocity estimate
_DUPLICATE_PX = 4.0   # two detections closer than this are one robot (robots are >= 14 px apart)


class BadImage(ValueError):
    """An image the tracker cannot use (wrong shape, wrong dtype, empty)."""


@dataclass(frozen=True)
class TrackerConfig:
    """Tracking parameters; region thresholds are in `regions`."""

    regions: RegionConfig = RegionConfig()
    adaptive_light: bool = True
    team_size: int = field_geometry.TEAM_SIZE
    track_opponents: bool = True
    search_radius_px: float = 20.0       # stage-1 window half-size around a prediction
    max_speed_mps: float = 2.5           # gate: how far a robot can get in one interval
    gate_margin_m: float = 0.04
    heading_cost_m_per_rad: float = 0.05
    miss_cost_m: float = 10.0            # above any gated cost: a gated detection beats a miss
    lost_after_frames: int = 5           # misses before a track is declared lost
    guess_lost_opponents: bool = True    # their lost robots take what is left, nearest first
    ambiguity_distance_m: float = 0.16   # two of ours closer: identity may be exchanged
    release_distance_m: float = 0.22     # ... farther again: encounter resolved
    swap_evidence_ratio: float = 0.5     # exchanged labelling's error below ratio * kept: swap
    min_swap_evidence_m: float = 0.05    # kept labelling's error must exceed this to swap
    min_evidence_frames: int = 3         # odometry frames an encounter needs to decide
    odometry_drift_mps: float = 0.1      # a lost robot's dead reckoning error grows this fast
    nominal_frame_interval_s: float = 0.04   # the camera's frame period (s): numbers frames
    max_frame_interval_s: float = 0.5
    ball_search_radius_px: float = 30.0
    max_ball_misses: int = 3

    def validate(self) -> list[str]:
        """Errors in the values (empty when usable)."""
        errors = list(self.regions.validate())
        if not 1 <= self.team_size <= 8:
            errors.append(f'team_size {self.team_size} must be in [1, 8]')
        if self.search_radius_px <= 0.0:
            errors.append('search_radius_px must be > 0')
        if self.release_distance_m <= self.ambiguity_distance_m:
            errors.append('release_distance_m must exceed ambiguity_distance_m')
        if self.lost_after_frames < 1:
            errors.append('lost_after_frames must be >= 1')
        if not self.odometry_drift_mps >= 0.0:
            errors.append('odometry_drift_mps must be >= 0')
        if not 0.0 < self.swap_evidence_ratio <= 1.0:
            errors.append('swap_evidence_ratio must be in (0, 1]')
        if self.nominal_frame_interval_s <= 0.0:
            errors.append('nominal_frame_interval_s must be > 0')
        return errors


@dataclass(frozen=True)
class RobotEstimate:
    team: Team
    robot_id: int
    x_m: float
    y_m: float
    heading_rad: float
    confidence: float    # 0 with valid=False
    valid: bool          # detected in this frame; otherwise the pose is the prediction


@dataclass(frozen=True)
class BallEstimate:
    x_m: float
    y_m: float
    vx_mps: float
    vy_mps: float
    confidence: float
    valid: bool


@dataclass(frozen=True)
class TrackEvent:
    kind: str            # NEW_TRACK, LOST_TRACK, SUSPECTED_SWAP, SWAP_RECOVERED
    team: Team
    ids: tuple
    detail: str


@dataclass(frozen=True)
class Odometry:
    """A robot's own measurement of its motion (wheel encoders), independent of vision."""

    forward_speed_mps: float
    yaw_rate_radps: float


@dataclass(frozen=True)
class FrameResult:
    frame_number: int
    stamp_s: float
    robots: tuple            # RobotEstimate: ours 0..n-1, then theirs 0..n-1
    ball: BallEstimate
    events: tuple            # TrackEvent
    light_level_ratio: float


@dataclass
class _Track:
    team: Team | None    # None for the ball
    robot_id: int
    state: str = _NEW
    x_m: float = 0.0
    y_m: float = 0.0
    vx_mps: float = 0.0
    vy_mps: float = 0.0
    heading_rad: float = 0.0
    yaw_rate_radps: float = 0.0
    misses: int = 0
    confidence: float = 0.0
    seen_s: float = 0.0          # capture stamp of the last detection
    reckoned: bool = False       # lost, and dead-reckoned from odometry every frame since

    def predicted(self, dt_s: float) -> tuple[float, float, float]:
        """Constant-velocity prediction, kept on the table (robots cannot leave it)."""
        if self.state in (_LOST, _NEW):
            return self.x_m, self.y_m, self.heading_rad
        half_l = field_geometry.HALF_LENGTH_M
        half_w = field_geometry.HALF_WIDTH_M
        return (min(half_l, max(-half_l, self.x_m + self.vx_mps * dt_s)),
                min(half_w, max(-half_w, self.y_m + self.vy_mps * dt_s)),
                wrap_angle(self.heading_rad + self.yaw_rate_radps * dt_s))


@dataclass
class _Encounter:
    """Two of our tracks closer than ambiguity_distance_m, and the evidence gathered since."""

    reckoned: dict                  # id -> [x_m, y_m, heading_rad] dead-reckoned from the start
    frames: int = 0
    evidence_frames: int = 0
    odometry_complete: bool = True


def _heading_error(a_rad: float, b_rad: float, modulo_pi: bool) -> float:
    error = abs(wrap_angle(a_rad - b_rad))
    return min(error, math.pi - error) if modulo_pi else error


def _best_assignment(costs: list[list[float]], miss_cost: float) -> list[int]:
    """Minimum-cost one-to-one assignment of rows to columns (or -1 = miss), exhaustive.

    Rows are few (<= 8) and each has few gated columns, so a depth-first search with pruning is
    exact and fast. Infinite cost means "outside the gate".
    """
    options = []
    for row in costs:
        gated = sorted((c, j) for j, c in enumerate(row) if math.isfinite(c) and c < miss_cost)
        options.append(gated)
    best = [math.inf, [-1] * len(costs)]
    choice = [-1] * len(costs)
    used: set[int] = set()

    def search(i: int, total: float) -> None:
        if total >= best[0]:
            return
        if i == len(costs):
            best[0], best[1] = total, list(choice)
            return
        for cost, j in options[i]:
            if j in used:
                continue
            used.add(j)
            choice[i] = j
            search(i + 1, total + cost)
            used.discard(j)
        choice[i] = -1
        search(i + 1, total + miss_cost)

    search(0, 0.0)
    return best[1]


def camera_frame_index(previous_index: int, previous_stamp_s: float, stamp_s: float,
                       period_s: float) -> int:
    """The camera frame index of a capture at stamp_s, from the previous processed one.

    Captures sit on a regular grid of period_s (s), so the index advances by the number of
    periods between the stamps, rounded (at least 1: the frame is a newer one).
    """
    periods = round((stamp_s - previous_stamp_s) / period_s) if math.isfinite(stamp_s) else 1
    return previous_index + max(1, int(periods))


class Tracker:
    """The whole vision pipeline: image + capture stamp in, poses of 10 robots and ball out."""

    def __init__(self, config: TrackerConfig = TrackerConfig(),
                 camera: CameraModel = DEFAULT_CAMERA):
        errors = config.validate()
        if errors:
            raise ValueError('invalid tracker configuration: ' + '; '.join(errors))
        self.config = config
        self.camera = camera
        self._ours = [_Track(Team.OURS, i) for i in range(config.team_size)]
        self._theirs = [_Track(Team.THEIRS, i) for i in range(config.team_size)]
        self._ball: _Track | None = None
        self._ball_misses = 0
        self._last_stamp_s: float | None = None
        self._stamp_s = 0.0
        self._frame_number = 0
        self._encounters: dict[tuple[int, int], _Encounter] = {}
        self._formation: dict[Team, dict[int, tuple]] = {}   # team -> {id: (x_m, y_m)}

    # ------------------------------------------------------------------ set-up
    def set_formation(self, poses: dict) -> None:
        """Where robots are expected when first seen: {(Team, id): (x_m, y_m)}.

        New tracks then take the detections nearest their formation places (minimum total
        distance) instead of being numbered in order of x.
        """
        formation: dict[Team, dict[int, tuple]] = {}
        for (team, robot_id), (x_m, y_m) in poses.items():
            formation.setdefault(Team(team), {})[int(robot_id)] = (float(x_m), float(y_m))
        self._formation = formation

    def place(self, poses: dict) -> None:
        """Robots were moved by hand into `poses` (as set_formation): all tracks start anew.

        Motion continuity says nothing across a placement; the formation is then the only
        knowledge of who is who, so every track becomes new and is re-acquired from it.
        """
        self.set_formation(poses)
        for track in self._ours + self._theirs:
            track.state, track.misses, track.confidence, track.reckoned = _NEW, 0, 0.0, False
            track.vx_mps = track.vy_mps = track.yaw_rate_radps = 0.0
        self._encounters.clear()

    def set_config(self, config: TrackerConfig) -> None:
        """Replace thresholds at run time (team_size must not change)."""
        errors = config.validate()
        if errors:
            raise ValueError('; '.join(errors))
        self.config = replace(config, team_size=self.config.team_size)

    # --------------------------------------------------------------- the frame
    def process(self, image: np.ndarray, stamp_s: float,
                odometry: dict | None = None) -> FrameResult:
        """Track one image captured at stamp_s (s); odometry {id: Odometry} is optional.

        Raises:
            BadImage: the image is not (height_px, width_px, 3) uint8.
        """
        self._check_image(image)
        config = self.config
        light = (lighting.estimate_light(image) if config.adaptive_light
                 else lighting.nominal_light(image.shape[1]))
        frame = prepare_frame(image, light, config.regions)
        dt_s = config.nominal_frame_interval_s
        if self._last_stamp_s is not None:
            interval = stamp_s - self._last_stamp_s
            if 0.0 < interval <= config.max_frame_interval_s:
                dt_s = interval
        if self._last_stamp_s is None:
            self._frame_number = 1
        else:
            self._frame_number = camera_frame_index(self._frame_number, self._last_stamp_s,
                                                    stamp_s, config.nominal_frame_interval_s)
        self._last_stamp_s = stamp_s
        self._stamp_s = stamp_s
        events: list[TrackEvent] = []

        marked_theirs = config.track_opponents and config.regions.opponents_have_markers
        detections = self._detect_marked(frame, dt_s, marked_theirs)
        self._reckon_lost(odometry, dt_s)
        self._update_team(self._ours, [d for d in detections if d.team == Team.OURS], dt_s,
                          events, modulo_pi=False)
        self._watch_encounters(events, odometry, dt_s)
        if marked_theirs:
            self._update_team(self._theirs, [d for d in detections if d.team == Team.THEIRS],
                              dt_s, events, modulo_pi=False)
        elif config.track_opponents:
            self._update_team(self._theirs, find_opponents(frame, config.regions, self.camera),
                              dt_s, events, modulo_pi=True)
        ball = self._update_ball(frame, dt_s)
        robots = tuple(self._estimate(t) for t in self._ours + self._theirs)
        return FrameResult(self._frame_number, stamp_s, robots, ball, tuple(events),
                           light.level_ratio)

    def _check_image(self, image) -> None:
        expected = (self.camera.height_px, self.camera.width_px, 3)
        if not isinstance(image, np.ndarray) or image.size == 0:
            raise BadImage('image is empty')
        if image.dtype != np.uint8:
            raise BadImage(f'image dtype {image.dtype}, expected uint8')
        if image.shape != expected:
            raise BadImage(f'image shape {image.shape}, expected {expected}')

    # ------------------------------------------------------------ our robots
    def _detect_marked(self, frame: PreparedFrame, dt_s: float,
                       marked_theirs: bool) -> list[RobotDetection]:
        """Robots with front/back markers: ours, and theirs when marked_theirs, each team's
        live tracks seeding stage 1 and a global search when one of them is new, lost or
        not found in its window."""
        config = self.config
        found: dict[tuple, RobotDetection] = {}
        expected = 2.0 * appearance.MARKER_OFFSET_M / self.camera.metres_per_pixel
        seen_regions: set[tuple] = set()

        def add_region(region) -> None:
            # the same region grown from two seeds (touching robots) is examined once
            key = (round(region.centroid_uv[0], 2), round(region.centroid_uv[1], 2),
                   region.area_px)
            if key in seen_regions:
                return
            seen_regions.add(key)
            for detection in detect_ours_in_region(frame, region, config.regions, self.camera):
                # the same robot seen from two windows: keep the better-spaced marker pair
                twin = next((key for key, other in found.items()
                             if math.hypot(other.u - detection.u, other.v - detection.v)
                             < _DUPLICATE_PX), None)
                if twin is None:
                    found[(detection.u, detection.v)] = detection
                elif abs(detection.separation_px - expected) < abs(
                        found[twin].separation_px - expected):
                    found[twin] = detection

        need_global = False
        for track in self._ours + (self._theirs if marked_theirs else []):
            if track.state in (_LOST, _NEW):
                need_global = True
                continue
            x_m, y_m, _ = track.predicted(dt_s)
            radius = config.search_radius_px + track.misses * (
                config.max_speed_mps * dt_s / self.camera.metres_per_pixel)
            region = grow_region(frame, self.camera.field_to_pixel(x_m, y_m),
                                 min(radius, 3.0 * config.search_radius_px), config.regions)
            if region is None:
                need_global = True
            else:
                add_region(region)
        if need_global:
            for region in find_regions(frame, config.regions):
                add_region(region)
        return list(found.values())

    def _gate_m(self, dt_s: float) -> float:
        """How far a seen robot can be from its prediction one frame on (m)."""
        return self.config.max_speed_mps * dt_s + self.config.gate_margin_m

    def _costs(self, tracks, detections, dt_s: float, modulo_pi: bool, lost=()):
        """Assignment costs of live tracks to detections (inf: not allowed).

        A track that missed frames has its gate widened by each; beyond the one-frame gate, a
        detection that a lost robot of the team can have reached (_reach_m) could be either
        robot, so the coasting track does not take it (no guess: issue 20's one swap of ours in
        steep_gradient was a coasting track taking a lost robot's detection this way).
        """
        config = self.config
        gate = self._gate_m(dt_s)
        reach = [(t, self._reach_m(t)) for t in lost]
        costs = []
        for track in tracks:
            x_m, y_m, heading = track.predicted(dt_s)
            row = []
            for detection in detections:
                distance = math.hypot(detection.x_m - x_m, detection.y_m - y_m)
                track_gate = gate * (1 + track.misses)
                if distance > track_gate or (distance > gate and any(
                        math.hypot(detection.x_m - t.x_m, detection.y_m - t.y_m) <= r
                        for t, r in reach)):
                    row.append(math.inf)
                    continue
                row.append(distance + config.heading_cost_m_per_rad * _heading_error(
                    detection.heading_rad, heading, modulo_pi))
            costs.append(row)
        return costs

    def _update_team(self, tracks: list, detections: list, dt_s: float,
                     events: list, modulo_pi: bool) -> None:
        config = self.config
        live = [t for t in tracks if t.state in (_TRACKED, _COASTING)]
        lost = [t for t in tracks if t.state == _LOST]
        costs = self._costs(live, detections, dt_s, modulo_pi, lost)
        assignment = _best_assignment(costs, config.miss_cost_m)
        claimed: set[int] = set()
        for track, j in zip(live, assignment, strict=True):
            if j >= 0:
                claimed.add(j)
                self._correct(track, detections[j], dt_s, modulo_pi)
            else:
                self._coast(track, dt_s, events)
        free = [d for j, d in enumerate(detections) if j not in claimed]
        self._acquire(tracks, free, events, modulo_pi, dt_s)

    def _correct(self, track: _Track, detection: RobotDetection, dt_s: float,
                 modulo_pi: bool) -> None:
        heading = detection.heading_rad
        if modulo_pi and abs(wrap_angle(heading - track.heading_rad)) > math.pi / 2.0:
            heading = wrap_angle(heading + math.pi)
        if track.state == _TRACKED:
            blend = VELOCITY_BLEND
            track.vx_mps = blend * (detection.x_m - track.x_m) / dt_s + (1 - blend) * track.vx_mps
            track.vy_mps = blend * (detection.y_m - track.y_m) / dt_s + (1 - blend) * track.vy_mps
            track.yaw_rate_radps = (blend * wrap_angle(heading - track.heading_rad) / dt_s
                                    + (1 - blend) * track.yaw_rate_radps)
        else:
            track.vx_mps = track.vy_mps = track.yaw_rate_radps = 0.0
        track.x_m, track.y_m, track.heading_rad = detection.x_m, detection.y_m, heading
        track.state, track.misses, track.confidence = _TRACKED, 0, detection.confidence
        track.seen_s = self._stamp_s

    def _coast(self, track: _Track, dt_s: float, events: list) -> None:
        track.x_m, track.y_m, track.heading_rad = track.predicted(dt_s)
        track.misses += 1
        track.state = _COASTING
        if track.misses >= self.config.lost_after_frames:
            track.state = _LOST
            track.reckoned = track.team == Team.OURS    # until a frame without its odometry
            track.vx_mps = track.vy_mps = track.yaw_rate_radps = 0.0
            events.append(TrackEvent(LOST_TRACK, track.team, (track.robot_id,),
                                     f'not seen for {track.misses} frames, last at '
                                     f'({track.x_m:.3f} m, {track.y_m:.3f} m)'))
            for pair in [p for p in self._encounters if track.robot_id in p]:
                if track.team == Team.OURS:
                    del self._encounters[pair]

    def _reckon_lost(self, odometry: dict | None, dt_s: float) -> None:
        """Move each lost robot of ours by its own wheel odometry while it is unseen."""
        for track in self._ours:
            if track.state != _LOST or not track.reckoned:
                continue
            motion = (odometry or {}).get(track.robot_id)
            if motion is None:
                track.reckoned = False    # a gap: from now on it may be anywhere it can reach
                continue
            mid_heading = track.heading_rad + 0.5 * motion.yaw_rate_radps * dt_s
            track.x_m += motion.forward_speed_mps * math.cos(mid_heading) * dt_s
            track.y_m += motion.forward_speed_mps * math.sin(mid_heading) * dt_s
            track.heading_rad = wrap_angle(track.heading_rad + motion.yaw_rate_radps * dt_s)

    def _reach_m(self, track: _Track) -> float:
        """How far a lost robot can be from its track's pose now (m): its speed limit, or its
        odometry's drift when dead-reckoned, over the time since it was last seen."""
        config = self.config
        speed = config.odometry_drift_mps if track.reckoned else config.max_speed_mps
        return config.gate_margin_m + speed * max(0.0, self._stamp_s - track.seen_s)

    def _acquire(self, tracks: list, free: list, events: list, modulo_pi: bool,
                 dt_s: float) -> None:
        """Give unclaimed detections to lost tracks, only where that cannot be a guess, and to
        new tracks (by formation, or in order of x).

        A lost track takes a detection when it is the only unclaimed one the robot can have
        reached, no other lost robot can have reached it and no coasting one (unseen in this
        frame) can be there within its widened gate, or when it is the team's only lost robot,
        that the only unclaimed detection, and every other robot of the team was seen in this
        frame (nobody else can it be: a robot moved by hand, which neither its reach nor its
        odometry foresees). Otherwise the robots stay lost (reported missing, valid=False)
        rather than be named by a guess: two robots lost at once and seen again near each other
        cannot be told apart without odometry. Their robots still lost then take what is left
        by a guess (_guess_opponents), unless guess_lost_opponents is off.
        """
        lost = [t for t in tracks if t.state == _LOST]
        reach = {id(t): self._reach_m(t) for t in lost}
        # coasting tracks stand at their prediction (_coast): their gate, widened by each
        # miss, is where they can be
        unseen = [t for t in tracks if t.state == _COASTING and t.misses > 0]
        reach.update({id(t): self._gate_m(dt_s) * (1 + t.misses) for t in unseen})

        def reachable(t, d) -> bool:
            return math.hypot(d.x_m - t.x_m, d.y_m - t.y_m) <= reach[id(t)]

        while lost and free:
            pair = None
            for track in lost:
                candidates = [d for d in free if reachable(track, d)]
                if len(candidates) == 1 and not any(reachable(other, candidates[0])
                                                    for other in lost + unseen
                                                    if other is not track):
                    pair = (track, candidates[0])
                    break
            alone = pair is None and len(lost) == 1 and len(free) == 1 \
                and all(t.state == _TRACKED for t in tracks if t is not lost[0])
            if alone:
                pair = (lost[0], free[0])
            if pair is None:
                break
            track, detection = pair
            lost.remove(track)
            free.remove(detection)
            distance = math.hypot(detection.x_m - track.x_m, detection.y_m - track.y_m)
            how = 'its dead-reckoned pose' if track.reckoned else 'its last position'
            if alone:
                how += ', the only robot lost and the only one unclaimed'
            self._take_up(track, detection, modulo_pi, events,
                          f're-acquired {distance:.3f} m from {how}, the only robot that can '
                          f'be there')
        if lost and free and lost[0].team == Team.THEIRS and self.config.guess_lost_opponents:
            self._guess_opponents(lost, free, events, modulo_pi)
        new = [t for t in tracks if t.state == _NEW]
        if not new or not free:
            return
        places = self._formation.get(new[0].team, {})
        if places and all(t.robot_id in places for t in new):
            # nearest formation place, by minimum total distance over all new tracks
            costs = [[math.hypot(d.x_m - places[t.robot_id][0], d.y_m - places[t.robot_id][1])
                      for d in free] for t in new]
            pairs = [(t, free[j]) for t, j in zip(new, _best_assignment(costs, 1e6),
                                                  strict=True) if j >= 0]
            how = 'at its formation place'
        else:
            pairs = list(zip(new, sorted(free, key=lambda d: (d.x_m, d.y_m)), strict=False))
            how = 'in order of x'
        for track, detection in pairs:
            self._take_up(track, detection, modulo_pi, events,
                          f'first seen {how} ({detection.x_m:.3f} m, {detection.y_m:.3f} m)')

    def _guess_opponents(self, lost: list, free: list, events: list, modulo_pi: bool) -> None:
        """Their robots still lost take the detections still unclaimed, by the least total
        distance from where each was last (guess_lost_opponents). Nobody reads their
        identities: the robots' grids and MAPS take them as obstacles, and an obstacle reported
        lost is one the robot drives into (two of theirs lost at once stayed lost for good,
        docs/results.md, issue 15). Ours keep _acquire's rule: their identities matter."""
        costs = [[math.hypot(d.x_m - t.x_m, d.y_m - t.y_m) for d in free] for t in lost]
        pairs = [(track, free[j]) for track, j in zip(
            lost, _best_assignment(costs, self.config.miss_cost_m), strict=True) if j >= 0]
        for track, detection in pairs:
            free.remove(detection)
            self._take_up(track, detection, modulo_pi, events,
                          f'one of theirs re-acquired at ({detection.x_m:.3f} m, '
                          f'{detection.y_m:.3f} m), the nearest unclaimed')

    def _take_up(self, track: _Track, detection: RobotDetection, modulo_pi: bool,
                 events: list, message: str) -> None:
        """A lost or new track takes detection (_acquire, _guess_opponents): seen again, not
        dead-reckoned, corrected over a nominal frame (its state is not _TRACKED, so no
        velocity is blended from the gap) and reported as NEW_TRACK with message."""
        track.state, track.reckoned = _COASTING, False
        self._correct(track, detection, self.config.nominal_frame_interval_s, modulo_pi)
        events.append(TrackEvent(NEW_TRACK, track.team, (track.robot_id,), message))

    # --------------------------------------------------------- swap guard
    def _watch_encounters(self, events: list, odometry: dict | None, dt_s: float) -> None:
        config = self.config
        live = [t for t in self._ours if t.state in (_TRACKED, _COASTING)]
        for a_index, a in enumerate(live):
            for b in live[a_index + 1:]:
                pair = (a.robot_id, b.robot_id)
                distance = math.hypot(a.x_m - b.x_m, a.y_m - b.y_m)
                encounter = self._encounters.get(pair)
                if encounter is None:
                    if distance < config.ambiguity_distance_m:
                        self._encounters[pair] = _Encounter(reckoned={
                            t.robot_id: [t.x_m, t.y_m, t.heading_rad] for t in (a, b)})
                        events.append(TrackEvent(
                            SUSPECTED_SWAP, Team.OURS, pair,
                            f'robots {pair[0]} and {pair[1]} {distance:.3f} m apart'))
                    continue
                encounter.frames += 1
                self._dead_reckon(encounter, odometry, dt_s)
                if distance > config.release_distance_m:
                    del self._encounters[pair]
                    events.append(self._resolve(a, b, encounter))
        for robot_id in {i for pair in self._encounters for i in pair}:
            self._ours[robot_id].confidence = min(self._ours[robot_id].confidence, 0.5)

    @staticmethod
    def _dead_reckon(encounter: _Encounter, odometry: dict | None, dt_s: float) -> None:
        """Advance each robot's pose from the encounter's start by its own wheel odometry."""
        if not encounter.odometry_complete:
            return
        if not odometry or any(i not in odometry for i in encounter.reckoned):
            encounter.odometry_complete = False     # a gap: the reckoning is no evidence
            return
        for robot_id, pose in encounter.reckoned.items():
            motion = odometry[robot_id]
            mid_heading = pose[2] + 0.5 * motion.yaw_rate_radps * dt_s
            pose[0] += motion.forward_speed_mps * math.cos(mid_heading) * dt_s
            pose[1] += motion.forward_speed_mps * math.sin(mid_heading) * dt_s
            pose[2] = wrap_angle(pose[2] + motion.yaw_rate_radps * dt_s)
        encounter.evidence_frames += 1

    def _pose_error(self, track: _Track, reckoned: list) -> float:
        """Squared distance (m^2) of a track from a dead-reckoned pose, heading included."""
        heading_m = self.config.heading_cost_m_per_rad * abs(
            wrap_angle(track.heading_rad - reckoned[2]))
        return (track.x_m - reckoned[0]) ** 2 + (track.y_m - reckoned[1]) ** 2 + heading_m ** 2

    def _resolve(self, a: _Track, b: _Track, encounter: _Encounter) -> TrackEvent:
        """End an encounter: keep the ids, or exchange them if odometry clearly says so."""
        config = self.config
        ids = (a.robot_id, b.robot_id)
        if encounter.odometry_complete and encounter.evidence_frames >= config.min_evidence_frames:
            ra, rb = encounter.reckoned[a.robot_id], encounter.reckoned[b.robot_id]
            keep = math.sqrt(self._pose_error(a, ra) + self._pose_error(b, rb))
            swap = math.sqrt(self._pose_error(a, rb) + self._pose_error(b, ra))
            evidence = (f'odometry over {encounter.evidence_frames} frames: tracks are '
                        f'{keep:.3f} m from the robots\' dead reckoning as labelled, '
                        f'{swap:.3f} m if exchanged')
            if keep > config.min_swap_evidence_m and swap < config.swap_evidence_ratio * keep:
                self._exchange(a, b)
                return TrackEvent(SWAP_RECOVERED, Team.OURS, ids, f're-assigned from {evidence}')
            return TrackEvent(SWAP_RECOVERED, Team.OURS, ids,
                              f'confirmed by {evidence} after {encounter.frames} frames')
        return TrackEvent(SWAP_RECOVERED, Team.OURS, ids,
                          f'confirmed by motion continuity after {encounter.frames} frames')

    @staticmethod
    def _exchange(a: _Track, b: _Track) -> None:
        for name in ('state', 'x_m', 'y_m', 'vx_mps', 'vy_mps', 'heading_rad',
                     'yaw_rate_radps', 'misses', 'confidence'):
            value_a, value_b = getattr(a, name), getattr(b, name)
            setattr(a, name, value_b)
            setattr(b, name, value_a)

    # ------------------------------------------------------------------ ball
    def _update_ball(self, frame: PreparedFrame, dt_s: float) -> BallEstimate:
        config = self.config
        ball = self._ball
        if ball is not None:
            px, py, _ = ball.predicted(dt_s)
            detection = find_ball(frame, config.regions, self.camera.field_to_pixel(px, py),
                                  config.ball_search_radius_px * (1 + self._ball_misses),
                                  self.camera)
        else:
            detection = find_ball(frame, config.regions, camera=self.camera)
        if detection is None:
            if ball is None:
                return BallEstimate(0.0, 0.0, 0.0, 0.0, 0.0, False)
            self._ball_misses += 1
            ball.x_m, ball.y_m, _ = ball.predicted(dt_s)
            estimate = BallEstimate(ball.x_m, ball.y_m, ball.vx_mps, ball.vy_mps, 0.0, False)
            if self._ball_misses > config.max_ball_misses:
                self._ball = None
            return estimate
        if ball is None:
            self._ball = ball = _Track(None, 0, _COASTING, detection.x_m, detection.y_m)
        else:
            blend = VELOCITY_BLEND
            ball.vx_mps = blend * (detection.x_m - ball.x_m) / dt_s + (1 - blend) * ball.vx_mps
            ball.vy_mps = blend * (detection.y_m - ball.y_m) / dt_s + (1 - blend) * ball.vy_mps
            ball.x_m, ball.y_m, ball.state = detection.x_m, detection.y_m, _TRACKED
        self._ball_misses = 0
        return BallEstimate(ball.x_m, ball.y_m, ball.vx_mps, ball.vy_mps, 1.0, True)

    # -------------------------------------------------------------- output
    @staticmethod
    def _estimate(track: _Track) -> RobotEstimate:
        valid = track.state == _TRACKED
        return RobotEstimate(track.team, track.robot_id, track.x_m, track.y_m,
                             track.heading_rad, float(track.confidence) if valid else 0.0, valid)
