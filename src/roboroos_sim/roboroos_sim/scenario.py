"""Scenario files: where the robots and the ball start (YAML, no ROS).

A scenario names its robots by team ('ours' | 'theirs': Team.label) and id (0-4; 0 is each team's
goalkeeper) and gives each a field-frame pose (m, rad; a vocabulary.RobotPose once loaded); the
ball gets a position and optionally a velocity. Robots a scenario leaves out start at their
DEFAULT_POSES (a kickoff line-up). Shipped scenarios live in roboroos_sim/scenarios/*.yaml and are
loaded by name; any other file by path. The name
'random' gives random_scenario(seed): every robot somewhere in its own half, seeded.

    name: kickoff
    description: both teams in their halves, ball on the centre spot
    ball: {x_m: 0.0, y_m: 0.0, vx_mps: 0.0, vy_mps: 0.0}
    robots:
      - {team: ours, id: 0, x_m: -1.25, y_m: 0.0, heading_rad: 0.0}
"""
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
import yaml

from roboroos_common import field
from roboroos_common.vocabulary import RobotPose, Team


class ScenarioError(ValueError):
    """A scenario file that is missing, malformed or places something off the field."""


@dataclass(frozen=True)
class Scenario:
    """Start state of the world: all ten robots and the ball."""

    name: str
    description: str
    robots: tuple[RobotPose, ...]
    ball_x_m: float
    ball_y_m: float
    ball_vx_mps: float = 0.0
    ball_vy_mps: float = 0.0


def _default_poses() -> dict[tuple[Team, int], RobotPose]:
    ours = [(-1.25, 0.0), (-0.6, 0.35), (-0.6, -0.35), (-0.25, 0.15), (-0.25, -0.45)]
    poses = {}
    for robot_id, (x, y) in enumerate(ours):
        poses[(Team.OURS, robot_id)] = RobotPose(Team.OURS, robot_id, x, y, 0.0)
        poses[(Team.THEIRS, robot_id)] = RobotPose(Team.THEIRS, robot_id, -x, -y, math.pi)
    return poses


DEFAULT_POSES = _default_poses()


def _number(entry: dict, key: str, where: str, default: float | None = None) -> float:
    value = entry.get(key, default)
    if value is None:
        raise ScenarioError(f'{where}: missing {key}')
    try:
        number = float(value)
    except (TypeError, ValueError) as error:
        raise ScenarioError(f'{where}: {key}={value!r} is not a number') from error
    if not math.isfinite(number):
        raise ScenarioError(f'{where}: {key}={value!r} is not finite')
    return number


def parse_scenario(data: object, source: str = '<memory>') -> Scenario:
    """A Scenario from parsed YAML; robots left out take DEFAULT_POSES.

    Raises:
        ScenarioError: malformed entries, duplicates, or positions off the table.
    """
    if not isinstance(data, dict):
        raise ScenarioError(f'{source}: expected a mapping at the top level')
    poses = dict(DEFAULT_POSES)
    seen = set()
    for index, entry in enumerate(data.get('robots') or []):
        where = f'{source}: robots[{index}]'
        if not isinstance(entry, dict):
            raise ScenarioError(f'{where}: expected a mapping')
        try:
            team = Team.from_label(entry.get('team'))
        except ValueError:
            raise ScenarioError(f"{where}: team={entry.get('team')!r} must be 'ours' or "
                                "'theirs'") from None
        robot_id = entry.get('id')
        if not isinstance(robot_id, int) or not 0 <= robot_id < field.TEAM_SIZE:
            raise ScenarioError(f'{where}: id={robot_id!r} must be 0..{field.TEAM_SIZE - 1}')
        if (team, robot_id) in seen:
            raise ScenarioError(f'{where}: {team.label} {robot_id} placed twice')
        seen.add((team, robot_id))
        x_m, y_m = _number(entry, 'x_m', where), _number(entry, 'y_m', where)
        if not field.in_field(x_m, y_m):
            raise ScenarioError(f'{where}: ({x_m} m, {y_m} m) is off the table')
        poses[(team, robot_id)] = RobotPose(team, robot_id, x_m, y_m,
                                            _number(entry, 'heading_rad', where, 0.0))
    ball = data.get('ball') or {}
    if not isinstance(ball, dict):
        raise ScenarioError(f'{source}: ball: expected a mapping')
    ball_x, ball_y = _number(ball, 'x_m', f'{source}: ball', 0.0), \
        _number(ball, 'y_m', f'{source}: ball', 0.0)
    if not field.in_field(ball_x, ball_y):
        raise ScenarioError(f'{source}: ball ({ball_x} m, {ball_y} m) is off the table')
    return Scenario(
        name=str(data.get('name', Path(source).stem)),
        description=str(data.get('description', '')),
        robots=tuple(poses[key] for key in sorted(poses)),
        ball_x_m=ball_x, ball_y_m=ball_y,
        ball_vx_mps=_number(ball, 'vx_mps', f'{source}: ball', 0.0),
        ball_vy_mps=_number(ball, 'vy_mps', f'{source}: ball', 0.0))


