"""robot_node's parameters (RobotConfig, no ROS) and the core configs made from them.

Parameter defaults are the core config dataclasses' (one source), and their validate() checks
them; the names are the same from config/robot_node.yaml to the core. Plain Python, so the node,
scripts/match.py and the arena build the same RobotCoreConfig and ServoConfig the same way.
"""
import dataclasses
from dataclasses import dataclass

from roboroos_common import hardware_interface, robot_hardware
from roboroos_common.validation import field_errors, param

from . import (
    cognition,
    goalkeeper,
    kicking,
    navigation,
    occupancy_grid,
    packet_checks,
    progress,
    servo,
)
from .robot_core import RobotCoreConfig

MIN_SCHEMA_RATE_HZ = 100.0
MAX_SCHEMA_RATE_HZ = 2000.0
MAX_STATUS_RATE_HZ = 100.0
_CORE = RobotCoreConfig()
_COGNITION = _CORE.cognition
_NAV = _COGNITION.nav
_GRID = _COGNITION.grid
_KICK = _COGNITION.kick
_KEEPER = _COGNITION.keeper
_PROGRESS = _COGNITION.progress
_CHECKS = _CORE.checks
_SERVO = servo.ServoConfig()


@dataclass(frozen=True)
class RobotConfig:
    robot_id: int = param(_COGNITION.robot_id, 'Our robot id 0-4 (0 is the goalkeeper)')
    role: str = param(_COGNITION.role, "Role: 'field' or 'goalkeeper'")
    hw_backend: str = param('shm', "Hardware interface: 'shm' (shared memory) or 'topic'")
    hw_run_id: str = param('', 'Run id of the shared hardware blocks (empty: ROS_DOMAIN_ID or 0)')
    path_integration: bool = param(_CORE.path_integration,
                                   'Compensate vision latency with encoder motion')
    history_s: float = param(_CORE.history_s, 'Path-integration history kept (s)')
    align_threshold_rad: float = param(_NAV.align_threshold_rad,
                                       'Align when off by more than (rad)')
    packet_timeout_s: float = param(_CORE.packet_timeout_s,
                                    'Halt (NO_LINK) after no packet for (s)')
    schema_rate_hz: float = param(1000.0, 'Schema/servo loop rate (Hz)')
    status_rate_hz: float = param(25.0, 'Status publishing rate (Hz): the match finds kicks in '
                                   'it (match_metrics), so one a cognitive step')
    grid_rate_hz: float = param(5.0, 'Occupancy-grid publishing rate, at most status_rate_hz (Hz)')
    traverse_speed_mps: float = param(_NAV.traverse_speed_mps, 'Navigation Traverse speed (m/s)')
    traverse_accel_mps2: float = param(_NAV.traverse_accel_mps2,
                                       'Navigation Traverse acceleration (m/s^2)')
    halt_decel_mps2: float = param(_NAV.halt_decel_mps2, 'Halt deceleration (m/s^2)')
    align_speed_radps: float = param(_NAV.align_speed_radps, 'Align rotational speed (rad/s)')
    align_accel_radps2: float = param(_NAV.align_accel_radps2,
                                      'Align rotational acceleration (rad/s^2)')
    robot_clearance_m: float = param(_GRID.robot_clearance_m,
                                     'Cells within this of another robot are blocked (m)')
    ball_clearance_m: float = param(_GRID.ball_clearance_m,
                                    'Cells within this of the ball are blocked (m)')
    kick_standoff_m: float = param(_KICK.kick_standoff_m, 'Kick point distance behind the ball (m)')
    kick_accel_mps2: float = param(_KICK.kick_accel_mps2,
                                   'Kick Traverse acceleration, at most the robot\'s 3.6 '
                                   '(m/s^2; 3: the paper)')
    kick_speed_mps: float = param(_KICK.kick_speed_mps,
                                  'Kick Traverse top speed, at most the robot\'s 3.4 '
                                  '(m/s; 3: the paper)')
    kick_timeout_s: float = param(_CORE.kick_timeout_s,
                                  'A kick Traverse is left running at most (s)')
    pose_margin_m: float = param(_CHECKS.pose_margin_m,
                                 'Poses this far off the table are still accepted (m)')
    kp_gain: float = param(_SERVO.kp_gain, 'Wheel PI proportional gain (PWM per m/s)')
    ki_gain: float = param(_SERVO.ki_gain, 'Wheel PI integral gain (PWM per m)')
    accel_ff_gain: float = param(_SERVO.accel_ff_gain,
                                 'Acceleration feed-forward gain (1: datasheet)')
    encoder_timeout_s: float = param(_SERVO.encoder_timeout_s,
                                     'Zero duty while the newest encoder sample is older '
                                     'than (s)')
    motion_mode: str = param(_NAV.motion_mode, "Turns: 'paper' (Align, then Traverse) or 'curve'")
    frame_age_mode: str = param(_CORE.frame_age_mode,
                                "Frame age applied: 'packet' (the packet's, as in the "
                                "paper) or 'estimated' (estimated on board from packet "
                                'timing and encoder heading, once ready)')
    look_ahead_cells: int = param(_NAV.look_ahead_cells,
                                  'Steer at the farthest clear of this many descent cells '
                                  '(0: the next cell, as in the paper)')
    curve_lateral_accel_mps2: float = param(_NAV.curve_lateral_accel_mps2,
                                            'Curve: bound on speed times turn rate (m/s^2)')
    curve_max_turn_rad: float = param(_NAV.curve_max_turn_rad,
                                      'Curve: larger turns still Align (rad)')
    curve_turn_distance_m: float = param(_NAV.curve_turn_distance_m,
                                         'Curve: travel the rest of a turn must fit in (m)')
    obstacle_prediction_s: float = param(_COGNITION.obstacle_prediction_s,
                                         'Block the cells a moving robot will cross in the '
                                         'next (s), from its age-compensated position '
                                         '(0: the paper)')
    path_check_horizon_s: float = param(_COGNITION.path_check_horizon_s,
                                        'Check the next drive against moving robots over '
                                        'this long, slowing down or waiting when it would '
                                        'come too close (s; 0: off, the paper)')
    path_check_clearance_m: float = param(_COGNITION.path_check_clearance_m,
                                          'Path check: centre-to-centre separation kept from '
                                          'a moving robot (m)')
    path_check_margin_s: float = param(_COGNITION.path_check_margin_s,
                                       "Path check: added separation per m/s of the other "
                                       "robot's speed (s, i.e. m per m/s)")
    prediction_arrival_speed_mps: float = param(
        _COGNITION.prediction_arrival_speed_mps,
        'With obstacle_prediction_s: a moving robot blocks each place of its predicted path only '
        'in the cells we would reach at this speed about when it is there (m/s; 0: its whole '
        'path)')
    prediction_arrival_slack_s: float = param(
        _COGNITION.prediction_arrival_slack_s,
        'With prediction_arrival_speed_mps: arriving this much earlier or later still blocks (s)')
    prediction_arrival_ball_m: float = param(
        _COGNITION.prediction_arrival_ball_m,
        'With prediction_arrival_speed_mps: a moving robot this near the ball blocks its whole '
        'predicted path all the same (m; 0: none does)')
    prediction_arrival_hold_now: bool = param(
        _COGNITION.prediction_arrival_hold_now,
        "With prediction_arrival_speed_mps: a moving robot's place now blocks every cell as well "
        '(false: only those we would reach about now)')
    prediction_margin_s: float = param(
        _COGNITION.prediction_margin_s,
        "With obstacle_prediction_s: a moving robot's clearance grown by this times its speed "
        '(s, i.e. m per m/s; 0: the grid clearance)')
    slip_rotation_rad: float = param(
        _COGNITION.slip_rotation_rad,
        "No path integration for a packet when vision's turn of us since our last report "
        "differs from the encoders' by more than this (wheels slipping; rad; 0: off, the paper)")
    slip_forward_m: float = param(
        _COGNITION.slip_forward_m,
        "No path integration for a packet when vision's forward motion of us since our last "
        "report differs from the encoders' by more than this (wheels slipping; m; 0: off)")
    slip_contact_m: float = param(
        _COGNITION.slip_contact_m,
        "With slip_rotation_rad or slip_forward_m: check only while another robot's centre is "
        'within this of ours (m; 0: always)')
    progress_time_s: float = param(
        _PROGRESS.progress_time_s,
        'Back off when navigation has driven this long and vision saw us neither leave '
        'progress_radius_m nor turn progress_turn_rad (s; 0: off, the paper)')
    progress_radius_m: float = param(_PROGRESS.progress_radius_m,
                                     'No-progress check: moving this far is progress (m)')
    progress_turn_rad: float = param(_PROGRESS.progress_turn_rad,
                                     'No-progress check: turning this far is progress (rad)')
    backup_distance_m: float = param(_PROGRESS.backup_distance_m,
                                     'No progress: back off this far, toward the end with '
                                     'more room (m)')
    backup_speed_mps: float = param(_PROGRESS.backup_speed_mps,
                                    'No progress: top speed of the backup Traverse (m/s)')
    backup_accel_mps2: float = param(_PROGRESS.backup_accel_mps2,
                                     'No progress: acceleration of the backup Traverse '
                                     '(m/s^2)')
    kick_aim_for_ball_motion: bool = param(_KICK.kick_aim_for_ball_motion,
                                           'Turn the kick line so a ball rolling across '
                                           'it still goes to the target (False: paper)')
    kick_aligned_tolerance_rad: float = param(_KICK.kick_aligned_tolerance_rad,
                                              'Kick when aimed within this (rad)')
    kick_stop_short: bool = param(_KICK.kick_stop_short,
                                  'End a kick Traverse before a robot in its path '
                                  '(False: the paper\'s full 36 cm)')
    kick_min_push_m: float = param(_KICK.kick_min_push_m,
                                   'A kick stopped short still runs this far past meeting '
                                   'the ball (m)')
    kick_stop_short_horizon_s: float = param(
        _KICK.kick_stop_short_horizon_s,
        'With kick_stop_short: a moving robot counts at every place its velocity takes it '
        'within this (s; 0: where it is now)')
    kick_wall_margin_m: float = param(_KICK.kick_wall_margin_m,
                                      'Turn a kick line whose robot would come within this of '
                                      'a wall, the least that fits, or along the wall for a '
                                      'ball on it (m, at most the ball radius; 0: off, the '
                                      'paper)')
    kick_ball_age_compensation: bool = param(
        _KICK.kick_ball_age_compensation,
        'Kicking: a rolling ball\'s reported position moved on by its velocity over the frame '
        'age, as the robot\'s own pose is (False: the paper, the ball as reported)')
    kick_contest_distance_m: float = param(
        _KICK.kick_contest_distance_m,
        'Kick when aimed within kick_contest_tolerance_rad while another robot\'s centre is '
        'within this of the ball (m; 0: off, always kick_aligned_tolerance_rad)')
    kick_contest_tolerance_rad: float = param(
        _KICK.kick_contest_tolerance_rad,
        'With kick_contest_distance_m: kick when aimed within this near another robot (rad)')
    kick_run_in_m: float = param(
        _KICK.kick_run_in_m,
        'Kick from up to this behind the kick zone when already on the kick line, aimed and '
        'with the way to the ball clear, keeping the speed driven at (m; 0: off, the paper)')
    kick_run_in_align: bool = param(
        _KICK.kick_run_in_align,
        'With kick_run_in_m: a robot there not aimed Aligns and kicks from there (False: drives '
        'on to the kick point, the paper)')
    keeper_clear_depth_m: float = param(_KEEPER.keeper_clear_depth_m,
                                        'Goalkeeper: clear only a ball within this of our goal '
                                        'line, the clear ending with the keeper no further '
                                        'out (m; 0: off, today\'s keeper)')
    keeper_reverse_return: bool = param(_KEEPER.keeper_reverse_return,
                                        'Goalkeeper: back up to its guard point when it lies '
                                        'behind (False: turn round first)')
    keeper_block_speed_mps: float = param(_KEEPER.keeper_block_speed_mps,
                                          'Goalkeeper: block, not clear, a ball coming at our '
                                          'goal faster than this (m/s; 0: off)')
    keeper_return_clearance_m: float = param(_KEEPER.keeper_return_clearance_m,
                                             'Goalkeeper: off its line with the ball on its way '
                                             'back, pass the ball at this distance (m; 0: off, '
                                             'straight back)')
    keeper_spin_clearance_m: float = param(_KEEPER.keeper_spin_clearance_m,
                                           'Goalkeeper: begin no turn to clear while the ball '
                                           'is nearer its centre than this; guard instead (m; '
                                           '0: off)')
    keeper_stop_short: bool = param(_KEEPER.keeper_stop_short,
                                    'Goalkeeper: end each Traverse before a robot in its path, '
                                    'a clear still pushing through the ball (False: the full '
                                    'length, today\'s keeper)')

    def validate(self) -> list[str]:
        """The shell's own settings here; every other value by its core config's validate()."""
        errors = []
        if self.hw_backend not in hardware_interface.BACKENDS:
            errors.append(f"hw_backend {self.hw_backend!r} is not 'shm' or 'topic'")
        errors += field_errors(self, positive=('schema_rate_hz', 'status_rate_hz',
                                               'grid_rate_hz'))
        if not errors:
            # the loop is meant at 1 kHz (paper section 3); far above it only burns a core
            if not MIN_SCHEMA_RATE_HZ <= self.schema_rate_hz <= MAX_SCHEMA_RATE_HZ:
                errors.append(f'schema_rate_hz {self.schema_rate_hz} must be in '
                              f'[{MIN_SCHEMA_RATE_HZ:.0f}, {MAX_SCHEMA_RATE_HZ:.0f}] Hz')
            if self.status_rate_hz > MAX_STATUS_RATE_HZ:
                errors.append(f'status_rate_hz {self.status_rate_hz} must be at most '
                              f'{MAX_STATUS_RATE_HZ:.0f} Hz')
            if self.grid_rate_hz > self.status_rate_hz:
                errors.append(f'grid_rate_hz {self.grid_rate_hz} must be at most '
                              f'status_rate_hz {self.status_rate_hz}')
        return errors + core_config(self).validate() + servo_config(self).validate()


