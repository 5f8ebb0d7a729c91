"""The teams every study, match and tournament compares (no ROS): the paper's next to ours.

A variant is node parameters by node, under the node's own names (robot_node's, docs/robot.md,
and maps_node's, docs/maps_rf.md), as a match config's `nodes:` holds them: VARIANTS by name,
or a YAML file of the same shape,

    robot: {motion_mode: curve, look_ahead_cells: 2}
    maps: {kick_turn_max_rad: 0.8}

The evaluations' GraphOptions.params take it as it is; scripts/match.py, scripts/arena.py
(--variant) and the tournaments' pairings (roboroos_arena/tournament.py) set it over a match
config with with_variant, the one way a variant reaches a match.
"""
import math
from pathlib import Path

import yaml

from roboroos_bringup.match_config import MatchConfig, MatchConfigError

VARIANTS = {
    'paper': {'robot': {'motion_mode': 'paper', 'look_ahead_cells': 0,
                        'obstacle_prediction_s': 0.0, 'kick_aim_for_ball_motion': False,
                        'kick_aligned_tolerance_rad': math.radians(8.0),
                        'kick_stop_short': False, 'kick_stop_short_horizon_s': 0.0,
                        'progress_time_s': 0.0, 'prediction_arrival_speed_mps': 0.0,
                        'prediction_arrival_hold_now': False, 'keeper_stop_short': False},
              'maps': {'screen_depth_m': 0.0, 'screen_beside': False}},
    'improved': {'robot': {'motion_mode': 'curve', 'look_ahead_cells': 3,
                           'obstacle_prediction_s': 0.7, 'kick_aim_for_ball_motion': True,
                           'kick_aligned_tolerance_rad': math.radians(3.0),
                           # stopped short of robots moving into the kick too (docs/results.md,
                           # issue 15: hard contacts 1.25 -> 0.82 a match, goals the same)
                           'kick_stop_short': True, 'kick_stop_short_horizon_s': 0.6,
                           # backing off when pinned (docs/results.md, issue 15, "No progress:
                           # back off": the graph test's jam reached, matches the same)
                           'progress_time_s': 1.0,
                           # a mover drawn where we would meet it and where it is now
                           # (docs/results.md, issue 15, "A mover drawn where we meet it, and
                           # where it is": moving suite 0.69 -> 0.78, matches the same)
                           'prediction_arrival_speed_mps': 0.8,
                           'prediction_arrival_hold_now': True,
                           # the keeper stopped short of robots in its path (docs/results.md,
                           # issue 15, "The keeper that stops short": against the paper team
                           # hard contacts 2.67 -> 1.04 a match paired, 2.33 -> 1.60 in the
                           # tournament, where own goals rose 0.28 -> 0.40; chaser: neutral)
                           'keeper_stop_short': True},
                 # a field robot screening their keeper (docs/maps_rf.md, "Attack options";
                 # docs/results.md, issue 15: +0.38 goals a match against chaser, paired)
                 'maps': {'screen_depth_m': 0.14, 'screen_beside': True}},
}
VARIANT_SUFFIXES = ('.yaml', '.yml')
VARIANT_HELP = ("team variant set over the config file, under the flags: 'paper', 'improved' "
                "(roboroos_bringup/variants.py) or a YAML file of node parameters by node; "
                "default none (the config file's parameters)")


class VariantError(ValueError):
    """A variant that is neither known nor a readable YAML file of node parameters."""


def is_variant_name(name: str) -> bool:
    """A VARIANTS name or a YAML file name (whether the file is there is load_variant's job)."""
    return name in VARIANTS or Path(name).suffix in VARIANT_SUFFIXES


def load_variant(name: str) -> dict:
    """A variant's node parameters: VARIANTS[name], or the YAML file at the path name.

    Raises:
        VariantError: neither a known variant nor a readable YAML mapping of node key ->
            parameter mapping (the message names the variant).
    """
    if name in VARIANTS:
        return VARIANTS[name]
    path = Path(name)
    if path.suffix not in VARIANT_SUFFIXES:
        raise VariantError(f'variant {name!r} is not {", ".join(VARIANTS)} or a .yaml file')
    try:
        document = yaml.safe_load(path.read_text())
    except (OSError, yaml.YAMLError) as error:
        raise VariantError(f'variant {name}: {error}') from error
    if not isinstance(document, dict) or not all(
            isinstance(key, str) and isinstance(params, dict)
            for key, params in document.items()):
        raise VariantError(f'variant {name}: must map node keys to parameter mappings, as '
                           f'roboroos_bringup/variants.py does')
    return document


def with_variant(match: MatchConfig, variant: dict) -> MatchConfig:
    """match with each node's parameters of the variant set over the config file's.

    Raises:
        MatchConfigError: the variant names a node the match does not have.
    """
    nodes = {key: dict(entry) for key, entry in match.nodes.items()}
    for key, params in variant.items():
        if key not in nodes:
            raise MatchConfigError(f'variant: the match has no {key!r} node (known: '
                                   f'{", ".join(nodes)})')
        nodes[key]['params'] = dict(nodes[key].get('params') or {}, **params)
    return MatchConfig(match.settings, nodes)
