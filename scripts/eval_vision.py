#!/usr/bin/env python3
"""Accuracy, identity keeping and speed of the vision tracker on rendered scenes (docs/vision.md).

Runs the real camera renderer (roboroos_sim.camera_render) and the real tracker
(roboroos_vision.tracker) on seeded scenes of moving robots, under each lighting profile, and prints
one row per profile:

- detection: fraction of (frame, robot) pairs where a valid track lies within 30 mm of the truth
  (our five robots and the five opponents counted separately); robot-frames where the scene put
  two covers on top of each other are not scored ('not scored' column);
- position RMS (mm) and heading RMS (deg) of our robots (opponents' position RMS too);
- identity swaps: how many times the track on one of our robots carries another id than the one
  it was first given (frames to recover: the longest such stretch, '-' when none);
- per-frame processing time of Tracker.process (median, p99, ms), as wall-clock time and as the
  CPU time of the calling thread (time.thread_time: what one core spends, without the time the
  shared machine lets other processes run).

Scenes: our robots 0, 3, 4 and the five opponents random-walk (speed <= --max-speed m/s, smooth
accelerations, kept >= 0.2 m from every robot and inside the table); our robots 1 and 2 repeat
scripted encounters in random places and directions: a close pass (opposite lanes 0.125 m apart,
i.e. 5 mm between the covers), an escort (side by side in the same direction, then one pulls
ahead and both turn apart) and a head-on collision (they stop 5 mm apart, wait and back off). The
scripted motion is unicycle motion (forward speed and turn rate), as a differential drive makes
it. The ball random-walks faster.

Usage: .venv/bin/python scripts/eval_vision.py [--frames 1000] [--seed 1] [--profiles a,b]
       [--fixed-light] [--plain-centroids]   (the paper's settings, for comparison)
"""
import argparse
import math
import os
import sys
import time

import cv2
import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim.camera_render import LIGHTING_PROFILES, Lighting, render_frame
from roboroos_vision.regions import RegionConfig
from roboroos_vision.tracker import SUSPECTED_SWAP, SWAP_RECOVERED, Odometry, Tracker, TrackerConfig

FRAME_INTERVAL_S = 0.04
MIN_SEPARATION_M = 0.20
MAX_PUSH_M = 0.06
AVOID_RADIUS_M = 0.45
AVOID_ACCEL_MPS2 = 60.0
LANE_OFFSET_M = 0.0625      # half of the 0.125 m between lane centres
TOUCH_SEPARATION_M = field.ROBOT_LENGTH_M + 0.005
MATCH_RADIUS_M = 0.03
HALF_L = field.FIELD_LENGTH_M / 2.0 - 0.12
HALF_W = field.FIELD_WIDTH_M / 2.0 - 0.12
# a transit to an encounter's start that has not arrived by then is given up and a new encounter
# planned: a start 0.125 m from where the partner already waits (an escort's lanes) next to a
# wall can be out of reach for ever when the transit goes around the partner (seed 1 from frame
# ~1000: no encounter in the last 9000 of 10 000 frames before this limit)
MAX_TRANSIT_FRAMES = 250

# The renderer's profiles plus three of bad light (issue 20): 'combined' is level, gradient,
# flicker and noise all at once; 'steep_gradient' a gradient of 1.5 (the left edge at 25 % of
# the light, the right one at 175 %, where the markers saturate); 'dim_gradient' that gradient
# in dim light with the combined profile's flicker and noise: its dark edge (13 % of the light)
# is darker than anything in 'combined' and its bright edge still saturates.
EVAL_PROFILES: dict[str, Lighting] = {
    **LIGHTING_PROFILES,
    'steep_gradient': Lighting(gradient_ratio=1.5),
    'combined': Lighting(level_ratio=0.45, gradient_ratio=0.4, flicker_ratio=0.15,
                         noise_std=10.0),
    'dim_gradient': Lighting(level_ratio=0.6, gradient_ratio=1.5, flicker_ratio=0.15,
                             noise_std=10.0),
}