def _pick(config_type, config: RobotConfig, **nested):
    """config_type built from the parameters of the same names (and the nested configs)."""
    names = {f.name for f in dataclasses.fields(RobotConfig)}
    values = {f.name: getattr(config, f.name) for f in dataclasses.fields(config_type)
              if f.name in names}
    return config_type(**values, **nested)


def core_config(config: RobotConfig) -> RobotCoreConfig:
    """The robot core's configuration: every field from the parameter of its name."""
    cognition_config = _pick(cognition.CognitionConfig, config,
                             grid=_pick(occupancy_grid.GridConfig, config),
                             nav=_pick(navigation.NavConfig, config),
                             kick=_pick(kicking.KickConfig, config),
                             keeper=dataclasses.replace(
                                 goalkeeper.KeeperConfig(),
                                 **{name: getattr(config, name) for name in goalkeeper.OPTIONS}),
                             progress=_pick(progress.ProgressConfig, config))
    return _pick(RobotCoreConfig, config, cognition=cognition_config,
                 checks=_pick(packet_checks.CheckConfig, config))


def servo_config(config: RobotConfig) -> servo.ServoConfig:
    """The wheel PI's gains from the parameters, its limits from the role's hardware."""
    keeper = config.role == 'goalkeeper'
    return _pick(servo.ServoConfig, config,
                 top_speed_mps=(robot_hardware.GOALKEEPER_TOP_SPEED_MPS if keeper
                                else robot_hardware.FIELD_TOP_SPEED_MPS),
                 max_accel_mps2=(robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2 if keeper
                                 else robot_hardware.FIELD_MAX_ACCEL_MPS2))
