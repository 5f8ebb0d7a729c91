#!/usr/bin/env python3
"""What the live view and the scene channel cost the match process (roboroos_bringup.scene,
.live), per message and as a share of one core at the rates a match publishes them; prints a
table. A live view nobody watches costs only the MCAP scene; a watched one adds the WebSocket
sends and the camera JPEG. Run with the venv's python under the CPU lock."""
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from roboroos_bringup import live, scene
from roboroos_bringup.recorder import McapRecorder
from roboroos_bringup.video import OverlayCommand
from roboroos_common.vocabulary import CommandKind, Team

REPEATS = 400


def match_state(step: int) -> scene.SceneState:
    tracks = [scene.Track(team, robot_id, -1.0 + 0.2 * robot_id + 0.001 * step, 0.3 * team, 0.5)
              for team in (Team.OURS, Team.THEIRS) for robot_id in range(5)]
    commands = [OverlayCommand(robot_id, CommandKind.GOTO, 10.0 + robot_id, 7.0)
                for robot_id in range(4)] + [OverlayCommand(4, CommandKind.KICK, 1.37, 0.0)]
    return scene.SceneState(tracks, (0.1, 0.2), commands,
                            {robot_id: (0.0, 0.0, 0.0) for robot_id in range(5)})


def cpu_ms(work) -> float:
    started = time.process_time()
    for step in range(REPEATS):
        work(step)
    return (time.process_time() - started) / REPEATS * 1e3


def tick(publisher: live.ScenePublisher, step: int) -> None:
    """One scene tick as monitor.MatchRecording publishes it."""
    time_ns = step * 100_000_000
    publisher.publish(live.SCENE_TOPIC, scene.build_scene(match_state(step), time_ns), time_ns)
    publisher.publish(live.GRID_TOPIC, scene.grid_message([step % 100] * 450, time_ns), time_ns)
    publisher.publish(live.REFEREE_TOPIC, scene.referee_series('PLAY', 1, 30.0, 0, 0, ''),
                      time_ns)
    publisher.publish(live.RATES_TOPIC, scene.rates_series(
        {robot_id: (25.0, 1000.0, 0.12) for robot_id in range(5)}, 25.0, 1.0), time_ns)


def main() -> int:
    frame = np.full((434, 752, 3), (30, 110, 50), np.uint8)
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        recorder = McapRecorder(Path(folder) / 'bench.mcap')
        mcap_only = live.ScenePublisher(recorder, None, live.SCENE_RATE_HZ)
        rows.append(('scene tick into the MCAP (no live view)',
                     cpu_ms(lambda step: tick(mcap_only, step)), live.SCENE_RATE_HZ))
        server = live.LiveServer(port=0)
        try:
            both = live.ScenePublisher(recorder, server, live.SCENE_RATE_HZ)
            rows.append(('scene tick, MCAP and an unwatched live view',
                         cpu_ms(lambda step: tick(both, step)), live.SCENE_RATE_HZ))
            rows.append(('camera JPEG for a watching client',
                         cpu_ms(lambda step: both.publish_camera(frame, step)),
                         live.CAMERA_RATE_HZ))
            idle_started = time.process_time()
            time.sleep(2.0)
            idle_ms_per_s = (time.process_time() - idle_started) / 2.0 * 1e3
        finally:
            server.stop()
        recorder.close()
    print('| work | CPU per message (ms) | rate (Hz) | share of one core |')
    print('|---|---|---|---|')
    for name, ms, rate_hz in rows:
        print(f'| {name} | {ms:.3f} | {rate_hz:g} | {ms * rate_hz / 10:.2f} % |')
    print(f'| live server idle (its threads) | - | - | {idle_ms_per_s / 10:.2f} % |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
