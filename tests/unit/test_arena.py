"""The arena (roboroos_arena): deterministic, the match's outputs, bad settings refused, no rclpy.

A match here is one short half (3 s of play after the kickoff placement), so each run costs a few
seconds of CPU.
"""
import json
import math
import subprocess
import sys

import pytest
from mcap.reader import make_reader

from roboroos_arena import cli
from roboroos_arena.config import ArenaSettings, arena_config
from roboroos_arena.engine import Arena
from roboroos_arena.vision_model import PROFILE_NOISE, VisionModel
from roboroos_bringup import video
from roboroos_bringup.match_config import (
    MatchConfig,
    MatchConfigError,
    default_config_path,
    load_config,
    with_overrides,
)
from roboroos_bringup.monitor import recorded_topics
from roboroos_bringup.recorder import message_type_name
from roboroos_bringup.report import write_report
from roboroos_common.vocabulary import RobotPose, Stage, Team
from roboroos_sim.capture_grid import Scene

SHORT = ['--half-length-s', '3', '--halves', '1', '--quiet']


def short_config(seed: int, vision: str = 'render'):
    match = with_overrides(load_config(default_config_path()),
                           {'seed': seed, 'half_length_s': 3.0, 'halves': 1})
    return arena_config(match, ArenaSettings(vision=vision))


def test_same_seed_gives_a_byte_identical_summary_and_trail(tmp_path):
    for run in ('a', 'b'):
        assert cli.main(SHORT + ['--seed', '5', '--out', str(tmp_path / run)]) == 0
    first = (tmp_path / 'a' / 'summary.json').read_bytes()
    assert first == (tmp_path / 'b' / 'summary.json').read_bytes()
    summary = json.loads(first)
    assert len(summary['ground_truth_sha256']) == 64
    assert summary['vision_frames'] > 50 and summary['packets_transmitted'] > 50


def test_different_seeds_give_different_matches():
    trails = {Arena(short_config(seed, vision='model')).run().trail_sha256 for seed in (1, 2)}
    assert len(trails) == 2


def test_the_match_plays_to_full_time_through_every_core():
    result = Arena(short_config(3, vision='model')).run()
    assert result.final_stage == Stage.FULL_TIME
    assert 4.0 < result.simulated_s < 15.0
    assert result.vision_frames >= 25 * 4 and result.packets_sent >= 25 * 4
    assert any('match start' in event for event in result.events)


def test_the_folder_holds_what_a_match_leaves_with_the_same_topics_and_types(tmp_path):
    assert cli.main(SHORT + ['--seed', '2', '--out', str(tmp_path)]) == 0
    for name in ('match.mcap', 'summary.md', 'summary.json', 'score.txt', 'trails.png',
                 'flood_fill.png', 'camera.mp4', 'arena.json'):
        assert (tmp_path / name).stat().st_size > 0, name
    frames = list(video.read_frames(tmp_path / 'camera.mp4'))     # every camera image, 25 Hz
    assert len(frames) == json.loads((tmp_path / 'summary.json').read_text())['camera_images']
    assert frames[0][1].shape == (434, 752, 3) and abs(frames[1][0] - frames[0][0] - 0.04) < 1e-3
    with open(tmp_path / 'match.mcap', 'rb') as stream:
        summary = make_reader(stream).get_summary()
    schemas = {schema.id: schema.name for schema in summary.schemas.values()}
    channels = {c.topic: schemas[c.schema_id] for c in summary.channels.values()
                if c.message_encoding == 'cdr'}
    expected = {topic: message_type_name(cls)
                for topic, (cls, _) in recorded_topics(5, record_images=False).items()}
    assert channels == expected
    scene_topics = {c.topic for c in summary.channels.values() if c.message_encoding != 'cdr'}
    assert scene_topics == {'/live/scene', '/live/grid', '/live/referee', '/live/rates'}
    counts = summary.statistics.channel_message_counts
    by_topic = {c.topic: counts.get(c.id, 0) for c in summary.channels.values()}
    assert by_topic['/vision/frame'] > 50 and by_topic['/robot_3/rf/packet'] > 50
    assert by_topic['/robot_1/status'] > 50 and by_topic['/sim/ground_truth'] > 100
    # the report, made from the messages the arena kept, is the one the MCAP read back gives
    back = tmp_path / 'read_back'
    back.mkdir()
    kept = json.loads((tmp_path / 'summary.json').read_text())
    title = (tmp_path / 'summary.md').read_text().splitlines()[0].removeprefix('# ')
    write_report(back, tmp_path / 'match.mcap', 5, {}, {}, [], None, None, kept['camera_images'],
                 title, extra={'ground_truth_sha256': kept['ground_truth_sha256']})
    assert json.loads((back / 'summary.json').read_text()) == kept
    for name in ('summary.md', 'trails.png', 'flood_fill.png', 'score.txt'):
        assert (back / name).read_bytes() == (tmp_path / name).read_bytes(), name


