"""The tracker's measured behaviour as a model: ground truth plus its noise and misses (no ROS).

The arena's `vision: model` mode skips rendering and region growing (about 8 ms of the 9 ms a
frame costs) and reports, for each capture, what the tracker measurably reports for that scene
(scripts/eval_vision.py, 10 000 frames per lighting profile, the table in docs/vision.md):
- each robot detected with the profile's detection ratio (a miss: valid=False, the last pose,
  confidence 0, as the tracker coasts a track), else at its true pose plus Gaussian noise of the
  profile's RMS error (per axis: RMS / sqrt 2; heading likewise);
- identities always right: the tracker made 0 identity swaps in every profile (its swap guard
  and the kickoff formation), so the model makes none;
- the ball at its true position plus our robots' position noise, its velocity from the same
  blended frame differences as the tracker's (tracker.VELOCITY_BLEND);
- the camera frame index from the capture stamps on the camera's grid of frame_interval_s
  (tracker.camera_frame_index).
Every draw comes from one generator seeded with the match seed, a fixed number per frame.
"""
import math
from dataclasses import dataclass

import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import Team
from roboroos_sim.capture_grid import Scene
from roboroos_vision.tracker import (
    VELOCITY_BLEND,
    BallEstimate,
    FrameResult,
    RobotEstimate,
    camera_frame_index,
)


@dataclass(frozen=True)
class TrackerNoise:
    """One lighting profile's measured tracker behaviour (docs/vision.md, eval_vision table)."""

    detect_ours_ratio: float
    detect_theirs_ratio: float
    position_rms_ours_m: float
    heading_rms_rad: float
    position_rms_theirs_m: float


PROFILE_NOISE = {
    'nominal': TrackerNoise(1.0, 1.0, 0.06e-3, math.radians(0.06), 0.08e-3),
    'low': TrackerNoise(1.0, 1.0, 0.11e-3, math.radians(0.10), 0.13e-3),
    'bright': TrackerNoise(1.0, 1.0, 0.09e-3, math.radians(0.08), 0.12e-3),
    'gradient': TrackerNoise(1.0, 1.0, 0.07e-3, math.radians(0.06), 0.08e-3),
    'flicker': TrackerNoise(1.0, 1.0, 0.07e-3, math.radians(0.06), 0.08e-3),
    'low_noisy': TrackerNoise(0.9996, 0.9986, 0.31e-3, math.radians(0.28), 0.34e-3),
}


class VisionModel:
    """observe(capture) -> the FrameResult the tracker would report, drawn from its noise."""

    def __init__(self, seed: int, lighting_profile: str = 'nominal',
                 frame_interval_s: float = 0.04):
        if lighting_profile not in PROFILE_NOISE:
            raise ValueError(f'vision model: no measured noise for lighting profile '
                             f'{lighting_profile!r} (known: {", ".join(PROFILE_NOISE)})')
        self.noise = PROFILE_NOISE[lighting_profile]
        self._frame_interval_s = frame_interval_s   # the camera's grid (vision's camera_rate_hz)
        self._rng = np.random.default_rng(seed)
        self._last: dict[tuple[Team, int], RobotEstimate] = {}
        self._ball: BallEstimate | None = None
        self._last_stamp_s: float | None = None
        self._frame_number = 0

    def observe(self, capture: Scene) -> FrameResult:
        noise = self.noise
        stamp_s = capture.stamp_s
        if self._last_stamp_s is None:
            self._frame_number, dt_s = 1, self._frame_interval_s
        else:
            self._frame_number = camera_frame_index(self._frame_number, self._last_stamp_s,
                                                    stamp_s, self._frame_interval_s)
            dt_s = max(1e-3, stamp_s - self._last_stamp_s)
        self._last_stamp_s = stamp_s
        poses = {(pose.team, pose.robot_id): pose for pose in capture.robots}
        draws = self._rng.random((2 * field.TEAM_SIZE + 1, 4))
        normals = self._rng.standard_normal((2 * field.TEAM_SIZE + 1, 3))
        robots = []
        for index, key in enumerate((team, robot_id) for team in Team
                                    for robot_id in range(field.TEAM_SIZE)):
            ours = key[0] == Team.OURS
            detect = noise.detect_ours_ratio if ours else noise.detect_theirs_ratio
            sigma_m = (noise.position_rms_ours_m if ours
                       else noise.position_rms_theirs_m) / math.sqrt(2.0)
            pose = poses.get(key)
            if pose is None or draws[index, 0] >= detect:
                last = self._last.get(key)
                robots.append(RobotEstimate(key[0], key[1], last.x_m if last else 0.0,
                                            last.y_m if last else 0.0,
                                            last.heading_rad if last else 0.0, 0.0, False))
                continue
            estimate = RobotEstimate(
                key[0], key[1], pose.x_m + sigma_m * normals[index, 0],
                pose.y_m + sigma_m * normals[index, 1],
                field.wrap_angle(pose.heading_rad
                                 + noise.heading_rms_rad / math.sqrt(2.0) * normals[index, 2]),
                1.0, True)
            self._last[key] = estimate
            robots.append(estimate)
        ball = self._observe_ball(capture.ball_xy_m, normals[-1], dt_s)
        return FrameResult(self._frame_number, stamp_s, tuple(robots), ball, (), 1.0)

    def _observe_ball(self, ball_xy_m, normal, dt_s: float) -> BallEstimate:
        last = self._ball
        if ball_xy_m is None:
            if last is None:
                return BallEstimate(0.0, 0.0, 0.0, 0.0, 0.0, False)
            return BallEstimate(last.x_m, last.y_m, last.vx_mps, last.vy_mps, 0.0, False)
        sigma_m = self.noise.position_rms_ours_m / math.sqrt(2.0)
        x_m, y_m = ball_xy_m[0] + sigma_m * normal[0], ball_xy_m[1] + sigma_m * normal[1]
        if last is None:
            vx, vy = 0.0, 0.0
        else:
            blend = VELOCITY_BLEND
            vx = blend * (x_m - last.x_m) / dt_s + (1 - blend) * last.vx_mps
            vy = blend * (y_m - last.y_m) / dt_s + (1 - blend) * last.vy_mps
        self._ball = BallEstimate(x_m, y_m, vx, vy, 1.0, True)
        return self._ball
