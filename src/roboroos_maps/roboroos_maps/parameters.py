"""The parameters of maps_node (MapsNodeConfig) and rf_node (RfNodeConfig), no ROS.

Each field is a ROS parameter of its node; the planner's, the field's, the channel's and the
trackers' config dataclasses give the defaults. Plain Python, so the nodes, scripts/match.py and
the arena build the same cores' configs the same way.
"""
import dataclasses
import math

from roboroos_common import field
from roboroos_common.validation import param
from roboroos_maps.frame_matcher import MatcherConfig
from roboroos_maps.planner import PlannerConfig
from roboroos_maps.potential_field import FieldConfig
from roboroos_maps.rf_link import ChannelConfig, FrameAgeConfig
from roboroos_maps.world import TrackerConfig

_DESCRIPTIONS = {
    'speed_mps': 'Robot playing speed for the kicker choice (m/s)',
    'turn_rate_radps': 'Robot turning rate for the kicker choice (rad/s)',
    'kick_approach_m': 'Kick zone: distance behind the ball on the kick line (m)',
    'kick_zone_radius_m': 'A robot this close to the kick zone only needs to turn (m)',
    'kicker_hysteresis_s': 'Another robot must be this much faster to take the kick (s)',
    'ball_lookahead_s': 'Ball position predicted this far ahead at its velocity (s)',
    'stale_timeout_s': 'Poses older than this count as unknown (s)',
    'travel_gain': 'Cost of a target cell per field length from the robot (unitless)',
    'target_hysteresis_gain': 'Bonus for keeping last frame\'s target cell (unitless)',
    'defence_margin_m': 'Our defence area grown by this for field robot targets (m)',
    'centre_circle_radius_m': 'Centre circle kept clear at kick-offs (m)',
    'kickoff_angle_rad': 'KICKOFF kick direction, field frame (rad)',
    'keeper_standoff_m': 'Keeper target: distance from our goal centre toward the ball (m)',
    'shot_margin_m': 'Shots aim this far inside the goal posts (m)',
    'shot_clearance_m': 'A shot needs opponents this far from the ball path (m)',
    'pass_clearance_m': 'A pass needs opponents this far from the ball path (m)',
    'shot_range_m': 'Beyond this distance to goal, pass if a teammate is open (m)',
    'shot_hysteresis_m': 'The last frame\'s shot point stays unless another is clearer of '
                         'opponents by this much (m; 0: the paper\'s widest each frame)',
    'kick_turn_max_rad': 'A kick with no clear shot or pass turns by up to this to the '
                         'clearest playable line (rad; 0: the paper shoots anyway)',
    'kick_turn_step_rad': 'Step of the directions a turned kick tries (rad)',
    'kick_run_up_m': 'Room a kick needs behind the ball, a half robot inside the walls (m)',
    'dribble_length_m': 'A turned kick aims this far along its line (m)',
    'poke_depth_m': 'A ball this close to their goal line in front of the mouth is kicked '
                    'straight on, through their keeper (m; 0: the paper\'s shot)',
    'wall_push_angle_rad': 'A ball at their end wall beside the goal is pushed along the wall '
                           'into the mouth, the kick line turned at least this far into the '
                           'wall (rad; 0: the paper\'s shot)',
    'wall_push_depth_m': 'The wall push takes balls this close to their end wall (m)',
    'wall_push_room_m': 'The wall push keeps its kick point this far off their end wall (m)',
    'wall_bank_y_m': 'The wall push aims a ball further out at their end wall this far '
                     'outside the post (m; 0: along the least turned line)',
    'wall_push_corner': 'In a corner the wall push turns steeper until its kick point fits '
                        'beside the side wall (false: no wall push there)',
    'wall_push_corner_margin_m': 'The corner wall push keeps its kick point this much '
                                 'further off the side wall, turning into the corner if it '
                                 'must (m; 0: half a robot width)',
    'corner_y_m': 'A blocked shot from their half with no pass goes to their end wall this '
                  'far beside the goal centre, on the ball\'s side (m; 0: the paper shoots)',
    'screen_depth_m': 'With the ball in their half one supporting robot stands this far in '
                      'front of their goal centre (m; 0: off)',
    'keeper_kick_margin_m': 'The keeper, not a field robot, kicks a ball within this of our '
                            'defence area (m; 0: inside it only, the paper)',
    'shot_ball_speed_mps': 'Keeper-late shot: the ball speed of a kick; the shot goes where '
                           'their keeper, held by a robot beside its line, arrives after the '
                           'ball (m/s; 0: off, the widest point)',
    'shot_keeper_speed_mps': 'Keeper-late shot: their keeper\'s speed along its line (m/s)',
    'shot_keeper_block_m': 'Keeper-late shot: a robot this close to their keeper\'s line '
                           'beside its way holds it (m)',
    'rebound_depth_m': 'With the ball in their half one more supporting robot stands this far '
                       'in front of their goal line on the far side from the ball, for a ball '
                       'coming out there past their held keeper (m; 0: off)',
    'rebound_y_m': 'The rebound robot stands this far from the middle of the field (m)',
    'screen_release_m': 'The screen stands down while the ball is this close to its point, so '
                        'the ball is not pinned against it (m; 0: it stays)',
    'screen_beside': 'The screen takes a cell beside its own when another robot is in it '
                     '(false: no screen then)',
    'attack_gain': 'Field: pull toward the opponent goal (unitless)',
    'support_gain': 'Field: pull toward the ring of support_radius_m around the ball (unitless)',
    'support_radius_m': 'Field: preferred distance from the ball (m)',
    'defend_gain': 'Field: pull onto the ball-to-our-goal line (unitless)',
    'spacing_gain': 'Field: push away from teammates (unitless)',
    'spacing_sigma_m': 'Field: width of the teammate push (m)',
    'opponent_gain': 'Field: push away from opponents (unitless)',
    'opponent_sigma_m': 'Field: width of the opponent push (m)',
    'open_gain': 'Field: push off opponents\' lines to the ball (unitless)',
    'open_sigma_m': 'Field: width of the open-for-pass push (m)',
    'wall_gain': 'Field: push off the walls (unitless)',
    'wall_sigma_m': 'Field: decay length of the wall push (m)',
}