@pytest.mark.parametrize('flags, field', [
    (['--rf-delay-mean-s', 'inf'], 'delay_mean_s'),
    (['--camera-delay-s', '-0.01'], 'camera_delay_s'),
    (['--vision', 'dream'], 'vision'),
    (['--seed', '-1'], 'seed'),
])
def test_bad_settings_are_refused_before_anything_runs(flags, field, tmp_path, capsys):
    assert cli.main(SHORT + flags + ['--out', str(tmp_path / 'out')]) == 2
    assert field in capsys.readouterr().err
    assert not (tmp_path / 'out').exists()


def test_the_engine_runs_without_rclpy():
    code = ('import sys\n'
            'from roboroos_arena.config import ArenaSettings, arena_config\n'
            'from roboroos_arena.engine import Arena\n'
            'from roboroos_bringup.match_config import default_config_path, load_config, '
            'with_overrides\n'
            'match = with_overrides(load_config(default_config_path()), '
            "{'half_length_s': 1.0, 'halves': 1})\n"
            "Arena(arena_config(match, ArenaSettings(vision='model'))).run()\n"
            "assert 'rclpy' not in sys.modules, 'the engine imported rclpy'\n")
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            timeout=120)
    assert result.returncode == 0, result.stderr


def test_the_vision_model_needs_a_measured_lighting_profile():
    match = load_config(default_config_path())
    camera = dict(match.nodes['camera'], params={'lighting_profile': 'low', 'level_ratio': 0.3})
    overridden = MatchConfig(match.settings, dict(match.nodes, camera=camera))
    with pytest.raises(MatchConfigError, match='overrides its lighting profile'):
        arena_config(overridden, ArenaSettings(vision='model'))
    arena_config(overridden, ArenaSettings(vision='render'))   # the renderer draws any light


def test_the_vision_model_reports_the_measured_detection_and_noise():
    model = VisionModel(seed=3, lighting_profile='low_noisy')
    noise = PROFILE_NOISE['low_noisy']
    poses = tuple(RobotPose(team, i, 0.1 * i, -0.2 * i, 0.3) for team in Team for i in range(5))
    errors, detected, frames = [], 0, 4000
    for k in range(frames):
        result = model.observe(Scene(1.0 + 0.04 * k, poses, (0.5, 0.1)))
        assert result.frame_number == k + 1
        for estimate, pose in zip(result.robots[:5], poses[:5], strict=True):
            if estimate.valid:
                detected += 1
                errors.append(math.hypot(estimate.x_m - pose.x_m, estimate.y_m - pose.y_m))
    assert detected / (5 * frames) == pytest.approx(noise.detect_ours_ratio, abs=0.001)
    rms = math.sqrt(sum(e * e for e in errors) / len(errors))
    assert rms == pytest.approx(noise.position_rms_ours_m, rel=0.05)
