"""The parameters of the simulator package's nodes, one frozen dataclass each (no ROS).

sim_node (SimConfig), camera_node (CameraConfig), referee_node (RefereeNodeConfig) and
opponents_node (OpponentsNodeConfig). Each field is a ROS parameter of its node (the description
names the unit) and its default is the core's; validate() names each bad field. Plain Python, so
the nodes, scripts/match.py (checking a config before any process starts) and the arena build the
same values the same way.
"""
import dataclasses
import math
import os
from dataclasses import dataclass

from roboroos_common import hardware_interface
from roboroos_common.hardware_interface import BACKENDS
from roboroos_common.validation import field_errors, param
from roboroos_common.vocabulary import Side, Team
from roboroos_sim import camera_render, world
from roboroos_sim.opponents import STRATEGIES, ControllerConfig, StrategyConfig
from roboroos_sim.referee import RefereeConfig


@dataclass(frozen=True)
class SimConfig:
    """sim_node parameters (config/sim_node.yaml lists the defaults)."""

    scenario: str = param('kickoff', "Start scenario: a shipped name, 'random' or a YAML path")
    seed: int = param(0, "Seed of the 'random' scenario")
    hw_backend: str = param('shm', "Robot hardware backend: 'shm' (same host) or 'topic'")
    hw_run_id: str = param('', "Run id of the shm hardware blocks ('' = ROS_DOMAIN_ID or '0')")
    # 500, not 100: at 100 Hz the robots' odometry across hosts overstated their turns by 7-20 %
    # and the compensated heading error was higher (docs/results.md, "Robots on their own hosts")
    hw_topic_rate_hz: float = param(500.0, 'Encoder messages per robot, topic backend (Hz)')
    ground_truth_rate_hz: float = param(100.0, '/sim/ground_truth publication rate (Hz)')
    joint_state_rate_hz: float = param(50.0, 'JointState publication rate per robot (Hz)')
    physics_rate_hz: float = param(1000.0, 'Physics loop wake-up rate (Hz)')
    max_substep_s: float = param(0.001, 'Longest single physics step (s)')
    max_catchup_s: float = param(0.1, 'Most time simulated in one wake-up after a stall (s)')
    pwm_timeout_s: float = param(0.1, 'A PWM command older than this is treated as 0 (s)')
    status_period_s: float = param(5.0, 'Real-time factor log and /diagnostics period (s)')

    def validate(self) -> list[str]:
        errors = []
        if self.seed < 0:
            errors.append(f'seed {self.seed} must be >= 0')
        if self.hw_backend not in hardware_interface.BACKENDS:
            errors.append(f"hw_backend {self.hw_backend!r} must be 'shm' or 'topic'")
        errors += field_errors(self, positive=(
            'hw_topic_rate_hz', 'ground_truth_rate_hz', 'joint_state_rate_hz', 'physics_rate_hz',
            'max_substep_s', 'max_catchup_s', 'pwm_timeout_s', 'status_period_s'))
        if not errors and self.max_substep_s > world.MAX_STEP_S:
            errors.append(f'max_substep_s {self.max_substep_s} s exceeds {world.MAX_STEP_S} s')
        if not errors and self.max_catchup_s < self.max_substep_s:
            errors.append(f'max_catchup_s {self.max_catchup_s} s < max_substep_s')
        return errors

    def run_id(self) -> str:
        return self.hw_run_id or os.environ.get('ROS_DOMAIN_ID', '0')


