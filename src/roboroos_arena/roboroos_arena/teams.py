"""The second roboroos team's nodes (no ROS).

A variant is node parameters by node key, as roboroos_bringup.variants holds them and loads them
(VARIANTS, load_variant, with_variant: the one way a variant reaches a match). For team
against team (docs/arena.md, "Team against team") the second team runs the nodes a team runs
itself, TEAM_NODES, built from the same match config (its flags included) with the second
team's variant over them and the match seed replaced by second_team_seed(seed), so its RF
channel and its vision model draw their own numbers; the camera, the simulator and the referee
are the one the match has.

What each team wears is the arena's rule, not a variant's (docs/vision.md, "Team against
team"): the second team wears APPEARANCE_OF[Team.THEIRS] ('roboroos_b'), its tracker tracks that
as its own and ours as the opponents (SECOND_TEAM_VISION), and our tracker tracks it as the
opponents (OUR_VISION).
"""
import dataclasses
import hashlib
from dataclasses import dataclass, replace

from roboroos_bringup import match_config
from roboroos_bringup.match_config import MatchConfig, MatchConfigError
from roboroos_bringup.variants import with_variant
from roboroos_common import appearance
from roboroos_common.vocabulary import Team

TEAM_NODES = ('vision', 'maps', 'rf', 'robot')   # the nodes each team runs for itself
SEED_MODULUS = 2 ** 31                           # every node's seed parameter takes [0, 2^31)
# team against team: who wears what, and the vision parameters that follow from it
APPEARANCE_OF = {Team.OURS: appearance.ROBOROOS.name, Team.THEIRS: appearance.ROBOROOS_B.name}
OUR_VISION = {'opponent_appearance': APPEARANCE_OF[Team.THEIRS]}
SECOND_TEAM_VISION = {'team_appearance': APPEARANCE_OF[Team.THEIRS],
                      'opponent_appearance': APPEARANCE_OF[Team.OURS]}


def derived_seed(*parts) -> int:
    """A seed in [0, SEED_MODULUS) from the SHA-256 of parts joined by '/': the same on every
    machine and Python (hash() is salted per process) and unrelated to the seeds of other parts
    (a shifted seed would replay a neighbour's numbers)."""
    digest = hashlib.sha256('/'.join(str(part) for part in parts).encode()).digest()
    return int.from_bytes(digest[:8], 'big') % SEED_MODULUS


def second_team_seed(seed: int) -> int:
    """The second team's seed of a match seed, unrelated to the seeds of ours."""
    return derived_seed(seed, 'second team')


@dataclass(frozen=True)
class TeamNodes:
    """The node configs of one team's own stack, as its processes would build them."""

    vision: object
    maps: object
    rf: object
    robots: tuple
    seed: int          # the seed its nodes got (the vision model's too)


def second_team_nodes(match: MatchConfig, variant: dict) -> TeamNodes:
    """The second team's TEAM_NODES: the match's, the variant's parameters over them, seeded
    with second_team_seed.

    Raises:
        MatchConfigError: the match lacks a team node, the variant names a shared node, or a
            value is refused (prefixed 'second team: ', the node and field named).
    """
    missing = [key for key in TEAM_NODES if key not in match.nodes]
    if missing:
        raise MatchConfigError(f'second team: the match has no {", ".join(missing)} node')
    shared = sorted(set(variant) - set(TEAM_NODES))
    if shared:
        raise MatchConfigError(f'second team: variant node(s) {", ".join(shared)}: shared by '
                               f'both teams; a team variant sets {", ".join(TEAM_NODES)} only')
    worn = sorted(set(variant.get('vision', {})) & set(SECOND_TEAM_VISION))
    if worn:
        raise MatchConfigError(f'second team: variant vision {", ".join(worn)}: what each team '
                               f'wears is the arena\'s (docs/arena.md, "Team against team")')
    seed = second_team_seed(match.settings.seed)
    team = MatchConfig(replace(match.settings, seed=seed),
                       {key: match.nodes[key] for key in TEAM_NODES})
    try:
        specs = match_config.validate_nodes(match_config.build_node_specs(
            with_variant(with_variant(team, variant), {'vision': SECOND_TEAM_VISION}),
            run_id='arena_second_team'))
    except MatchConfigError as error:
        raise MatchConfigError(f'second team: {error}') from error
    configs, robots = node_configs(specs)
    return TeamNodes(configs['vision'], configs['maps'], configs['rf'], robots, seed)


def node_configs(specs: list[match_config.NodeSpec]) -> tuple[dict, tuple]:
    """Validated node specs' parameter dataclasses: (node key -> config, the robots' configs
    in id order)."""
    configs, robots = {}, []
    for spec in specs:
        built = build_config(spec)
        if spec.executable == 'robot_node':
            robots.append(built)
        else:
            configs[spec.key] = built
    return configs, tuple(sorted(robots, key=lambda robot: robot.robot_id))


def build_config(spec: match_config.NodeSpec):
    """A validated node spec's parameter dataclass (the parameters it declares)."""
    config_class = match_config.config_type(spec.package, spec.executable)
    names = {f.name for f in dataclasses.fields(config_class)}
    return config_class(**{k: v for k, v in spec.params.items() if k in names})
