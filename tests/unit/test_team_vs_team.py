"""Team against team (roboroos_arena/mirror.py, teams.py, engine.TeamStack): the second team's
view is the world turned by pi, its robots stand in its view where ours stand, it drives theirs
through their hardware blocks, a match is deterministic, and the tournament pairs variants.

Matches here are 2 x 5 s with the vision model (about 5 s of CPU each: two teams of cores).
"""
import dataclasses
import json
import math

import pytest

from roboroos_arena import cli, mirror, tournament
from roboroos_arena.config import ArenaSettings, arena_config
from roboroos_arena.engine import Arena
from roboroos_arena.teams import second_team_nodes, second_team_seed
from roboroos_bringup.match_config import (
    MatchConfigError,
    default_config_path,
    load_config,
    with_overrides,
)
from roboroos_bringup.variants import VARIANTS, with_variant
from roboroos_common import field, kickoff, stamps, topics
from roboroos_common.vocabulary import RobotPose, Side, Stage, Team
from roboroos_sim import opponent_conversions
from roboroos_sim.capture_grid import Scene
from roboroos_sim.referee import RefereeState
from roboroos_vision.tracker import BallEstimate, FrameResult, RobotEstimate, TrackEvent

SHORT = ['--half-length-s', '5', '--halves', '2', '--vision', 'model', '--quiet']


def team_config(seed: int, ours: str = 'paper', theirs: str = 'paper', vision: str = 'model'):
    match = with_overrides(load_config(default_config_path()),
                           {'seed': seed, 'half_length_s': 5.0, 'halves': 2})
    return arena_config(with_variant(match, VARIANTS[ours]), ArenaSettings(vision=vision),
                        second_team=VARIANTS[theirs])


# --- the turn -------------------------------------------------------------------------------
def test_the_turn_is_an_involution_of_poses_frames_and_referee_states():
    pose = RobotPose(Team.OURS, 2, 0.3, -0.4, 2.9)
    turned = mirror.pose(pose)
    assert (turned.team, turned.robot_id) == (Team.THEIRS, 3)
    assert (turned.x_m, turned.y_m) == (-0.3, 0.4)
    assert turned.heading_rad == pytest.approx(2.9 - math.pi)
    back = mirror.pose(turned)
    assert (back.team, back.robot_id, back.x_m, back.y_m) == (Team.OURS, 2, 0.3, -0.4)
    assert back.heading_rad == pytest.approx(2.9)

    robots = tuple(RobotEstimate(team, i, 0.1 * i, 0.2, 0.5 * i, 1.0, i != 3)
                   for team in Team for i in range(field.TEAM_SIZE))
    frame = FrameResult(7, 1.5, robots, BallEstimate(0.4, -0.1, 1.0, 0.5, 1.0, True),
                        (TrackEvent('SUSPECTED_SWAP', Team.OURS, (2, 4), 'close'),), 1.0)
    turned_frame = mirror.frame_result(frame)
    assert [(r.team, r.robot_id) for r in turned_frame.robots] == \
        [(r.team, r.robot_id) for r in robots]                    # ours 0..4, then theirs
    # the tracker names its own robots ours already, in the world's frame and ids
    ours_3 = turned_frame.robots[3]                               # its world id 2
    assert (ours_3.x_m, ours_3.y_m, ours_3.valid) == (-0.2, -0.2, True)
    assert turned_frame.ball == BallEstimate(-0.4, 0.1, -1.0, -0.5, 1.0, True)
    assert turned_frame.events[0].team == Team.OURS and turned_frame.events[0].ids == (3, 4)
    twice = mirror.frame_result(turned_frame)
    assert [(r.team, r.robot_id, r.valid) for r in twice.robots] == \
        [(r.team, r.robot_id, r.valid) for r in robots]
    assert all(a.x_m == pytest.approx(b.x_m) and a.heading_rad == pytest.approx(b.heading_rad)
               for a, b in zip(twice.robots, robots, strict=True))

    state = RefereeState(stage=Stage.KICKOFF, score_ours=2, score_theirs=1,
                         kickoff_side=Side.OURS)
    msg = opponent_conversions.referee_to_msg(state, stamps.time_msg(0))
    heard = mirror.referee_msg(msg)
    assert (heard.score_ours, heard.score_theirs, heard.kickoff_side) == (1, 2, Side.THEIRS)
    assert (msg.score_ours, msg.kickoff_side) == (2, Side.OURS)       # the world's is kept
    assert mirror.referee_msg(heard).kickoff_side == Side.OURS