RANDOM_NAME = 'random'
RANDOM_MIN_GAP_M = 0.25       # centre distance between any two robots (and robot to ball)
RANDOM_MARGIN_M = 0.12        # from the table edges


def random_scenario(seed: int) -> Scenario:
    """Robots at seeded random poses in their own halves, the ball near the centre line."""
    rng = np.random.default_rng(seed)
    half_l = field.HALF_LENGTH_M - RANDOM_MARGIN_M
    half_w = field.HALF_WIDTH_M - RANDOM_MARGIN_M
    ball = (float(rng.uniform(-0.2, 0.2)), float(rng.uniform(-half_w, half_w)))
    taken = [ball]
    robots = []
    for team in Team:
        sign = -1.0 if team == Team.OURS else 1.0
        for robot_id in range(field.TEAM_SIZE):
            for _ in range(1000):
                x = sign * float(rng.uniform(0.1, half_l))
                y = float(rng.uniform(-half_w, half_w))
                if all(math.hypot(x - a, y - b) >= RANDOM_MIN_GAP_M for a, b in taken):
                    break
            taken.append((x, y))
            robots.append(RobotPose(team, robot_id, x, y,
                                    float(rng.uniform(-math.pi, math.pi))))
    return Scenario(name=f'{RANDOM_NAME}_{seed}', description=f'random poses, seed {seed}',
                    robots=tuple(robots), ball_x_m=ball[0], ball_y_m=ball[1])


def list_scenarios() -> list[str]:
    """Names of the scenarios shipped with the package."""
    folder = resources.files('roboroos_sim') / 'scenarios'
    return sorted(item.name[:-5] for item in folder.iterdir() if item.name.endswith('.yaml'))


def load_scenario(name_or_path: str, seed: int = 0) -> Scenario:
    """A shipped scenario by name ('kickoff'), 'random' (uses seed), or a scenario file by path.

    Raises:
        ScenarioError: no such scenario, unreadable YAML, or invalid contents.
    """
    if name_or_path == RANDOM_NAME:
        return random_scenario(seed)
    if name_or_path.endswith(('.yaml', '.yml')) or '/' in name_or_path:
        path = Path(name_or_path)
        try:
            text = path.read_text()
        except OSError as error:
            raise ScenarioError(f'scenario file {path}: {error}') from error
        source = str(path)
    else:
        resource = resources.files('roboroos_sim') / 'scenarios' / f'{name_or_path}.yaml'
        if not resource.is_file():
            raise ScenarioError(f'no scenario named {name_or_path!r}; shipped: '
                                + ', '.join(list_scenarios()))
        text = resource.read_text()
        source = f'{name_or_path}.yaml'
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise ScenarioError(f'{source}: {error}') from error
    return parse_scenario(data, source)
