#!/usr/bin/env python3
"""Benchmark MAPS and the RF link and print tables.

    .venv/bin/python scripts/bench_maps.py [--frames 500] [--node-seconds 20] [--no-nodes]

Part 1 (no ROS): planner ms per frame over seeded random 10-robot worlds, the 60x34 display field,
the world tracker and the 74-byte packet codec; the packet size against FM/serial links at 25 Hz
and 8 Hz. Part 2 (real processes, ROS_DOMAIN_ID from the environment, localhost only): maps_node
and rf_node fed 25 Hz VisionFrames from this script; CPU % of each node (psutil), the frame age
of the packets received on /robot_1/rf/packet and the rf delivery thread's lateness (from its
log). Every process started here is stopped before exit.
"""
import argparse
import math
import os
import re
import statistics
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from roboroos_common import field
from roboroos_common.vocabulary import Stage, Team
from roboroos_maps import rf_codec
from roboroos_maps.planner import Planner, RefereeView
from roboroos_maps.rf_link import PacketAssembler
from roboroos_maps.world import BallObs, FrameObs, RobotObs, WorldTracker, make_world

REPO = Path(__file__).resolve().parents[1]
HALF_L = field.FIELD_LENGTH_M / 2.0
HALF_W = field.FIELD_WIDTH_M / 2.0


def random_poses(rng, count):
    return [(rng.uniform(-HALF_L + 0.3, HALF_L - 0.1), rng.uniform(-HALF_W + 0.1, HALF_W - 0.1),
             rng.uniform(-math.pi, math.pi)) for _ in range(count)]


def timed_ms(function, repeats):
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append((time.perf_counter() - start) * 1000.0)
    return samples


def row(name, samples):
    samples = sorted(samples)
    p99 = samples[min(len(samples) - 1, int(0.99 * len(samples)))]
    print(f'| {name} | {statistics.median(samples):.3f} | {p99:.3f} | {len(samples)} |')


def bench_cores(frames: int) -> None:
    rng = np.random.default_rng(1)
    worlds = [make_world(ours=[(-1.3, 0.0, 0.0)] + random_poses(rng, 4),
                         theirs=random_poses(rng, 5),
                         ball=(rng.uniform(-1.2, 1.2), rng.uniform(-0.7, 0.7)))
              for _ in range(frames)]
    planner = Planner()
    play = RefereeView(Stage.PLAY)
    index = iter(range(10 ** 9))
    resolution = field.CELL_LENGTH_M / 2.0
    xs = -HALF_L + (np.arange(60) + 0.5) * resolution
    ys = -HALF_W + (np.arange(34) + 0.5) * resolution
    points = np.stack(np.meshgrid(xs, ys), axis=-1)
    tracker = WorldTracker()
    frame_obs = [FrameObs(i * 0.04, i, tuple(
        RobotObs(team, r.robot_id, r.x_m, r.y_m, r.heading_rad)
        for team, robots in ((Team.OURS, w.ours), (Team.THEIRS, w.theirs)) for r in robots),
        BallObs(w.ball.x_m, w.ball.y_m)) for i, w in enumerate(worlds)]
    assembler = PacketAssembler()
    packet = assembler.stamp(assembler.assemble(worlds[0], planner.plan(worlds[0], play).commands,
                                                0.0), 0.1)
    print('| core step | median ms | p99 ms | samples |')
    print('|---|---|---|---|')
    row('planner.plan (10 robots, play)', timed_ms(
        lambda: planner.plan(worlds[next(index) % frames], play), frames))
    row('team field 60x34 for /maps/potential_field', timed_ms(
        lambda: planner.team_field(worlds[next(index) % frames], points), frames))
    tracker_index = iter(range(frames))
    row('WorldTracker.update (11 objects)', timed_ms(
        lambda: tracker.update(frame_obs[next(tracker_index)], frames * 0.04), frames))
    row('rf_codec encode + decode', timed_ms(
        lambda: rf_codec.decode(rf_codec.encode(packet)), frames))
    print()
    size = len(rf_codec.encode(packet))
    print(f'packet: {size} bytes (UART 8N1: 10 bits a byte on the wire)')
    print('| link | bit/s | 25 Hz needs | 25 Hz load | 8 Hz load |')
    print('|---|---|---|---|---|')
    for name, rate in (('serial 9600 baud', 9600), ('serial 19200 baud', 19200),
                       ('SIL 5 kbit/s (assumed -5 grade)', 5000),
                       ('SIL 10 kbit/s (assumed -10 grade)', 10000),
                       ('BiM 40 kbit/s (later module)', 40000)):
        need = size * 10 * 25
        print(f'| {name} | {rate} | {need} bit/s | '
              f'{100 * rf_codec.link_utilisation(size, 25.0, rate):.0f} % | '
              f'{100 * rf_codec.link_utilisation(size, 8.0, rate):.0f} % |')
    print()