@pytest.mark.parametrize('kicking', [None, Team.OURS, Team.THEIRS])
def test_after_a_kickoff_placement_the_second_team_stands_where_ours_stands(kicking):
    """The referee places theirs by the formation; turned, each second-team robot k is on our
    robot k's place (the kicking side swapped), so a tracker naming by formation is right."""
    placed = kickoff.kickoff_formation(kicking)
    heard_kicking = None if kicking is None else mirror.other_team(kicking)
    ours_there = {p.robot_id: p for p in kickoff.kickoff_formation(heard_kicking)
                  if p.team == Team.OURS}
    seen = [mirror.pose(p) for p in placed if p.team == Team.THEIRS]
    assert {p.team for p in seen} == {Team.OURS}
    for pose in seen:
        place = ours_there[pose.robot_id]
        assert math.hypot(pose.x_m - place.x_m, pose.y_m - place.y_m) < 1e-12
        if pose.robot_id != field.GOALKEEPER_ID:   # keepers face along the line, either way
            assert abs(field.wrap_angle(pose.heading_rad - place.heading_rad)) < 1e-12


def test_the_second_teams_vision_model_sees_the_turned_scene():
    poses = tuple(RobotPose(team, i, 0.2 * i - 0.5, 0.1 * i, 0.3)
                  for team in Team for i in range(field.TEAM_SIZE))
    turned = mirror.scene(Scene(2.0, poses, (0.5, -0.25)))
    assert turned.ball_xy_m == (-0.5, 0.25) and turned.stamp_s == 2.0
    by_key = {(p.team, p.robot_id): p for p in turned.robots}
    world_theirs_2 = poses[field.TEAM_SIZE + 2]
    mine_3 = by_key[(Team.OURS, 3)]             # the world's theirs 2 is its own robot 3
    assert (mine_3.x_m, mine_3.y_m) == (-world_theirs_2.x_m, -world_theirs_2.y_m)


# --- the second team's nodes ----------------------------------------------------------------
def test_the_second_team_gets_its_variant_and_its_own_seed_and_shares_nothing_else():
    config = team_config(4, ours='paper', theirs='improved')
    second = config.second_team
    assert second.seed == second_team_seed(4) != 4
    assert second.rf.seed == second.seed and config.nodes.rf.seed == 4
    assert [r.robot_id for r in second.robots] == list(range(field.TEAM_SIZE))
    assert {r.motion_mode for r in second.robots} == {'curve'}
    assert {r.motion_mode for r in config.nodes.robots} == {'paper'}
    assert config.nodes.opponents is None          # no scripted opponents with a second team
    assert (config.nodes.vision.team_appearance, config.nodes.vision.opponent_appearance) == \
        ('roboroos', 'roboroos_b')
    assert (second.vision.team_appearance, second.vision.opponent_appearance) == \
        ('roboroos_b', 'roboroos')
    match = load_config(default_config_path())
    with pytest.raises(MatchConfigError, match="variant node.*camera.*shared"):
        second_team_nodes(match, {'camera': {'lighting_profile': 'low'}})
    with pytest.raises(MatchConfigError, match='second team: robot_0: .*look_ahead_cells'):
        second_team_nodes(match, {'robot': {'look_ahead_cells': -1}})
    with pytest.raises(MatchConfigError, match='team_appearance: what each team wears'):
        second_team_nodes(match, {'vision': {'team_appearance': 'roboroos'}})


# --- matches --------------------------------------------------------------------------------
def at_the_first_kickoff(vision: str) -> Arena:
    """A team against team match 0.3 s into its first KICKOFF: both teams' frames show the
    robots as the referee placed them."""
    arena = Arena(team_config(6, vision=vision))
    assert arena.run_until(lambda: arena.referee.state.stage == Stage.KICKOFF, 10.0)
    arena.run_until(lambda: False, 0.3)
    return arena


@pytest.mark.parametrize('vision', ['model', 'render'])
def test_the_second_teams_frames_show_the_world_turned(vision):
    arena = at_the_first_kickoff(vision)
    world = {(r.team, r.robot_id): r for r in arena.world.snapshot().robots}
    for team in arena.teams:
        frame = team.latest_vision
        assert sum(seen.valid for seen in frame.robots) == 2 * field.TEAM_SIZE
        for seen in frame.robots:
            pose = RobotPose(Team(seen.team), seen.id, seen.x, seen.y, seen.heading)
            actual = mirror.pose(pose) if team is arena.second_team else pose
            robot = world[(actual.team, actual.robot_id)]
            # the frame is ~0.06 s old and the kickoff's robots move slowly (some turn at up to
            # 6 rad/s); robots 2 and 3 are 0.8 m apart, a heading not turned is pi off
            assert math.hypot(actual.x_m - robot.x_m, actual.y_m - robot.y_m) < 0.1, seen
            assert abs(field.wrap_angle(actual.heading_rad - robot.heading_rad)) < 1.0, seen


