"""Match configuration: the YAML file, command-line overrides, and the node list they give.

Plain Python. A match config has `match:` settings (half length, opponents, RF channel, lighting,
seed, path integration, ...) and `nodes:` (package, executable, optional params, and `count` for
the robot nodes). build_node_specs() turns the settings into each node's parameters, so that one
command-line flag reaches every node it concerns.
"""
import dataclasses
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from roboroos_common.field import GOALKEEPER_ID

OPPONENT_STRATEGIES = ('static', 'wander', 'chaser')
LIGHTING_PROFILES = ('nominal', 'low', 'bright', 'gradient', 'flicker')
MOTION_MODES = ('paper', 'curve')
FRAME_AGE_MODES = ('packet', 'estimated')
GRID_ROBOT_ID = 1   # the robot whose occupancy grid a match records (the Figure 4 plot)


class MatchConfigError(ValueError):
    """The match config or an override is invalid; the message names the key."""


@dataclass(frozen=True)
class MatchSettings:
    half_length_s: float = 60.0
    halves: int = 2
    seed: int = 1
    opponents: str = 'chaser'
    rf_delay_mean_s: float = 0.07
    rf_delay_jitter_s: float = 0.02
    rf_broadcast_loss_ratio: float = 0.02
    rf_receiver_loss_ratio: float = 0.02
    lighting: str = 'nominal'
    path_integration: bool = True
    motion_mode: str = 'paper'       # robots: 'paper' (Traverse/Align) or 'curve'
    look_ahead_cells: int = 0        # robots: 0 = the paper's next-cell steering
    frame_age_mode: str = 'packet'   # robots: 'packet' (the paper) or 'estimated' on board
    startup_timeout_s: float = 60.0
    record_images: bool = False
    video_rate_hz: float = 5.0

    def validate(self) -> list[str]:
        errors = []
        if not self.half_length_s > 0:
            errors.append(f'half_length_s must be > 0 s, got {self.half_length_s}')
        if self.halves not in (1, 2):
            errors.append(f'halves must be 1 or 2, got {self.halves}')
        if self.opponents not in OPPONENT_STRATEGIES:
            errors.append(f'opponents must be one of {OPPONENT_STRATEGIES}, got {self.opponents!r}')
        if self.lighting not in LIGHTING_PROFILES:
            errors.append(f'lighting must be one of {LIGHTING_PROFILES}, got {self.lighting!r}')
        if self.rf_delay_mean_s < 0 or self.rf_delay_jitter_s < 0:
            errors.append('rf_delay_mean_s and rf_delay_jitter_s must be >= 0 s')
        for name in ('rf_broadcast_loss_ratio', 'rf_receiver_loss_ratio'):
            if not 0.0 <= getattr(self, name) < 1.0:
                errors.append(f'{name} must be in [0, 1), got {getattr(self, name)}')
        if self.motion_mode not in MOTION_MODES:
            errors.append(f'motion_mode must be one of {MOTION_MODES}, got {self.motion_mode!r}')
        if self.frame_age_mode not in FRAME_AGE_MODES:
            errors.append(f'frame_age_mode must be one of {FRAME_AGE_MODES}, '
                          f'got {self.frame_age_mode!r}')
        if not 0 <= self.look_ahead_cells <= 10:
            errors.append(f'look_ahead_cells must be in 0..10, got {self.look_ahead_cells}')
        if not self.startup_timeout_s > 0 or not self.video_rate_hz > 0:
            errors.append('startup_timeout_s and video_rate_hz must be > 0')
        return errors


@dataclass(frozen=True)
class NodeSpec:
    """One node process of the match."""

    key: str                 # unique label: 'sim', 'robot_2', ...
    package: str
    executable: str
    name: str                # node name (-r __node:=)
    namespace: str | None
    params: dict = field(default_factory=dict)

    @property
    def fully_qualified_name(self) -> str:
        return (self.namespace or '') + '/' + self.name


def load_config(path: Path) -> tuple[MatchSettings, dict]:
    """Settings and the raw node table from a match YAML file."""
    try:
        document = yaml.safe_load(Path(path).read_text()) or {}
    except (OSError, yaml.YAMLError) as error:
        raise MatchConfigError(f'{path}: {error}') from error
    return settings_with(MatchSettings(), document.get('match', {})), document.get('nodes', {})


def settings_with(settings: MatchSettings, overrides: dict) -> MatchSettings:
    """settings with the given keys replaced, type-checked and validated."""
    known = {f.name: f.type for f in dataclasses.fields(MatchSettings)}
    changes = {}
    for key, value in overrides.items():
        if value is None:
            continue
        if key not in known:
            raise MatchConfigError(f'unknown match setting {key!r} (known: {", ".join(known)})')
        default = getattr(MatchSettings(), key)
        try:
            changes[key] = type(default)(value)
        except (TypeError, ValueError) as error:
            raise MatchConfigError(f'match setting {key}: {error}') from error
    result = dataclasses.replace(settings, **changes)
    errors = result.validate()
    if errors:
        raise MatchConfigError('; '.join(errors))
    return result


def _settings_params(key: str, settings: MatchSettings) -> dict:
    """The node parameters that each match setting becomes."""
    by_node = {
        'referee': {'half_length_s': settings.half_length_s, 'halves': settings.halves},
        'opponents': {'strategy': settings.opponents},
        'camera': {'lighting_profile': settings.lighting},
        'rf': {'delay_mean_s': settings.rf_delay_mean_s,
               'delay_jitter_s': settings.rf_delay_jitter_s,
               'broadcast_loss_ratio': settings.rf_broadcast_loss_ratio,
               'receiver_loss_ratio': settings.rf_receiver_loss_ratio},
        'robot': {'path_integration': settings.path_integration,
                  'motion_mode': settings.motion_mode,
                  'look_ahead_cells': settings.look_ahead_cells,
                  'frame_age_mode': settings.frame_age_mode},
    }
    return dict(by_node.get(key, {}))


def build_node_specs(settings: MatchSettings, nodes: dict, run_id: str) -> list[NodeSpec]:
    """Every node process of the match, with its parameters."""
    specs = []
    for key, entry in nodes.items():
        try:
            package, executable = entry['package'], entry['executable']
        except (KeyError, TypeError) as error:
            raise MatchConfigError(f'nodes.{key}: needs package and executable') from error
        params = {'seed': settings.seed, 'hw_run_id': run_id}
        params.update(_settings_params(key, settings))
        params.update(entry.get('params') or {})
        count = int(entry.get('count', 1))
        if count == 1 and key != 'robot':
            specs.append(NodeSpec(key, package, executable, key, None, params))
            continue
        for robot_id in range(count):
            robot_params = dict(params, robot_id=robot_id,
                                role='goalkeeper' if robot_id == GOALKEEPER_ID else 'field')
            specs.append(NodeSpec(f'{key}_{robot_id}', package, executable, key,
                                  f'/{key}_{robot_id}', robot_params))
    return specs
