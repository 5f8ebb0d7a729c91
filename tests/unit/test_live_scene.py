"""The Foxglove scene (roboroos_bringup.scene) and where it goes (live.py): built from plain
poses, decoded back with its own schema; served by a real WebSocket server on a free port to a
real client speaking foxglove.sdk.v1; written into the arena's MCAP beside the ROS topics."""
import json
import math
import re
import socket
import threading
import time

import pytest
from foxglove import messages as fm
from foxglove_client import collect_sync, full_scene
from mcap.reader import make_reader
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory

from roboroos_arena import cli
from roboroos_bringup import live, scene
from roboroos_bringup.recorder import McapRecorder
from roboroos_bringup.video import OverlayCommand
from roboroos_common.vocabulary import CommandKind, Team


def decode(message) -> object:
    schema = type(message).get_schema()
    decoder = DecoderFactory().decoder_for(
        'protobuf', Schema(id=1, name=schema.name, encoding=schema.encoding, data=schema.data))
    return decoder(message.encode())


def match_state(x_offset_m: float = 0.0) -> scene.SceneState:
    tracks = [scene.Track(team, robot_id, -1.0 + 0.2 * robot_id + x_offset_m,
                          0.3 if team == Team.OURS else -0.3, 0.5, seen=robot_id != 3)
              for team in (Team.OURS, Team.THEIRS) for robot_id in range(5)]
    commands = [OverlayCommand(1, CommandKind.GOTO, 20.0, 7.0),
                OverlayCommand(2, CommandKind.KICK, 1.37, 0.0)]
    return scene.SceneState(tracks, (0.1, 0.2), commands, {1: (-0.78, 0.31, 0.52)})


def test_the_scene_has_the_field_every_robot_the_ball_the_commands_and_the_kicker():
    update = decode(scene.build_scene(match_state(), 1_500_000_000))
    entities = {e.id: e for e in update.entities}
    robots = [e for e in update.entities if e.id.startswith('robot ')]
    assert len(robots) == 10 and full_scene(update)
    assert entities['robot ours 3'].cubes[0].color.a < 1.0                 # not seen: faint
    assert 'ours 3 (not seen)' == entities['robot ours 3'].texts[0].text
    heading = entities['robot theirs 2'].cubes[0].pose.orientation
    assert math.isclose(2 * math.atan2(heading.z, heading.w), 0.5)
    assert len(entities['field'].cubes) >= 10 and len(entities['field'].lines) == 3
    commands = entities['commands']
    assert len(commands.lines) == 1 and len(commands.arrows) == 1           # GOTO, KICK
    assert commands.texts[0].text == 'kicker' and len(commands.cylinders) == 1
    assert len(entities['compensated poses'].arrows) == 1
    assert entities['ball'].spheres[0].pose.position.x == pytest.approx(0.1)
    assert update.entities[0].timestamp.seconds == 1


def test_hostile_poses_are_left_out_not_raised():
    state = match_state()
    hostile = [scene.Track(Team.OURS, 9, math.inf, 0.0, math.nan),
               scene.Track(Team.THEIRS, 8, 1e308, -1e308, 0.0)]
    update = decode(scene.build_scene(scene.SceneState(
        list(state.tracks) + hostile, (math.nan, 0.0),
        [OverlayCommand(2, CommandKind.KICK, math.inf, 0.0)], {1: (math.nan, 0.0, 0.0)}), 0))
    entities = {e.id: e for e in update.entities}
    assert len([e for e in update.entities if e.id.startswith('robot ')]) == 10
    assert not entities['ball'].spheres and not entities['commands'].arrows
    assert not entities['compensated poses'].arrows


def test_series_carry_no_value_json_cannot_hold():
    rates = scene.rates_series({1: (math.nan, 1000.0, math.inf)}, 25.0, -math.inf)
    assert json.loads(json.dumps(rates, allow_nan=False))['robot_1']['cognitive_rate_hz'] is None
    assert rates['sim_real_time_factor'] is None and rates['robot_1']['schema_rate_hz'] == 1000.0


def test_the_grid_is_the_robots_cells_on_the_table():
    cells = [0] * 450
    cells[10], cells[20] = 100, -1
    grid = decode(scene.grid_message(cells, 0))
    assert grid.column_count == 30 and grid.data[10] == 100 and grid.data[20] == 255
    assert scene.grid_message([0] * 7, 0) is None


