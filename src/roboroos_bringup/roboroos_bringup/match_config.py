"""Match configuration: the YAML file, command-line overrides, and the node list they give.

A match config has `match:` settings of the run itself (seed, start-up timeout, what to record) and
`nodes:` (package, executable, `params` in the node's own parameter names, and `count` for the
robot nodes). Each node's parameter dataclass is the one source of its defaults and of what a
valid value is: validate_nodes() builds that dataclass from the defaults and the match's
parameters and calls its validate(), so a bad value is refused, naming the node and the field,
before any process starts. FLAGS maps each command-line setting of scripts/match.py to the node
parameter it sets, so one flag reaches every node it concerns under the node's own name.
"""
import argparse
import dataclasses
import importlib
import math
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import yaml

from roboroos_common.field import GOALKEEPER_ID

GRID_ROBOT_ID = 1   # the robot whose occupancy grid a match records (the Figure 4 plot)
COMMON_PARAMS = ('seed', 'hw_run_id')   # given to every node that declares them


class MatchConfigError(ValueError):
    """The match config or an override is invalid; the message names the key."""


def setting(default, help_text: str):
    """A settings dataclass field whose help text is its command-line flag's."""
    return field(default=default, metadata={'help': help_text})


def flag_option(name: str) -> str:
    """'--half-length-s' of 'half_length_s'."""
    return '--' + name.replace('_', '-')


def add_flag(group, name: str, kind: type, help_text: str, default=None) -> None:
    """--<name> on an argparse group, unset (None) by default: --x/--no-x for a bool.

    default: the value that holds when the flag is not given, shown in the help.
    """
    text = help_text.replace('%', '%%') + ('' if default is None else f'; default {default}')
    if kind is bool:
        group.add_argument(flag_option(name), dest=name, action=argparse.BooleanOptionalAction,
                           default=None, help=text)
    else:
        group.add_argument(flag_option(name), dest=name, type=kind, default=None, help=text)


def flag_defaults(config: 'MatchConfig') -> dict:
    """FLAGS name -> the value a match of config has when the flag is not given."""
    return {flag.name: (getattr(config.settings, flag.name) if flag.node is None
                        else config.param(flag.node, flag.param))
            for flag in FLAGS if flag.node is None or flag.node in config.nodes}


def name_the_flags(message: str, arena_names: tuple[str, ...] = ()) -> str:
    """A MatchConfigError's message with each error led by the flag that sets its field, and the
    robots' identical errors given once ('robot_0..4: ...').

    The errors are '; '-joined, each 'node_key: field ...' (validate_nodes), 'field ...'
    (MatchSettings.validate), 'match setting field: ...' (with_overrides) or 'arena: field ...'
    (the arena's own settings, arena_names).
    """
    errors = message.split('; ')
    robot_keys = {}                      # error text -> the robots that have it
    for error in errors:
        key, _, text = error.partition(': ')
        if re.fullmatch(r'robot_\d+', key):
            robot_keys.setdefault(text, []).append(key)
    lines = []
    for error in errors:
        key, _, text = error.partition(': ')
        keys = robot_keys.get(text, [])
        if key in keys[1:]:
            continue
        if len(keys) > 1:
            error = f'{keys[0]}..{keys[-1].removeprefix("robot_")}: {text}'
        option = _option_of(error, arena_names)
        lines.append(error if option is None else f'{option}: {error}')
    return '; '.join(lines)


def _option_of(error: str, arena_names: tuple[str, ...]) -> str | None:
    """The flag whose field one error is about, or None."""
    match = re.match(r'(match setting )?(?:([\w.]+): )?(\w+)', error)
    setting, key, field_name = match.groups()
    node = 'robot' if key and key.startswith('robot_') else key
    if setting:
        return flag_option(key or field_name) if (key or field_name) in FLAGS_BY_NAME else None
    if key == 'arena':
        return flag_option(field_name) if field_name in arena_names else None
    flag = next((f for f in FLAGS if (f.node, f.param or f.name) == (node, field_name)), None)
    return None if flag is None else flag_option(flag.name)