@dataclass(frozen=True)
class CameraConfig:
    """camera_node parameters (config/camera_node.yaml lists the defaults)."""

    rate_hz: float = param(25.0, 'Frame rate (Hz)')
    lighting_profile: str = param('nominal', 'Lighting profile: nominal, low, bright, ...')
    level_ratio: float = param(-1.0, 'Override of the overall brightness ratio (<0: profile)')
    gradient_ratio: float = param(-9.0, 'Override of the left-right brightness change (<-2: '
                                        'profile)')
    flicker_ratio: float = param(-1.0, 'Override of the per-frame level amplitude (<0: profile)')
    noise_std: float = param(-1.0, 'Override of the sensor noise, 0-255 units (<0: profile)')
    seed: int = param(0, 'Seed of flicker and noise')
    max_gap_s: float = param(0.1, 'Longer gaps between ground-truth states lose their frames '
                                  '(s)')
    stats_period_s: float = param(10.0, 'Period of the capture-count log line (s)')

    def lighting(self) -> camera_render.Lighting:
        base = camera_render.LIGHTING_PROFILES.get(self.lighting_profile,
                                                   camera_render.Lighting())
        changes = {}
        for name in ('level_ratio', 'flicker_ratio', 'noise_std'):
            if getattr(self, name) >= 0.0:
                changes[name] = getattr(self, name)
        if self.gradient_ratio > -2.0:
            changes['gradient_ratio'] = self.gradient_ratio
        return dataclasses.replace(base, **changes)

    def validate(self) -> list[str]:
        errors = []
        if self.seed < 0:
            errors.append(f'seed {self.seed} must be >= 0')
        if not (math.isfinite(self.rate_hz) and 0.0 < self.rate_hz <= 200.0):
            errors.append(f'rate_hz {self.rate_hz} must be in (0, 200]')
        if self.lighting_profile not in camera_render.LIGHTING_PROFILES:
            errors.append(f'lighting_profile {self.lighting_profile!r} is not one of '
                          + ', '.join(camera_render.LIGHTING_PROFILES))
        if not (math.isfinite(self.max_gap_s) and self.max_gap_s > 0.0):
            errors.append(f'max_gap_s {self.max_gap_s} must be > 0')
        if not (math.isfinite(self.stats_period_s) and self.stats_period_s > 0.0):
            errors.append(f'stats_period_s {self.stats_period_s} must be > 0')
        return errors + self.lighting().validate()


def _side_named(label: str) -> Side:
    """The side 'ours' or 'theirs' names (NONE for any other word)."""
    try:
        return Team.from_label(label).side
    except ValueError:
        return Side.NONE


@dataclass(frozen=True)
class RefereeNodeConfig:
    half_length_s: float = param(60.0, 'Playing time of one half (s); the clock runs in PLAY only')
    halves: int = param(2, 'Number of halves')
    kickoff_first: str = param('ours', "Side kicking off the first half: 'ours' or 'theirs'")
    goal_debounce_s: float = param(0.05, 'Ball must stay fully in a goal this long to count (s)')
    goal_pause_s: float = param(1.0, 'HALT after a goal before the placement (s)')
    placement_s: float = param(1.0, 'PLACEMENT stage length: time for the sim to place (s)')
    half_time_s: float = param(3.0, 'HALF_TIME pause (s)')
    kickoff_timeout_s: float = param(10.0, 'KICKOFF turns into PLAY after this long (s)')
    kickoff_move_m: float = param(0.05, 'Ball displacement that ends a kickoff (m)')
    stuck_timeout_s: float = param(10.0, 'Ball below stuck_speed_mps this long: drop ball (s)')
    stuck_speed_mps: float = param(0.02, 'Ball speed below which it counts as stuck (m/s)')
    drop_pause_s: float = param(0.5, 'HALT before a drop ball placement, and after a simulator '
                                     'restart in PLAY or KICKOFF (s)')
    drop_clearance_m: float = param(0.20, 'Robots are moved this far from a dropped ball (m)')
    place_robots: bool = param(True, 'Place robots in kickoff formation (else only the ball)')
    restart_backstep_frames: int = param(
        10, 'Ground-truth frame numbers further than this from the numbering followed start a '
            'new numbering; one below it is a simulator restart (frames)')
    restart_confirm_s: float = param(
        0.2, 'A new frame numbering must count up this long, with no frame of the old one, to '
             'replace it (s)')
    auto_start: bool = param(True, 'Start the match when ground truth arrives; setting it true '
                                   'later starts a match waiting in PRE_GAME')
    publish_rate_hz: float = param(10.0, 'Periodic /referee/state rate (Hz)')
    ground_truth_timeout_s: float = param(0.5, 'Ground truth older than this freezes the clock (s)')

    def core(self) -> RefereeConfig:
        names = {f.name for f in dataclasses.fields(RefereeConfig)} - {'kickoff_first'}
        return RefereeConfig(kickoff_first=_side_named(self.kickoff_first),
                             **{name: getattr(self, name) for name in names})

    def validate(self) -> list[str]:
        errors = []
        if _side_named(self.kickoff_first) == Side.NONE:
            errors.append(f"kickoff_first {self.kickoff_first!r} must be 'ours' or 'theirs'")
            return errors
        errors += self.core().validate()
        if not 0.1 <= self.publish_rate_hz <= 100.0:
            errors.append(f'publish_rate_hz {self.publish_rate_hz} must be in [0.1, 100] Hz')
        if not self.ground_truth_timeout_s > 0.0:
            errors.append(f'ground_truth_timeout_s {self.ground_truth_timeout_s} must be > 0 s')
        return errors