def _core_fields(core_type) -> list:
    return [(f.name, f.type, param(f.default, _DESCRIPTIONS[f.name]))
            for f in dataclasses.fields(core_type)]


def _validate(self) -> list[str]:
    errors = self.planner_config().validate() + self.field_config().validate()
    if not (math.isfinite(self.field_rate_hz) and self.field_rate_hz > 0.0):
        errors.append(f'field_rate_hz={self.field_rate_hz} Hz must be > 0')
    if not (0.01 <= self.field_resolution_m <= field.CELL_LENGTH_M):
        errors.append(f'field_resolution_m={self.field_resolution_m} m must be in '
                      f'[0.01, {field.CELL_LENGTH_M:.4f}]')
    errors += self.tracker_config().validate()
    if not self.log_throttle_s > 0.0:
        errors.append(f'log_throttle_s={self.log_throttle_s} s must be > 0')
    return errors


def _pick(self, core_type):
    return core_type(**{f.name: getattr(self, f.name) for f in dataclasses.fields(core_type)})


MapsNodeConfig = dataclasses.make_dataclass(
    'MapsNodeConfig',
    _core_fields(PlannerConfig) + _core_fields(FieldConfig) + [
        ('field_rate_hz', float, param(5.0, 'Rate of /maps/potential_field (Hz)')),
        ('field_resolution_m', float, param(field.CELL_LENGTH_M / 2.0,
                                            'Cell size of /maps/potential_field (m)')),
        ('position_tolerance_m', float, param(TrackerConfig.position_tolerance_m,
                                              'Poses this far off the table are accepted as on '
                                              'its edge (m)')),
        ('max_future_stamp_s', float, param(TrackerConfig.max_future_stamp_s,
                                            'Frames whose capture stamp is further ahead of '
                                            'this node\'s wall clock are refused (s)')),
        ('log_throttle_s', float, param(2.0, 'Minimum interval of repeated warnings (s)')),
    ],
    frozen=True,
    namespace={'validate': _validate,
               'planner_config': lambda self: _pick(self, PlannerConfig),
               'field_config': lambda self: _pick(self, FieldConfig),
               'tracker_config': lambda self: _pick(self, TrackerConfig)},
)
MapsNodeConfig.__doc__ = ('maps_node parameters: the planner, the field and the node itself; the '
                          'cores\' config dataclasses give the defaults.')