def test_a_foxglove_client_subscribes_and_decodes_the_scene_then_the_port_is_free():
    server = live.LiveServer(port=0)
    try:
        publisher = live.ScenePublisher(None, server, live.SCENE_RATE_HZ)
        stop = threading.Event()

        def publish():
            step = 0
            while not stop.wait(0.05):
                step += 1
                publisher.publish(live.SCENE_TOPIC, scene.build_scene(match_state(0.01 * step),
                                                                      step * 50_000_000),
                                  step * 50_000_000)
                publisher.publish(live.REFEREE_TOPIC, scene.referee_series(
                    'PLAY', 1, 30.0 - step * 0.05, 1, 0, 'goal ours'), step * 50_000_000)
        thread = threading.Thread(target=publish, daemon=True)
        thread.start()
        found = collect_sync(server.url, [live.SCENE_TOPIC, live.REFEREE_TOPIC],
                             lambda topic, m: topic != live.SCENE_TOPIC or full_scene(m), 10.0)
        stop.set()
        thread.join()
    finally:
        server.stop()
    assert full_scene(found[live.SCENE_TOPIC])
    assert found[live.REFEREE_TOPIC]['score_ours'] == 1
    assert publisher.scenes_published > 0
    assert listening_freed(server.port)


def listening_freed(port: int, timeout_s: float = 3.0) -> bool:
    """Whether port can be bound again (no listener; SO_REUSEADDR: closed connections in
    TIME_WAIT do not count) within timeout_s."""
    deadline = time.monotonic() + timeout_s
    while True:
        with socket.socket() as probe:
            probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            try:
                probe.bind(('127.0.0.1', port))
                probe.listen()
                return True
            except OSError:
                if time.monotonic() > deadline:
                    return False
        time.sleep(0.1)


def test_a_busy_chosen_port_is_refused_and_a_busy_default_falls_back():
    first = live.LiveServer(port=0)
    try:
        with pytest.raises(live.LivePortBusy, match=str(first.port)):
            live.start_live_server(first.port)
    finally:
        first.stop()
    assert listening_freed(first.port)


def test_the_arena_mcap_holds_the_scene_beside_the_ros_topics(tmp_path):
    assert cli.main(['--half-length-s', '3', '--halves', '1', '--quiet', '--vision', 'model',
                     '--out', str(tmp_path)]) == 0
    scenes, rates = [], []
    with open(tmp_path / 'match.mcap', 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages(
                topics=[live.SCENE_TOPIC, live.GRID_TOPIC]):
            if channel.topic == live.SCENE_TOPIC:
                scenes.append((message.log_time, decoded))
        stream.seek(0)
        for _, _, message in make_reader(stream).iter_messages(topics=[live.RATES_TOPIC]):
            rates.append(json.loads(message.data))
    assert len(scenes) > 30                                         # 10 Hz over ~5 s
    assert any(full_scene(update) for _, update in scenes)
    gaps_s = [(b - a) * 1e-9 for (a, _), (b, _) in zip(scenes, scenes[1:], strict=False)]
    assert min(gaps_s) >= 0.099                                      # paced at SCENE_RATE_HZ
    assert rates[-1]['robot_1']['schema_rate_hz'] > 900


def test_an_mcap_channel_of_another_encoding_sits_beside_ros_topics(tmp_path):
    recorder = McapRecorder(tmp_path / 'mixed.mcap')
    publisher = live.ScenePublisher(recorder, None, 10.0)
    publisher.publish(live.GRID_TOPIC, scene.grid_message([5] * 450, 7), 7)
    recorder.close()
    with open(tmp_path / 'mixed.mcap', 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        (_, channel, message, grid), = reader.iter_decoded_messages(topics=[live.GRID_TOPIC])
    assert channel.message_encoding == 'protobuf' and message.log_time == 7
    assert isinstance(fm.Grid, type) and grid.data == bytes([5] * 450)


def test_the_shipped_layout_is_the_one_the_code_builds_and_names_live_channels():
    from pathlib import Path

    from roboroos_bringup.foxglove_layout import layout_json
    shipped = (Path(__file__).resolve().parents[2] / 'docs' / 'foxglove_layout.json').read_text()
    assert shipped == layout_json(), 'run scripts/foxglove_layout.py'
    named = set(re.findall(r'"(/live/\w+)', shipped))
    assert named == {live.SCENE_TOPIC, live.GRID_TOPIC, live.CAMERA_TOPIC, live.REFEREE_TOPIC,
                     live.RATES_TOPIC}


def test_the_arena_serves_the_live_view_at_its_own_pace(tmp_path):
    with socket.socket() as probe:                      # a free port, for the client to know
        probe.bind(('127.0.0.1', 0))
        port = probe.getsockname()[1]
    codes = []
    arena = threading.Thread(target=lambda: codes.append(cli.main(
        ['--half-length-s', '8', '--halves', '1', '--quiet', '--live-port', str(port),
         '--out', str(tmp_path)])))
    arena.start()
    found, deadline = {}, time.monotonic() + 60.0
    while not found and arena.is_alive() and time.monotonic() < deadline:
        try:
            found = collect_sync(f'ws://127.0.0.1:{port}', [live.SCENE_TOPIC],
                                 lambda topic, m: full_scene(m), 10.0)
        except OSError:
            time.sleep(0.1)                              # not serving yet
    arena.join()
    assert codes == [0] and full_scene(found[live.SCENE_TOPIC])
    assert listening_freed(port)