def test_the_second_team_drives_theirs():
    arena = Arena(team_config(6))
    assert arena.opponents is None
    start = {(p.team, p.robot_id): (p.x_m, p.y_m) for p in arena.world.snapshot().robots}
    assert arena.run().final_stage == Stage.FULL_TIME
    assert all(count > 50 for count in arena.second_team.rf.delivered)
    assert arena.second_team.vision_frames == arena.ours.vision_frames > 100
    end = {(p.team, p.robot_id): (p.x_m, p.y_m) for p in arena.world.snapshot().robots}
    moved = [math.dist(start[key], end[key]) for key in start if key[0] == Team.THEIRS]
    assert all(distance > 0.05 for distance in moved), moved


def test_a_team_against_team_match_is_byte_identical_for_the_same_seed(tmp_path):
    for run in ('a', 'b'):
        assert cli.main(SHORT + ['--opponent-team', 'paper', '--seed', '3',
                                 '--out', str(tmp_path / run)]) == 0
    first = (tmp_path / 'a' / 'summary.json').read_bytes()
    assert first == (tmp_path / 'b' / 'summary.json').read_bytes()
    summary = json.loads(first)
    assert len(summary['ground_truth_sha256']) == 64
    assert 'a second roboroos team' in (tmp_path / 'a' / 'summary.md').read_text()


def driven_m(config) -> list[float]:
    """Metres each team's robots drove in a match (ground truth at 50 Hz), ours first."""
    frames = []
    Arena(config, lambda topic, msg, t: frames.append(msg) if topic == topics.GROUND_TRUTH
          else None).run()
    driven, last = [0.0, 0.0], {}
    for frame in frames:
        for robot in frame.robots:
            key = (robot.team, robot.id)
            if key in last:
                driven[robot.team] += math.dist(last[key], (robot.x, robot.y))
            last[key] = (robot.x, robot.y)
    return driven


def test_paper_against_paper_is_roughly_symmetric():
    """The same variant on both sides drives about as much on each (not exactly: the sides'
    channels and vision noise draw different numbers, and ours kicks off first)."""
    ours, theirs = driven_m(team_config(2, 'paper', 'paper'))
    assert ours > 2.0 and theirs > 2.0
    assert 0.67 < ours / theirs < 1.5, (ours, theirs)


# --- the tournament -------------------------------------------------------------------------
def test_a_pairing_against_a_variant_is_team_against_team(tmp_path):
    pairing = tournament.parse_pairing('improved:paper')
    assert pairing.team_against_team and pairing.opponent == 'paper'
    assert not tournament.parse_pairing('improved:chaser').team_against_team
    mine = tmp_path / 'a:b.yaml'
    mine.write_text('robot: {look_ahead_cells: 2}\n')
    assert tournament.parse_pairing(f'{mine}:paper') == tournament.Pairing(str(mine), 'paper')
    assert tournament.parse_pairing(f'paper:{mine}') == tournament.Pairing('paper', str(mine))
    with pytest.raises(tournament.TournamentError, match='ambiguous'):
        tournament.parse_pairing('x.yaml:y.yaml:z.yaml')
    with pytest.raises(tournament.TournamentError, match="opponent 'papr'"):
        tournament.parse_pairing('improved:papr')
    with pytest.raises(tournament.TournamentError, match="variant 'chaser'"):
        tournament.parse_pairing('chaser:paper')

    settings = tournament.TournamentSettings((pairing,), 1, 5.0, 2, vision='model')
    spec = tournament.match_specs(settings)[0]
    assert spec.opponent_params == VARIANTS['paper']
    assert spec.identity()['opponent_params'] == json.loads(json.dumps(VARIANTS['paper']))
    config = tournament.spec_config(spec)
    assert config.nodes.opponents is None
    assert {r.motion_mode for r in config.second_team.robots} == {'paper'}
    assert {r.motion_mode for r in config.nodes.robots} == {'curve'}
    row = tournament.run_match(spec)
    assert row['status'] == 'ok', row.get('traceback')
    assert row['opponent'] == 'paper' and len(row['ground_truth_sha256']) == 64
    again = tournament.run_match(dataclasses.replace(spec))
    assert {k: v for k, v in again.items() if k not in tournament.MACHINE_FIELDS} == \
        {k: v for k, v in row.items() if k not in tournament.MACHINE_FIELDS}
    (line,) = tournament.aggregate([spec], [row], seed=1)
    assert (line.pairing, line.played) == ('improved:paper', 1)
    assert line.goals_for.mean == row['goals_for']            # the table is from our side