class Scene:
    """Ground-truth motion of 10 robots and the ball, 25 Hz."""

    def __init__(self, rng: np.random.Generator, max_speed_mps: float):
        self.rng = rng
        self.max_speed = max_speed_mps
        self.poses = {}   # (team, id) -> [x, y, heading]
        self.vel = {}
        xs = np.linspace(-1.0, 1.0, 5)
        for i in range(5):
            self.poses[(Team.OURS, i)] = [xs[i], -0.35, rng.uniform(-math.pi, math.pi)]
            self.poses[(Team.THEIRS, i)] = [xs[i] + 0.1, 0.35, rng.uniform(-math.pi, math.pi)]
        for key in self.poses:
            self.vel[key] = np.zeros(2)
        self.ball = np.array([0.0, 0.0])
        self.ball_vel = np.zeros(2)
        self.script = []
        self.scripted = {(Team.OURS, 1), (Team.OURS, 2)}
        self.transit_frames = 0

    # -- scripted encounters of our robots 1 and 2 --------------------------------------
    def _plan_episode(self) -> list:
        """Script one encounter of robots 1 and 2 as unicycle motion (forward speed, turn rate).

        Every step is what a differential-drive robot can do, so wheel odometry (forward speed
        and yaw rate) describes the motion exactly.
        """
        rng = self.rng
        kind = rng.choice(['pass', 'escort', 'collision'])
        centre = np.array([rng.uniform(-0.7, 0.7), rng.uniform(-0.25, 0.25)])
        phi = rng.uniform(-math.pi, math.pi)
        speed = rng.uniform(0.4, min(1.5, self.max_speed))
        n = max(2, int(0.8 / speed / FRAME_INTERVAL_S))
        if kind == 'pass':
            start_a, start_b = (-0.4, LANE_OFFSET_M, 0.0), (0.4, -LANE_OFFSET_M, math.pi)
            legs = [(n, speed, 0.0, speed, 0.0)]
        elif kind == 'escort':
            # side by side, then a pulls ahead until its rear clears b's front, then both
            # turn away (turning while side by side would swing the rear corners together)
            start_a, start_b = (-0.4, LANE_OFFSET_M, 0.0), (-0.4, -LANE_OFFSET_M, 0.0)
            half = max(2, n // 2)
            ahead = max(2, math.ceil(0.2 / (1.2 * speed * FRAME_INTERVAL_S)))
            legs = [(half, speed, 0.0, speed, 0.0),
                    (ahead, 1.6 * speed, 0.0, 0.4 * speed, 0.0),
                    (max(2, int(0.5 / FRAME_INTERVAL_S)), speed, 1.2, speed, -1.2)]
        else:
            start_a, start_b = (-0.4, 0.0, 0.0), (0.4, 0.0, math.pi)
            gap = (0.8 - TOUCH_SEPARATION_M) / 2.0
            steps = max(2, math.ceil(gap / (speed * FRAME_INTERVAL_S)))
            closing = gap / (steps * FRAME_INTERVAL_S)
            half = max(2, n // 2)
            legs = [(steps, closing, 0.0, closing, 0.0), (10, 0.0, 0.0, 0.0, 0.0),
                    (half, -speed, 0.0, -speed, 0.0)]
        rot = np.array([[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]])

        def placed(pose):
            xy = centre + rot @ np.array(pose[:2])
            return [float(xy[0]), float(xy[1]), math.remainder(pose[2] + phi, 2 * math.pi)]

        a, b = placed(start_a), placed(start_b)
        script = [('transit', a[:2], b[:2], a[2], b[2], None)]
        for count, va, wa, vb, wb in legs:
            for _ in range(count):
                for pose, v, w in ((a, va, wa), (b, vb, wb)):
                    mid = pose[2] + 0.5 * w * FRAME_INTERVAL_S
                    pose[0] += v * math.cos(mid) * FRAME_INTERVAL_S
                    pose[1] += v * math.sin(mid) * FRAME_INTERVAL_S
                    pose[2] = math.remainder(pose[2] + w * FRAME_INTERVAL_S, 2 * math.pi)
                script.append(('move', list(a[:2]), list(b[:2]), a[2], b[2],
                               ((va, wa), (vb, wb))))
        return script

    def _plan_inside(self) -> None:
        """An encounter that stays on the table (re-drawn until it does)."""
        for _ in range(50):
            script = self._plan_episode()
            if all(abs(step[p][0]) <= HALF_L and abs(step[p][1]) <= HALF_W
                   for step in script for p in (1, 2)):
                self.script = script
                return
        raise RuntimeError('no encounter fits on the table')

    def _move_scripted(self) -> None:
        if not self.script:
            self._plan_inside()
        kind, pa, pb, ha, hb, _ = self.script[0]
        a, b = self.poses[(Team.OURS, 1)], self.poses[(Team.OURS, 2)]
        if kind == 'transit':
            step = self.max_speed * 0.8 * FRAME_INTERVAL_S
            done = True
            for key, target, heading in (((Team.OURS, 1), pa, ha), ((Team.OURS, 2), pb, hb)):
                pose = self.poses[key]
                delta = np.subtract(target, pose[:2])
                dist = float(np.hypot(*delta))
                if dist > step:
                    direction = self._around_others(key, delta / dist)
                    pose[0] = float(np.clip(pose[0] + direction[0] * step, -HALF_L, HALF_L))
                    pose[1] = float(np.clip(pose[1] + direction[1] * step, -HALF_W, HALF_W))
                    done = False
                else:
                    pose[0], pose[1] = target
                turn = math.remainder(heading - pose[2], 2 * math.pi)
                limit = 6.0 * FRAME_INTERVAL_S
                if abs(turn) > limit:
                    done = False
                pose[2] = math.remainder(pose[2] + max(-limit, min(limit, turn)), 2 * math.pi)
            self.transit_frames += 1
            if done:
                self.script.pop(0)
                self.transit_frames = 0
            elif self.transit_frames > MAX_TRANSIT_FRAMES:
                self.script = []
                self.transit_frames = 0
        else:
            a[0], a[1], a[2] = pa[0], pa[1], ha
            b[0], b[1], b[2] = pb[0], pb[1], hb
            self.script.pop(0)

    def _around_others(self, key, direction: np.ndarray) -> np.ndarray:
        """A transit direction that does not close in on robots nearer than AVOID_RADIUS_M."""
        pose = self.poses[key]
        for other, o in self.poses.items():
            if other == key:
                continue
            away = np.array([pose[0] - o[0], pose[1] - o[1]])
            dist = float(np.hypot(*away))
            if not 1e-9 < dist < AVOID_RADIUS_M:
                continue
            away /= dist
            closing = -float(direction @ away)
            if closing > 0.0:
                # keep only the part of the motion that goes around the other robot
                direction = direction + closing * away
                norm = float(np.hypot(*direction))
                direction = (direction / norm if norm > 1e-6
                             else np.array([-away[1], away[0]]))
        return direction

    def _separate(self, key, others) -> None:
        pose = self.poses[key]
        for other in others:
            if other == key:
                continue
            o = self.poses[other]
            delta = np.array([pose[0] - o[0], pose[1] - o[1]])
            dist = float(np.hypot(*delta))
            if dist < MIN_SEPARATION_M:
                # pushed away smoothly (at most MAX_PUSH_M a frame): no jumps in the truth
                direction = delta / dist if dist > 1e-9 else np.array([1.0, 0.0])
                push = min(MIN_SEPARATION_M - dist, MAX_PUSH_M)
                pose[0] += direction[0] * push
                pose[1] += direction[1] * push
                self.vel[key] = self.vel[key] + direction * 0.3
        pose[0] = float(np.clip(pose[0], -HALF_L, HALF_L))
        pose[1] = float(np.clip(pose[1], -HALF_W, HALF_W))

    def _repulsion(self, key) -> np.ndarray:
        """Steering acceleration (m/s^2) away from robots nearer than AVOID_RADIUS_M."""
        pose = self.poses[key]
        accel = np.zeros(2)
        for other, o in self.poses.items():
            if other == key:
                continue
            delta = np.array([pose[0] - o[0], pose[1] - o[1]])
            dist = float(np.hypot(*delta))
            if 1e-9 < dist < AVOID_RADIUS_M:
                accel += delta / dist * AVOID_ACCEL_MPS2 * (AVOID_RADIUS_M - dist) / AVOID_RADIUS_M
        return accel

    def step(self) -> None:
        before = {key: list(pose) for key, pose in self.poses.items()}
        self._step_all()
        # what each robot's wheel encoders measure: forward speed and yaw rate over the step
        self.odometry = {}
        for key, pose in self.poses.items():
            turn = math.remainder(pose[2] - before[key][2], 2 * math.pi)
            mid = before[key][2] + 0.5 * turn
            forward = ((pose[0] - before[key][0]) * math.cos(mid)
                       + (pose[1] - before[key][1]) * math.sin(mid))
            self.odometry[key] = (forward / FRAME_INTERVAL_S, turn / FRAME_INTERVAL_S)

    def _step_all(self) -> None:
        self._move_scripted()
        rng = self.rng
        for key, pose in self.poses.items():
            if key in self.scripted:
                continue
            vel = self.vel[key] + (rng.normal(0.0, 3.0, 2)
                                   + self._repulsion(key)) * FRAME_INTERVAL_S
            speed = float(np.hypot(*vel))
            if speed > self.max_speed:
                vel *= self.max_speed / speed
            for axis, limit in ((0, HALF_L), (1, HALF_W)):
                if abs(pose[axis] + vel[axis] * FRAME_INTERVAL_S) > limit:
                    vel[axis] = -vel[axis]
            self.vel[key] = vel
            pose[0] += vel[0] * FRAME_INTERVAL_S
            pose[1] += vel[1] * FRAME_INTERVAL_S
            if speed > 0.05:
                target = math.atan2(vel[1], vel[0])
                turn = math.remainder(target - pose[2], 2 * math.pi)
                limit = 8.0 * FRAME_INTERVAL_S
                pose[2] = math.remainder(pose[2] + max(-limit, min(limit, turn)), 2 * math.pi)
            self._separate(key, list(self.poses))
        self.ball_vel = self.ball_vel + rng.normal(0.0, 6.0, 2) * FRAME_INTERVAL_S
        speed = float(np.hypot(*self.ball_vel))
        if speed > 2.0:
            self.ball_vel *= 2.0 / speed
        self.ball += self.ball_vel * FRAME_INTERVAL_S
        for pose in self.poses.values():
            delta = self.ball - pose[:2]
            dist = float(np.hypot(*delta))
            if dist < 0.12:
                self.ball = np.array(pose[:2]) + (delta / max(dist, 1e-9)) * 0.12
                self.ball_vel = -self.ball_vel
        for axis, limit in ((0, HALF_L + 0.08), (1, HALF_W + 0.08)):
            if abs(self.ball[axis]) > limit:
                self.ball[axis] = math.copysign(limit, self.ball[axis])
                self.ball_vel[axis] = -self.ball_vel[axis]

    def overlapping(self) -> set:
        """Robots whose cover overlaps another's (a physically impossible scene: not scored).

        Random walkers pinned between a wall and a scripted robot can be pushed into it; this
        happens in well under 1 % of frames.
        """
        hidden = set()
        items = list(self.poses.items())
        for index, (key, p) in enumerate(items):
            for other, q in items[index + 1:]:
                if math.hypot(p[0] - q[0], p[1] - q[1]) >= MIN_SEPARATION_M:
                    continue
                size = (1000.0 * field.ROBOT_LENGTH_M, 1000.0 * field.ROBOT_WIDTH_M)
                found, _ = cv2.rotatedRectangleIntersection(
                    ((1000.0 * p[0], 1000.0 * p[1]), size, math.degrees(p[2])),
                    ((1000.0 * q[0], 1000.0 * q[1]), size, math.degrees(q[2])))
                if found != cv2.INTERSECT_NONE:
                    hidden.update((key, other))
        return hidden

    def robots(self) -> list:
        return [RobotPose(team, i, p[0], p[1], p[2]) for (team, i), p in self.poses.items()]


class _IdentityScore:
    """Identity swaps of one team: a robot's track id against the one it was first given."""

    def __init__(self):
        self.first_id: dict = {}
        self.wrong_run: dict = {}     # robot -> frames in a row under a wrong id (so far)
        self.runs: list = []          # finished wrong-id stretches (frames)
        self.swaps = 0

    def observe(self, robot, track_id: int) -> None:
        expected = self.first_id.setdefault(robot, track_id)
        if track_id != expected:
            if robot not in self.wrong_run:
                self.wrong_run[robot] = 0
                self.swaps += 1
            self.wrong_run[robot] += 1
        elif robot in self.wrong_run:
            self.runs.append(self.wrong_run.pop(robot))

    def longest(self) -> int | None:
        """The longest wrong-id stretch (frames; one still open counts), None without any."""
        runs = self.runs + list(self.wrong_run.values())
        return max(runs) if runs else None


def evaluate(profile: str, frames: int, seed: int, max_speed_mps: float,
             config: TrackerConfig | None = None, use_odometry: bool = False,
             inject_swaps: bool = False) -> dict:
    rng = np.random.default_rng(seed)
    scene = Scene(rng, max_speed_mps)
    render_rng = np.random.default_rng(seed + 1000)
    tracker = Tracker(config or TrackerConfig())
    lighting = EVAL_PROFILES[profile]
    times, cpu_times, pos_err, head_err, opp_err = [], [], [], [], []
    detected = {Team.OURS: 0, Team.THEIRS: 0}
    total = {Team.OURS: 0, Team.THEIRS: 0}
    identity = {Team.OURS: _IdentityScore(), Team.THEIRS: _IdentityScore()}
    ball_detected = 0
    suspected = recovered = injected = reassigned = occluded = 0
    odometry_rng = np.random.default_rng(seed + 2000)
    pending_injections: list = []
    for k in range(frames):
        scene.step()
        image = render_frame(scene.robots(), tuple(scene.ball), lighting, render_rng)
        odometry = None
        if use_odometry:
            # encoder noise: 0.02 m/s and 0.05 rad/s per frame; keyed by the robots' real ids,
            # which are the tracker's ids (they are assigned in order of x, as the robots start)
            odometry = {}
            for (team, i), (v, w) in scene.odometry.items():
                if team == Team.OURS:
                    odometry[i] = Odometry(v + odometry_rng.normal(0.0, 0.02),
                                           w + odometry_rng.normal(0.0, 0.05))
        start, start_cpu = time.perf_counter(), time.thread_time()
        result = tracker.process(image, k * FRAME_INTERVAL_S, odometry)
        times.append(time.perf_counter() - start)
        cpu_times.append(time.thread_time() - start_cpu)
        for event in result.events:
            if event.kind == SUSPECTED_SWAP:
                suspected += 1
                pending_injections.append((k + 2, event.ids))
            elif event.kind == SWAP_RECOVERED:
                recovered += 1
                reassigned += 're-assigned' in event.detail
        if inject_swaps:
            # the fatal error of 1998, made to happen: exchange two tracks mid-encounter
            for _, ids in [p for p in pending_injections if p[0] == k]:
                if ids in tracker._encounters:
                    tracker._exchange(tracker._ours[ids[0]], tracker._ours[ids[1]])
                    injected += 1
        pending_injections = [p for p in pending_injections if p[0] > k]
        hidden = scene.overlapping()
        occluded += len(hidden)
        ball_detected += (result.ball.valid and math.hypot(
            result.ball.x_m - scene.ball[0], result.ball.y_m - scene.ball[1]) < MATCH_RADIUS_M)
        for (team, i), pose in scene.poses.items():
            if (team, i) in hidden:
                continue    # the scene put two covers on top of each other: not scored
            total[team] += 1
            best, best_d = None, MATCH_RADIUS_M
            for est in result.robots:
                if est.team != team or not est.valid:
                    continue
                d = math.hypot(est.x_m - pose[0], est.y_m - pose[1])
                if d < best_d:
                    best, best_d = est, d
            if best is None:
                continue
            detected[team] += 1
            identity[team].observe((team, i), best.robot_id)
            if team == Team.THEIRS:
                opp_err.append(best_d)
                continue
            pos_err.append(best_d)
            head_err.append(math.remainder(best.heading_rad - pose[2], 2 * math.pi))
    times_ms = np.array(times) * 1000.0
    cpu_ms = np.array(cpu_times) * 1000.0
    return {
        'profile': profile,
        'det_ours': detected[Team.OURS] / max(1, total[Team.OURS]),
        'det_theirs': detected[Team.THEIRS] / max(1, total[Team.THEIRS]),
        'pos_rms_mm': 1000.0 * math.sqrt(np.mean(np.square(pos_err))) if pos_err else math.nan,
        'head_rms_deg': math.degrees(math.sqrt(np.mean(np.square(head_err))))
        if head_err else math.nan,
        'opp_rms_mm': 1000.0 * math.sqrt(np.mean(np.square(opp_err))) if opp_err else math.nan,
        'det_ball': ball_detected / max(1, frames),
        'swaps': identity[Team.OURS].swaps,
        'recover': identity[Team.OURS].longest(),
        'swaps_theirs': identity[Team.THEIRS].swaps,
        'recover_theirs': identity[Team.THEIRS].longest(),
        'suspected': suspected,
        'recovered': recovered,
        'injected': injected,
        'occluded': occluded,
        'reassigned': reassigned,
        'median_ms': float(np.median(times_ms)),
        'p99_ms': float(np.percentile(times_ms, 99)),
        'cpu_median_ms': float(np.median(cpu_ms)),
        'cpu_p99_ms': float(np.percentile(cpu_ms, 99)),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--frames', type=int, default=1000, help='frames per profile')
    parser.add_argument('--seed', type=int, default=1)
    parser.add_argument('--max-speed', type=float, default=1.5, help='robot speed limit (m/s)')
    parser.add_argument('--profiles', default=','.join(EVAL_PROFILES),
                        help='comma-separated lighting profiles')
    parser.add_argument('--fixed-light', action='store_true',
                        help="the paper's fixed thresholds (adaptive light off)")
    parser.add_argument('--plain-centroids', action='store_true',
                        help='plain marker-pixel centroids (sub-pixel refinement off)')
    parser.add_argument('--odometry', action='store_true',
                        help="feed our robots' wheel odometry (truth motion + noise)")
    parser.add_argument('--inject-swaps', action='store_true',
                        help='exchange two tracks 2 frames into every encounter (tests recovery)')
    args = parser.parse_args()
    config = TrackerConfig(adaptive_light=not args.fixed_light,
                           regions=RegionConfig(subpixel=not args.plain_centroids))
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
    cv2.setNumThreads(1)    # one core, as the node runs it
    print(f'eval_vision: {args.frames} frames per profile, seed {args.seed}, '
          f'max speed {args.max_speed} m/s, adaptive light {config.adaptive_light}, '
          f'sub-pixel {config.regions.subpixel}, odometry {args.odometry}, '
          f'injected swaps {args.inject_swaps}', flush=True)
    header = ('| profile | detect ours | detect theirs | detect ball | pos RMS ours (mm) '
              '| heading RMS (deg) | pos RMS theirs (mm) | id swaps ours / theirs '
              '| longest wrong id ours / theirs (frames) '
              '| suspected / resolved / re-assigned / injected '
              '| wall median / p99 (ms) | CPU median / p99 (ms) | not scored |')
    print(header)
    print('|' + '---|' * (header.count('|') - 1))
    failed = False
    for profile in args.profiles.split(','):
        if profile not in EVAL_PROFILES:
            print(f'unknown profile {profile!r}; known: {", ".join(EVAL_PROFILES)}')
            return 2
        r = evaluate(profile, args.frames, args.seed, args.max_speed, config, args.odometry,
                     args.inject_swaps)
        longest = ' / '.join('-' if n is None else str(n)
                             for n in (r['recover'], r['recover_theirs']))
        print(f"| {profile} | {100 * r['det_ours']:.2f} % | {100 * r['det_theirs']:.2f} % "
              f"| {100 * r['det_ball']:.2f} % "
              f"| {r['pos_rms_mm']:.2f} | {r['head_rms_deg']:.2f} | {r['opp_rms_mm']:.2f} "
              f"| {r['swaps']} / {r['swaps_theirs']} | {longest} "
              f"| {r['suspected']} / {r['recovered']} / {r['reassigned']} / {r['injected']} "
              f"| {r['median_ms']:.2f} / {r['p99_ms']:.2f} "
              f"| {r['cpu_median_ms']:.2f} / {r['cpu_p99_ms']:.2f} | {r['occluded']} |",
              flush=True)
        failed |= r['swaps'] > 0 or r['det_ours'] < 0.995
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