_CHANNEL = ChannelConfig()
_FRAME_AGE = FrameAgeConfig()


@dataclasses.dataclass(frozen=True)
class RfNodeConfig:
    """rf_node parameters; the cores' config dataclasses give the defaults."""

    delay_mean_s: float = param(_CHANNEL.delay_mean_s, 'Mean injected link delay, command list '
                                                       'in to packet out (s)')
    delay_jitter_s: float = param(_CHANNEL.delay_jitter_s,
                                  'Standard deviation of the link delay (s)')
    jitter_distribution: str = param(_CHANNEL.jitter_distribution,
                                     "Delay distribution: 'gamma' or 'normal' (truncated at 0)")
    broadcast_loss_ratio: float = param(_CHANNEL.broadcast_loss_ratio,
                                        'Probability a packet is lost for every receiver')
    receiver_loss_ratio: float = param(_CHANNEL.receiver_loss_ratio,
                                       'Probability one receiver misses a packet, '
                                       'independently of the others')
    in_order: bool = param(_CHANNEL.in_order, 'A packet never arrives before the previous one')
    seed: int = param(_CHANNEL.seed, 'Seed of the channel random generator')
    frame_age_estimate_mode: str = param(_FRAME_AGE.frame_age_estimate_mode,
                                         "'measured': transmission - capture stamp; "
                                         "'fixed': fixed_frame_age_s")
    fixed_frame_age_s: float = param(_FRAME_AGE.fixed_frame_age_s,
                                     "Frame age sent in 'fixed' mode (s)")
    quantize_packet: bool = param(True, 'Send poses and commands as the 74-byte binary '
                                        'encoding carries them (1 mm, 1.4 deg)')
    position_tolerance_m: float = param(TrackerConfig.position_tolerance_m,
                                        'Poses this far off the table are accepted (m)')
    max_future_stamp_s: float = param(TrackerConfig.max_future_stamp_s,
                                      'Frames whose capture stamp is further ahead of this '
                                      "node's wall clock are refused (s)")
    frame_buffer: int = param(MatcherConfig.frame_buffer,
                              'Vision frames kept to match command lists by frame_number')
    accuracy_report_s: float = param(10.0, 'Interval of the delivery timing report (s)')
    log_throttle_s: float = param(2.0, 'Minimum interval of repeated warnings (s)')

    def channel_config(self) -> ChannelConfig:
        return ChannelConfig(self.delay_mean_s, self.delay_jitter_s, self.jitter_distribution,
                             self.broadcast_loss_ratio, self.receiver_loss_ratio,
                             field.TEAM_SIZE, self.in_order, self.seed)

    def validate(self) -> list[str]:
        errors = (self.channel_config().validate()
                  + FrameAgeConfig(self.frame_age_estimate_mode,
                                   self.fixed_frame_age_s).validate()
                  + TrackerConfig(self.position_tolerance_m,
                                  self.max_future_stamp_s).validate()
                  + MatcherConfig(self.frame_buffer).validate())
        for name in ('accuracy_report_s', 'log_throttle_s'):
            if not getattr(self, name) > 0.0:
                errors.append(f'{name}={getattr(self, name)} s must be > 0')
        return errors
