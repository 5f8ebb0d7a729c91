"""vision_node's parameters (no ROS): the tracker's settings under the node's names.

Plain Python, so the node, scripts/match.py and the arena build the same TrackerConfig the same way.
"""
import math
from dataclasses import dataclass

from roboroos_common import appearance
from roboroos_common.validation import param
from roboroos_vision.regions import RegionConfig, with_appearances
from roboroos_vision.tracker import TrackerConfig


@dataclass(frozen=True)
class VisionNodeConfig:
    """vision_node parameters (config/vision_node.yaml lists the defaults)."""

    dark_threshold: float = param(40.0, 'Average RGB (0-255, at nominal light) below which a '
                                        'pixel is cover; markers are above it')
    min_neighbours: int = param(6, 'Dark neighbours (of 8) a cover pixel needs, fewer: rejected')
    smoothing_px: int = param(3, 'Cover and opponent masks also threshold the mean of this '
                                 'box (px side; 1: single pixels only)')
    min_region_area_px: int = param(80, 'Smallest cover region (pixels)')
    max_region_area_px: int = param(420, 'Largest single-robot cover region (pixels)')
    min_region_width_px: float = param(7.0, 'Narrowest cover region, from second moments (px)')
    marker_min_area_px: int = param(6, 'Smallest marker region (pixels)')
    marker_max_area_px: int = param(60, 'Largest marker region (pixels)')
    team_appearance: str = param(appearance.ROBOROOS.name,
                                 'What our robots wear (roboroos_common.appearance.APPEARANCES, '
                                 "front/back markers): 'roboroos', or 'roboroos_b' for the "
                                 'second team of a team against team match')
    opponent_appearance: str = param(appearance.SCRIPTED.name,
                                     "What the opponents wear: 'scripted' (blue cover, centre "
                                     "marker), or 'roboroos' / 'roboroos_b' (front/back markers)")
    separation_tolerance_px: float = param(0.8, 'Allowed error of the marker spacing (px)')
    subpixel: bool = param(True, 'Coverage-weighted sub-pixel marker centroids')
    adaptive_light: bool = param(True, 'Scale thresholds and prototypes with the light '
                                       'estimated from the table green')
    search_radius_px: float = param(20.0, 'Stage-1 search window half-size around a '
                                          'prediction (px)')
    max_speed_mps: float = param(2.5, 'Fastest robot motion the gate allows (m/s)')
    lost_after_frames: int = param(5, 'Missed frames before a track is lost')
    guess_lost_opponents: bool = param(True, 'Their lost robots take the detections left '
                                             'unclaimed, nearest first (their identities are '
                                             'not used; false: only where it is no guess)')
    odometry_drift_mps: float = param(0.1, 'Growth rate of a lost robot\'s dead-reckoning '
                                           'error: its reach for re-acquisition (m/s)')
    ambiguity_distance_m: float = param(0.16, 'Two of ours closer than this: suspected swap (m)')
    release_distance_m: float = param(0.22, 'Encounter resolved when farther apart again (m)')
    track_opponents: bool = param(True, 'Track the opponents (dark-blue covers)')
    use_odometry: bool = param(True, 'Use /robot_<id>/joint_states wheel speeds to resolve '
                                     'suspected swaps')
    odometry_timeout_s: float = param(0.2, 'Ignore wheel speeds older than this (s)')
    use_kickoff_formation: bool = param(True, 'Name new tracks by the kickoff formation '
                                              '(roboroos_common.kickoff) and restart them when '
                                              'the referee starts a kickoff')
    camera_rate_hz: float = param(25.0, 'Camera frame rate: the frame number counts camera '
                                        'periods between capture stamps (Hz)')
    buffer_slots: int = param(2, 'Slots of the rotating frame buffer')
    max_future_stamp_s: float = param(0.25, 'Images whose capture stamp is further ahead of '
                                            "this node's wall clock are refused (s)")
    stats_period_s: float = param(10.0, 'Period of the throughput log line (s)')

    def to_core(self) -> TrackerConfig:
        regions = RegionConfig(
            dark_threshold=float(self.dark_threshold), min_neighbours=int(self.min_neighbours),
            smoothing_px=int(self.smoothing_px),
            min_region_area_px=int(self.min_region_area_px),
            max_region_area_px=int(self.max_region_area_px),
            min_region_width_px=float(self.min_region_width_px),
            marker_min_area_px=int(self.marker_min_area_px),
            marker_max_area_px=int(self.marker_max_area_px),
            separation_tolerance_px=float(self.separation_tolerance_px),
            subpixel=bool(self.subpixel))
        regions = with_appearances(regions, str(self.team_appearance),
                                   str(self.opponent_appearance))
        return TrackerConfig(
            regions=regions, adaptive_light=bool(self.adaptive_light),
            track_opponents=bool(self.track_opponents),
            search_radius_px=float(self.search_radius_px),
            max_speed_mps=float(self.max_speed_mps),
            lost_after_frames=int(self.lost_after_frames),
            guess_lost_opponents=bool(self.guess_lost_opponents),
            odometry_drift_mps=float(self.odometry_drift_mps),
            ambiguity_distance_m=float(self.ambiguity_distance_m),
            release_distance_m=float(self.release_distance_m),
            nominal_frame_interval_s=1.0 / float(self.camera_rate_hz))

    def validate(self) -> list[str]:
        errors = []
        if not (math.isfinite(self.camera_rate_hz) and 0.0 < self.camera_rate_hz <= 200.0):
            return [f'camera_rate_hz {self.camera_rate_hz} must be in (0, 200]']
        try:
            errors += self.to_core().validate()
        except (TypeError, ValueError) as error:
            errors.append(str(error))
        if not (math.isfinite(self.odometry_timeout_s) and self.odometry_timeout_s > 0.0):
            errors.append(f'odometry_timeout_s {self.odometry_timeout_s} must be > 0')
        if not (math.isfinite(self.max_future_stamp_s) and self.max_future_stamp_s >= 0.0):
            errors.append(f'max_future_stamp_s {self.max_future_stamp_s} must be >= 0')
        if not 1 <= self.buffer_slots <= 16:
            errors.append(f'buffer_slots {self.buffer_slots} must be in [1, 16]')
        if not self.stats_period_s > 0.0:
            errors.append(f'stats_period_s {self.stats_period_s} must be > 0')
        return errors
