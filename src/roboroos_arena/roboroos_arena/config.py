"""What one arena match is: the match's own config (the same YAML and flags as scripts/match.py)
and the latencies the graph incurs for real, here explicit parameters (no ROS).

The nodes' settings come from the match config exactly as scripts/match.py gives them to the
processes: match_config.build_node_specs + validate_nodes, then each node's own parameter
dataclass (roboroos_*/parameters.py) built from them, so a value means the same in both engines
and a bad one is refused the same way, naming the node and the field.

Latencies (ArenaSettings), each from the event that starts it to the moment the next core gets
its input; every one a constant, so the arena is deterministic. In the graph they are the time
of real work and of DDS transport on a loaded machine; the defaults are calibrated from the
graph's measured latencies (docs/arena.md, "Timing model"):
    capture -> image at vision      camera_delay_s  (rendered when the ground-truth state after
                                                     the deadline arrives, then render + DDS)
    image -> frame at MAPS and RF   vision_delay_s  (tracking + DDS)
    frame -> command list at RF     maps_delay_s    (planning + DDS)
    packet sent -> robot callback   receive_delay_s (DDS to the robot process)
The RF channel's own seeded delay, jitter and losses are rf_node's parameters, as in the graph.

Team against team: arena_config(..., second_team=VARIANT_PARAMS) adds a second roboroos team
(teams.second_team_nodes: its own vision, MAPS, RF and five robots) in place of the scripted
opponents; it plays with the same latencies as ours, and our vision tracks it by its appearance
(teams.OUR_VISION).
"""
import dataclasses
import math
from dataclasses import dataclass

from roboroos_bringup import match_config
from roboroos_bringup.match_config import MatchConfig, MatchConfigError, setting
from roboroos_bringup.variants import with_variant
from roboroos_sim import camera_render

from .teams import OUR_VISION, TeamNodes, node_configs, second_team_nodes
from .vision_model import PROFILE_NOISE

VISION_MODES = ('render', 'model')


@dataclass(frozen=True)
class ArenaSettings:
    """The arena's own settings (scripts/arena.py flags of the same names)."""

    camera_delay_s: float = setting(0.024, 'capture to image at vision (s)')
    vision_delay_s: float = setting(0.005, 'image at vision to frame at MAPS and RF (s)')
    maps_delay_s: float = setting(0.002, 'frame at MAPS to command list at RF (s)')
    receive_delay_s: float = setting(0.001, 'packet sent to robot callback (s)')
    vision: str = setting('render', "'render': the camera renderer and the tracker; 'model': "
                                     'ground truth with the tracker\'s measured noise '
                                     '(vision_model.py)')
    time_limit_s: float = setting(0.0, 'stop after this much simulated time (s; 0: at full '
                                        'time, or 3x the playing time)')

    def validate(self) -> list[str]:
        errors = []
        for name in ('camera_delay_s', 'vision_delay_s', 'maps_delay_s', 'receive_delay_s',
                     'time_limit_s'):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0.0):
                errors.append(f'arena: {name} {value} must be finite and >= 0')
        if self.vision not in VISION_MODES:
            errors.append(f"arena: vision {self.vision!r} is not 'render' or 'model'")
        return errors


ARENA_FLAGS = tuple(dataclasses.fields(ArenaSettings))


@dataclass(frozen=True)
class NodeConfigs:
    """Each node's validated parameter dataclass, as its process would have built it.

    referee, opponents and maps may be None (an evaluation plays referee and MAPS itself, and a
    match without opponents has them stand); robots holds the robots the config starts, any ids.
    """

    sim: object
    camera: object
    vision: object
    rf: object
    robots: tuple
    referee: object = None
    opponents: object = None
    maps: object = None


@dataclass(frozen=True)
class ArenaConfig:
    """One arena match: the match config, the arena's settings and the nodes' configs."""

    match: MatchConfig
    settings: ArenaSettings
    nodes: NodeConfigs
    second_team: TeamNodes | None = None   # team against team: the other roboroos team

    @property
    def seed(self) -> int:
        return self.match.settings.seed

    @property
    def playing_s(self) -> float:
        referee = self.nodes.referee
        return referee.half_length_s * referee.halves if referee is not None else 0.0


def _model_errors(camera) -> list[str]:
    """The vision model knows the tracker's noise of the named lighting profiles only."""
    if camera.lighting_profile not in PROFILE_NOISE:
        return [f'arena: vision model: no measured tracker noise for lighting profile '
                f'{camera.lighting_profile!r} (known: {", ".join(PROFILE_NOISE)})']
    if camera.lighting() != camera_render.LIGHTING_PROFILES[camera.lighting_profile]:
        return ['arena: vision model: the camera overrides its lighting profile '
                '(level_ratio, gradient_ratio, flicker_ratio or noise_std); the model has '
                'measured noise for the profiles as they are only']
    return []


_REQUIRED = ('sim', 'camera', 'vision', 'rf')
_OPTIONAL = ('referee', 'opponents', 'maps')


def arena_config(match: MatchConfig, settings: ArenaSettings = ArenaSettings(),
                 specs: list | None = None, second_team: dict | None = None) -> ArenaConfig:
    """The arena's view of a match config (specs: the node specs to use, already validated;
    default: every node of the config, as scripts/match.py starts them).

    second_team: team against team, the second team's variant (node key -> parameters; {}:
        the match's own team nodes), which then replaces the scripted opponents.
    Raises:
        MatchConfigError: a node is missing, or a value is refused (node and field named).
    """
    errors = settings.validate()
    if errors:
        raise MatchConfigError('; '.join(errors))
    if second_team is not None and 'vision' in match.nodes:
        match = with_variant(match, {'vision': OUR_VISION})   # theirs wear roboroos_b
    if specs is None:
        specs = match_config.validate_nodes(match_config.build_node_specs(match,
                                                                          run_id='arena'))
    configs, robots = node_configs(specs)
    missing = [key for key in _REQUIRED if key not in configs] + ([] if robots else ['robot'])
    if missing:
        raise MatchConfigError(f'the arena needs the nodes {", ".join(missing)} in the config')
    if settings.vision == 'model':
        errors += _model_errors(configs['camera'])
    if errors:
        raise MatchConfigError('; '.join(errors))
    team = None
    if second_team is not None:
        team = second_team_nodes(match, second_team)
        configs.pop('opponents', None)      # the second team drives their robots
    return ArenaConfig(match, settings, NodeConfigs(
        robots=robots, **{key: configs.get(key) for key in _REQUIRED + _OPTIONAL}),
        team)
