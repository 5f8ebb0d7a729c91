"""The live view of a real match (scripts/match.py over DDS): a Foxglove WebSocket client speaking
foxglove.sdk.v1 connects to the port the match serves, subscribes to the scene and decodes a
SceneUpdate with all ten robots and the ball, and the camera; the MCAP the match leaves holds
the scene channel beside the ROS topics and it decodes; the port is free once the match ended."""
import re
import signal
import socket
import time

import pytest
from foxglove_client import collect_sync, full_scene
from mcap.reader import make_reader
from mcap_protobuf.decoder import DecoderFactory

pytestmark = pytest.mark.graph


def live_url(match, timeout_s: float = 120.0) -> str:
    deadline = time.monotonic() + timeout_s
    while not (found := re.search(r'live view: (ws://127\.0\.0\.1:\d+)', match.log())):
        assert match.process.poll() is None, match.console.read_text()[-3000:]
        assert time.monotonic() < deadline, 'the match never served its live view'
        time.sleep(0.2)
    return found.group(1)


def test_a_foxglove_client_watches_a_match_and_the_mcap_holds_the_scene(start_match, tmp_path):
    match = start_match(tmp_path / 'match', ['--half-length-s', '30', '--halves', '1',
                                              '--live-port', '0'])
    url = live_url(match)
    match.wait_playing()
    found = collect_sync(url, ['/live/scene', '/live/camera', '/live/rates'],
                         lambda topic, m: topic != '/live/scene' or full_scene(m), 15.0)
    assert '/live/scene' in found, f'no SceneUpdate with ten robots and the ball: {found}'
    assert found['/live/camera'].format == 'jpeg' and found['/live/camera'].data[:2] == b'\xff\xd8'
    assert 900 < found['/live/rates']['robot_1']['schema_rate_hz']
    time.sleep(3.0)                       # 30 more scenes at 10 Hz into the MCAP
    match.signal(signal.SIGINT)
    assert match.process.wait(timeout=90) == 130, match.console.read_text()[-3000:]
    scenes = 0
    with open(match.out / 'match.mcap', 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, _, _, update in reader.iter_decoded_messages(topics=['/live/scene']):
            scenes += full_scene(update)
    assert scenes > 20
    port = int(url.rsplit(':', 1)[1])
    with socket.socket() as probe:
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        probe.bind(('127.0.0.1', port))                 # nothing listens there any more