_DEFAULT_STRATEGY = StrategyConfig()


@dataclass(frozen=True)
class OpponentsNodeConfig:
    strategy: str = param('chaser', "Team behaviour: 'static', 'wander' or 'chaser'")
    seed: int = param(0, 'Seed of every random choice (wander waypoints)')
    control_rate_hz: float = param(100.0, 'Control loop rate (Hz), shared deadline pacer')
    hw_backend: str = param('shm', "Robot hardware backend: 'shm' (same host) or 'topic'")
    hw_run_id: str = param('', "Run id of the hardware blocks ('' = ROS_DOMAIN_ID or '0')")
    follow_referee: bool = param(True, 'Obey /referee/state (stop in HALT, PLACEMENT, ...)')
    ground_truth_timeout_s: float = param(0.3, 'Stop the robots when ground truth is older (s)')
    status_period_s: float = param(10.0, 'Control loop rate log period (s)')
    static_poses: tuple = param(_DEFAULT_STRATEGY.static_poses,
                                'static: x (m), y (m), heading (rad) of robots 0-4, flattened')
    static_speed_mps: float = param(_DEFAULT_STRATEGY.static_speed_mps,
                                    'static: speed driving to the poses (m/s)')
    wander_speed_mps: float = param(_DEFAULT_STRATEGY.wander_speed_mps,
                                    'wander: cruise speed (m/s)')
    wall_margin_m: float = param(_DEFAULT_STRATEGY.wall_margin_m,
                                 'wander/chaser: keep targets this far inside the walls (m)')
    waypoint_timeout_s: float = param(_DEFAULT_STRATEGY.waypoint_timeout_s,
                                      'wander: draw a new waypoint after this long (s)')
    approach_speed_mps: float = param(_DEFAULT_STRATEGY.approach_speed_mps,
                                      'chaser: attacker speed getting behind the ball (m/s)')
    push_speed_mps: float = param(_DEFAULT_STRATEGY.push_speed_mps,
                                  'chaser: attacker speed pushing the ball (m/s)')
    keeper_speed_mps: float = param(_DEFAULT_STRATEGY.keeper_speed_mps,
                                    'chaser: keeper speed along its goal line (m/s)')
    support_speed_mps: float = param(_DEFAULT_STRATEGY.support_speed_mps,
                                     'chaser: defender and supporters speed (m/s)')
    position_gain: float = param(ControllerConfig.position_gain,
                                 'Controller speed per metre of distance (1/s)')
    heading_gain: float = param(ControllerConfig.heading_gain,
                                'Controller turn rate per radian of error (1/s)')
    accel_mps2: float = param(ControllerConfig.accel_mps2,
                              'Controller wheel speed rate limit (m/s^2)')

    def strategy_config(self) -> StrategyConfig:
        names = {f.name for f in dataclasses.fields(StrategyConfig)} & {
            f.name for f in dataclasses.fields(OpponentsNodeConfig)}
        values = {name: getattr(self, name) for name in names}
        values['static_poses'] = tuple(float(v) for v in self.static_poses)
        return StrategyConfig(**values)

    def controller_config(self) -> ControllerConfig:
        return ControllerConfig(position_gain=self.position_gain, heading_gain=self.heading_gain,
                                accel_mps2=self.accel_mps2)

    def validate(self) -> list[str]:
        errors = []
        if self.seed < 0:
            errors.append(f'seed {self.seed} must be >= 0')
        if self.strategy not in STRATEGIES:
            errors.append(f'strategy {self.strategy!r} is not one of {", ".join(STRATEGIES)}')
        if self.hw_backend not in BACKENDS:
            errors.append(f"hw_backend {self.hw_backend!r} must be 'shm' or 'topic'")
        if not 10.0 <= self.control_rate_hz <= 1000.0:
            errors.append(f'control_rate_hz {self.control_rate_hz} must be in [10, 1000] Hz')
        if not self.status_period_s > 0.0:
            errors.append(f'status_period_s {self.status_period_s} must be > 0 s')
        if not self.ground_truth_timeout_s > 0.0:
            errors.append(f'ground_truth_timeout_s {self.ground_truth_timeout_s} must be > 0 s')
        return errors + self.strategy_config().validate() + self.controller_config().validate()

    def run_id(self) -> str:
        return self.hw_run_id or os.environ.get('ROS_DOMAIN_ID', '0')