def bench_nodes(seconds: float) -> None:
    import psutil
    import rclpy

    from roboroos_common.launching import start_node
    from roboroos_common.stamps import time_msg_s, to_s
    from roboroos_msgs.msg import (
        BallObservation,
        RefereeState,
        RfPacket,
        RobotObservation,
        VisionFrame,
    )

    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    domain = int(os.environ.get('ROS_DOMAIN_ID', '41'))
    log_dir = Path(tempfile.mkdtemp(prefix='bench_maps_'))
    print(f'nodes on ROS_DOMAIN_ID={domain}, logs in {log_dir}')
    processes = [start_node('roboroos_maps', 'maps_node', domain, log_dir),
                 start_node('roboroos_maps', 'rf_node', domain, log_dir,
                            params={'accuracy_report_s': 5.0})]
    rclpy.init(domain_id=domain)
    node = rclpy.create_node('bench_maps')
    ages, transit = [], []

    def on_packet(msg):
        ages.append(msg.frame_age.sec + msg.frame_age.nanosec * 1e-9)
        transit.append(time.time() - to_s(msg.header.stamp))

    node.create_subscription(RfPacket, '/robot_1/rf/packet', on_packet, 10)
    frames = node.create_publisher(VisionFrame, '/vision/frame', 10)
    referee = node.create_publisher(RefereeState, '/referee/state', 10)
    spin = threading.Thread(target=rclpy.spin, args=(node,), daemon=True)
    spin.start()
    rng = np.random.default_rng(2)
    try:
        time.sleep(3.0)   # discovery
        # A console script may run the node in a child process: measure the whole tree.
        trees = [[psutil.Process(p.pid)] + psutil.Process(p.pid).children(recursive=True)
                 for p in processes]
        for tree in trees:
            for proc in tree:
                proc.cpu_percent(None)
        start = time.monotonic()
        next_s = start
        index = 0
        while time.monotonic() - start < seconds:
            msg = VisionFrame()
            msg.header.stamp = time_msg_s(time.time())
            msg.header.frame_id = 'field'
            msg.frame_number = index
            for team in (0, 1):
                for robot_id, (x, y, h) in enumerate(random_poses(rng, 5)):
                    msg.robots.append(RobotObservation(team=team, id=robot_id, x=x, y=y,
                                                       heading=h, confidence=1.0, valid=True))
            msg.ball = BallObservation(x=rng.uniform(-1.0, 1.0), y=rng.uniform(-0.6, 0.6),
                                       confidence=1.0, valid=True)
            frames.publish(msg)
            if index % 25 == 0:
                referee.publish(RefereeState(stage=RefereeState.STAGE_PLAY, half=1))
            index += 1
            next_s += 0.04
            time.sleep(max(0.0, next_s - time.monotonic()))
        cpu = [sum(proc.cpu_percent(None) for proc in tree) for tree in trees]
        shapes = [len(tree) for tree in trees]
    finally:
        for process in processes:
            process.stop()
        node.destroy_node()
        rclpy.try_shutdown()
    print(f'{index} frames at 25 Hz over {seconds:.0f} s')
    print('| node | CPU % of one core |')
    print('|---|---|')
    for process, value in zip(processes, cpu, strict=True):
        print(f'| {process.label} | {value:.1f} |')
    print(f'(processes per node tree: {shapes})')
    if ages:
        ms = np.array(ages) * 1000.0
        print(f'/robot_1/rf/packet: {len(ms)} packets, frame age median {np.median(ms):.1f} ms, '
              f'p5 {np.percentile(ms, 5):.1f}, p95 {np.percentile(ms, 95):.1f}, '
              f'max {ms.max():.1f} ms (delay_mean_s 0.08, jitter 0.01, measured mode); '
              f'stamp->arrival median {1000 * statistics.median(transit):.2f} ms')
    log = (log_dir / 'rf_node.log').read_text(errors='replace')
    for line in re.findall(r'rf: .*lateness.*', log):
        print('rf_node report:', line)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--frames', type=int, default=500)
    parser.add_argument('--node-seconds', type=float, default=20.0)
    parser.add_argument('--no-nodes', action='store_true')
    args = parser.parse_args()
    os.chdir(REPO)
    print(f'running: {" ".join(sys.argv)}')
    bench_cores(args.frames)
    if not args.no_nodes:
        bench_nodes(args.node_seconds)
    return 0


if __name__ == '__main__':
    sys.exit(main())
