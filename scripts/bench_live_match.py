#!/usr/bin/env python3
"""The match process's CPU (monitor, recorder, video, scene, live view) in a real match with the
live view off (--no-live --no-record-scene; and the video at 5 Hz, for the video's own cost), on
but unwatched, and watched by a Foxglove client subscribed to every channel; prints a table.
Run with the venv's python under the CPU lock.

    .venv/bin/python scripts/bench_live_match.py [--window-s 20] [--out out/bench_live_match]
"""
import argparse
import asyncio
import json
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import psutil
import websockets

REPO = Path(__file__).resolve().parents[1]
CASES = (('live view off, no scene in the MCAP, video at 5 Hz',
          ['--no-live', '--no-record-scene', '--video-rate-hz', '5']),
         ('live view off, no scene in the MCAP', ['--no-live', '--no-record-scene']),
         ('live view on, unwatched', ['--live-port', '0']),
         ('live view on, a client subscribed to every channel', ['--live-port', '0']))


def watch(url: str, stop: threading.Event) -> None:
    """A Foxglove client subscribed to every advertised channel, reading until stop."""
    async def run():
        async with websockets.connect(url, subprotocols=['foxglove.sdk.v1'],
                                      max_size=None) as socket:
            while not stop.is_set():
                try:
                    frame = await asyncio.wait_for(socket.recv(), 0.5)
                except TimeoutError:
                    continue
                if isinstance(frame, str) and json.loads(frame)['op'] == 'advertise':
                    channels = json.loads(frame)['channels']
                    await socket.send(json.dumps({'op': 'subscribe', 'subscriptions': [
                        {'id': 100 + c['id'], 'channelId': c['id']} for c in channels]}))
    asyncio.run(run())


def measure(out: Path, flags: list[str], watched: bool, window_s: float,
            domain_id: int) -> float:
    """% of one core the match process used over window_s of play."""
    argv = [sys.executable, str(REPO / 'scripts' / 'match.py'), '--halves', '1',
            '--half-length-s', str(window_s + 30), '--out', str(out),
            '--domain-id', str(domain_id), *flags]
    print('$', ' '.join(argv[1:]), flush=True)
    match = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                             cwd=REPO, start_new_session=True)
    stop, watcher = threading.Event(), None
    try:
        log = out / 'match.log'
        deadline = time.monotonic() + 120
        while not (log.exists() and ' PLAY ' in log.read_text()):
            if match.poll() is not None or time.monotonic() > deadline:
                raise SystemExit(f'the match did not play: see {log}')
            time.sleep(0.5)
        if watched:
            url = re.search(r'live view: (ws://\S+)', log.read_text()).group(1)
            watcher = threading.Thread(target=watch, args=(url, stop), daemon=True)
            watcher.start()
        time.sleep(3.0)
        process = psutil.Process(match.pid)
        started = process.cpu_times()
        time.sleep(window_s)
        ended = process.cpu_times()
        return 100.0 * ((ended.user + ended.system) - (started.user + started.system)) / window_s
    finally:
        stop.set()
        if watcher is not None:
            watcher.join(timeout=5)
        if match.poll() is None:
            match.send_signal(signal.SIGINT)
            match.wait(timeout=120)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--window-s', type=float, default=20.0,
                        help='CPU sampling window of play per case (s); default 20')
    parser.add_argument('--out', type=Path, default=REPO / 'out' / 'bench_live_match',
                        help='output folder; default out/bench_live_match')
    parser.add_argument('--domain-id', type=int, default=70,
                        help='ROS domain of the first match, the next ones +1 (no unit); '
                             'default 70')
    args = parser.parse_args()
    rows = [(name, measure(args.out / f'case_{index}', flags, 'subscribed' in name, args.window_s,
                           args.domain_id + index))
            for index, (name, flags) in enumerate(CASES)]
    print(f'\nmatch process CPU over {args.window_s:.0f} s of play, {psutil.cpu_count()} cores\n')
    print('| case | match process CPU (% of one core) |')
    print('|---|---|')
    for name, percent in rows:
        print(f'| {name} | {percent:.1f} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