@dataclass(frozen=True)
class MatchSettings:
    """Settings of the run itself, not of any node."""

    seed: int = setting(1, 'given to every node that has a seed parameter (integer >= 0, no '
                           'unit)')
    startup_timeout_s: float = setting(60.0, 'the graph must be up by then, or the match exits '
                                              '2 (s, > 0)')
    record_images: bool = setting(False, 'camera images in the MCAP file (6 MB/s)')
    record_scene: bool = setting(True, "the Foxglove scene channels (/live/*) in the MCAP, "
                                       "10 Hz (docs/foxglove.md)")
    video_rate_hz: float = setting(25.0, 'camera frames a second in camera.mp4, at most the '
                                          "camera's 25 (Hz, > 0)")

    def validate(self) -> list[str]:
        errors = []
        if self.seed < 0:
            errors.append(f'seed must be >= 0, got {self.seed}')
        for name in ('startup_timeout_s', 'video_rate_hz'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                errors.append(f'{name} must be finite and > 0, got {value}')
        return errors


@dataclass(frozen=True)
class Flag:
    """A command-line setting of scripts/match.py and the node parameter it sets."""

    name: str            # --half-length-s is 'half_length_s'
    node: str | None     # key under `nodes:`; None for a MatchSettings field
    param: str | None    # that node's parameter
    kind: type
    help: str


FLAGS = tuple(Flag(f.name, None, None, type(f.default), f.metadata['help'])
              for f in dataclasses.fields(MatchSettings)) + (
    Flag('half_length_s', 'referee', 'half_length_s', float, 'playing time per half (s, > 0)'),
    Flag('halves', 'referee', 'halves', int, 'number of halves (count, >= 1)'),
    Flag('opponents', 'opponents', 'strategy', str, "their strategy: 'static', 'wander' or "
         "'chaser'"),
    Flag('rf_delay_mean_s', 'rf', 'delay_mean_s', float,
         'mean RF delay, command list in to packet out (s, >= 0)'),
    Flag('rf_delay_jitter_s', 'rf', 'delay_jitter_s', float,
         'standard deviation of the RF delay (s, >= 0)'),
    Flag('rf_broadcast_loss_ratio', 'rf', 'broadcast_loss_ratio', float,
         'share of packets no robot receives (ratio, 0..1)'),
    Flag('rf_receiver_loss_ratio', 'rf', 'receiver_loss_ratio', float,
         'share of packets each robot misses on its own (ratio, 0..1)'),
    Flag('lighting', 'camera', 'lighting_profile', str,
         "camera lighting: 'nominal', 'low', 'bright', 'gradient' or 'flicker'"),
    Flag('path_integration', 'robot', 'path_integration', bool,
         'robots move the vision pose forward over the frame age (paper 3.3)'),
    Flag('motion_mode', 'robot', 'motion_mode', str,
         "robots: 'paper' (Traverse/Align) or 'curve' (docs/robot.md)"),
    Flag('look_ahead_cells', 'robot', 'look_ahead_cells', int,
         "robots steer at the farthest clear of this many descent cells (cells, 0..10; 0: the "
         "paper's next cell)"),
    Flag('frame_age_mode', 'robot', 'frame_age_mode', str,
         "robots: 'packet' (the packet's frame age, paper) or 'estimated' on board"),
)
FLAGS_BY_NAME = {flag.name: flag for flag in FLAGS}

# Each node executable's parameter dataclass (its package's ROS-free parameters module).
_CONFIG_TYPES = {
    ('roboroos_sim', 'sim_node'): 'roboroos_sim.parameters:SimConfig',
    ('roboroos_sim', 'camera_node'): 'roboroos_sim.parameters:CameraConfig',
    ('roboroos_sim', 'referee_node'): 'roboroos_sim.parameters:RefereeNodeConfig',
    ('roboroos_sim', 'opponents_node'): 'roboroos_sim.parameters:OpponentsNodeConfig',
    ('roboroos_vision', 'vision_node'): 'roboroos_vision.parameters:VisionNodeConfig',
    ('roboroos_maps', 'maps_node'): 'roboroos_maps.parameters:MapsNodeConfig',
    ('roboroos_maps', 'rf_node'): 'roboroos_maps.parameters:RfNodeConfig',
    ('roboroos_robot', 'robot_node'): 'roboroos_robot.parameters:RobotConfig',
}


@dataclass(frozen=True)
class MatchConfig:
    """The run's settings and the node table (key -> package, executable, params, count)."""

    settings: MatchSettings
    nodes: dict

    def param(self, node: str, name: str):
        """A node parameter as the match sets it, else the node's own default."""
        params = self.nodes.get(node, {}).get('params') or {}
        if name in params:
            return params[name]
        entry = self.nodes.get(node, {})
        return getattr(config_type(entry['package'], entry['executable'])(), name)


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


def default_config_path() -> Path:
    """The match config of `make match` (src/roboroos_bringup/config/match.yaml)."""
    return Path(str(resources.files('roboroos_bringup'))).parent / 'config' / 'match.yaml'


def config_type(package: str, executable: str) -> type:
    """The parameter dataclass of a node executable.

    Raises:
        MatchConfigError: the executable is not one of the project's nodes.
    """
    try:
        module_name, class_name = _CONFIG_TYPES[(package, executable)].split(':')
    except KeyError as error:
        raise MatchConfigError(f'{package}/{executable} is not a roboroos node') from error
    return getattr(importlib.import_module(module_name), class_name)


def load_config(path: Path) -> MatchConfig:
    """The config of a match YAML file (not yet validated against the nodes)."""
    try:
        document = yaml.safe_load(Path(path).read_text()) or {}
    except (OSError, yaml.YAMLError) as error:
        raise MatchConfigError(f'{path}: {error}') from error
    nodes = document.get('nodes', {})
    if not isinstance(nodes, dict):
        raise MatchConfigError(f'{path}: nodes must be a mapping of node keys')
    return with_overrides(MatchConfig(MatchSettings(), nodes), document.get('match', {}))


def with_overrides(config: MatchConfig, overrides: dict) -> MatchConfig:
    """config with match settings and FLAGS set by name (None values are skipped)."""
    changes, nodes = {}, {key: dict(entry) for key, entry in config.nodes.items()}
    for key, value in overrides.items():
        if value is None:
            continue
        if key not in FLAGS_BY_NAME:
            raise MatchConfigError(f'unknown match setting {key!r} (known: '
                                   f'{", ".join(FLAGS_BY_NAME)})')
        flag = FLAGS_BY_NAME[key]
        try:
            value = _coerce(flag.kind, value)
        except (TypeError, ValueError) as error:
            raise MatchConfigError(f'match setting {key}: {error}') from error
        if flag.node is None:
            changes[key] = value
            continue
        if flag.node not in nodes:
            raise MatchConfigError(f'match setting {key}: the match has no {flag.node!r} node')
        nodes[flag.node]['params'] = dict(nodes[flag.node].get('params') or {},
                                          **{flag.param: value})
    settings = dataclasses.replace(config.settings, **changes)
    errors = settings.validate()
    if errors:
        raise MatchConfigError('; '.join(errors))
    return MatchConfig(settings, nodes)


def _coerce(kind: type, value):
    if kind is bool and not isinstance(value, bool):
        raise TypeError(f'{value!r} is not true or false')
    if kind in (int, float) and isinstance(value, bool):
        raise TypeError(f'{value!r} is not a number')
    if kind is int and isinstance(value, float) and not value.is_integer():
        raise ValueError(f'{value!r} is not a whole number')
    return kind(value)


def build_node_specs(config: MatchConfig, run_id: str) -> list[NodeSpec]:
    """Every node process of the match, with its parameters (validated by validate_nodes)."""
    specs = []
    for key, entry in config.nodes.items():
        try:
            package, executable = entry['package'], entry['executable']
        except (KeyError, TypeError) as error:
            raise MatchConfigError(f'nodes.{key}: needs package and executable') from error
        params = {'seed': config.settings.seed, 'hw_run_id': run_id}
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


def validate_nodes(specs: list[NodeSpec]) -> list[NodeSpec]:
    """The specs with the parameters each node declares, after its own validate() accepted them.

    Every node gets COMMON_PARAMS only if it declares them; any other name it does not declare,
    a value of the wrong type, or a value its validate() refuses is an error naming the node.

    Raises:
        MatchConfigError: every error found, one per node and field.
    """
    errors, checked = [], []
    for spec in specs:
        config_class = config_type(spec.package, spec.executable)
        fields = {f.name: f for f in dataclasses.fields(config_class)}
        unknown = sorted(set(spec.params) - set(fields) - set(COMMON_PARAMS))
        if unknown:
            errors.append(f'{spec.key}: unknown parameter(s) {", ".join(unknown)}')
            continue
        params, defaults = {}, config_class()
        try:
            for name, value in spec.params.items():
                if name in fields:
                    default = getattr(defaults, name)
                    params[name] = (_coerce(type(default), value)
                                    if isinstance(default, bool | int | float | str) else value)
        except (TypeError, ValueError) as error:
            errors.append(f'{spec.key}: {name}: {error}')
            continue
        errors += [f'{spec.key}: {error}' for error in config_class(**params).validate()]
        checked.append(dataclasses.replace(spec, params=params))
    if errors:
        raise MatchConfigError('; '.join(errors))
    return checked
