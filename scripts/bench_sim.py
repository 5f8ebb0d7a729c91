#!/usr/bin/env python3
"""Benchmark of the simulator: physics step, sim_node real-time factor and CPU, camera, shm cost.

Usage: .venv/bin/python scripts/bench_sim.py [--seconds 20] [--domain 11]
Prints one table. The sim_node + camera_node part starts both as real processes on the given
ROS_DOMAIN_ID (localhost discovery) and always stops them.
"""
import argparse
import math
import os
import re
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import psutil

from roboroos_common import hardware_interface, launching
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim import camera_render, world

REPO = Path(__file__).resolve().parents[1]


def drive_run(robot_id: int, left_pwm: float, right_pwm: float, seconds: float):
    """Peak linear accel (m/s^2), final speed (m/s), peak angular accel, final rate (rad/s)."""
    w = world.World(field_walls=False)
    for key in w.robot_keys():
        w.place_far(*key)
    w.place_robot(Team.OURS, robot_id, 0.0, 0.0, 0.0)
    w.set_pwm(Team.OURS, robot_id, left_pwm, right_pwm)
    speeds, rates = [], []
    for _ in range(round(seconds * 1000)):
        w.step(0.001)
        state = w.robot_state(Team.OURS, robot_id)
        speeds.append(math.hypot(state.vx_mps, state.vy_mps))
        rates.append(abs(state.omega_radps))

    def peak(samples):
        return max(abs(samples[i + 20] - samples[i]) / 0.02 for i in range(len(samples) - 20))
    return peak(speeds), speeds[-1], peak(rates), rates[-1]


def ball_run() -> tuple[float, float]:
    """Ball deceleration (m/s^2) from 1 m/s, and the wall restitution at 1 m/s."""
    w = world.World()
    for key in w.robot_keys():
        w.place_robot(*key, -1.0 + 0.2 * key[1], -0.6 if key[0] == Team.OURS else 0.6, 0.0)
    w.place_ball(-1.0, 0.3, 1.0, 0.0)
    speeds = []
    for _ in range(1000):
        w.step(0.001)
        speeds.append(w.ball_state().vx_mps)
    decel = (speeds[100] - speeds[900]) / 0.8
    w.place_ball(1.0, 0.5, 0.0, 1.0)
    previous, restitution = 1.0, float('nan')
    for _ in range(1000):
        w.step(0.001)
        vy = w.ball_state().vy_mps
        if vy < 0.0:
            restitution = -vy / previous
            break
        previous = vy
    return decel, restitution


def physics_step_us(steps: int) -> float:
    w = world.World()
    for index, key in enumerate(w.robot_keys()):
        w.set_pwm(*key, 0.4 + 0.05 * index, 0.5)
    started = time.perf_counter()
    for _ in range(steps):
        w.step(0.001)
    return (time.perf_counter() - started) / steps * 1e6


def camera_ms(frames: int) -> float:
    robots = [RobotPose(Team.OURS if i < 5 else Team.THEIRS, i % 5, -1.0 + 0.2 * i,
                        0.3 * (i % 3 - 1), 0.4 * i) for i in range(10)]
    rng = np.random.default_rng(0)
    lighting = camera_render.LIGHTING_PROFILES['nominal']
    camera_render.render_frame(robots, (0.1, 0.1), lighting, rng)
    started = time.perf_counter()
    for _ in range(frames):
        camera_render.render_frame(robots, (0.1, 0.1), lighting, rng)
    return (time.perf_counter() - started) / frames * 1e3


def shm_us(rounds: int) -> float:
    with tempfile.TemporaryDirectory() as directory:
        name = hardware_interface.block_name('bench', 'ours', 1)
        sim = hardware_interface.SharedHardwareBlock(name, create=True, directory=directory)
        robot = hardware_interface.SharedHardwareBlock(name, create=False, directory=directory)
        sample = hardware_interface.EncoderSample(1, 2, 3)
        started = time.perf_counter()
        for i in range(rounds):
            # one millisecond of one robot: both sides read and write once
            sim.read_pwm()
            sim.write_encoders(sample)
            robot.read_encoders()
            robot.write_pwm(0.1, 0.2, i)
        cost = (time.perf_counter() - started) / rounds * 1e6
        robot.close()
        sim.close()
    return cost


def node_run(seconds: float, domain_id: int) -> tuple[float, float, float]:
    """(real-time factor, sim_node CPU %, camera_node CPU %) over `seconds`."""
    log_dir = Path(tempfile.mkdtemp(prefix='bench_sim_'))
    sim = launching.start_node('roboroos_sim', 'sim_node', domain_id, log_dir,
                               params={'status_period_s': seconds,
                                       'hw_run_id': f'bench{domain_id}'})
    camera = launching.start_node('roboroos_sim', 'camera_node', domain_id, log_dir)
    try:
        time.sleep(3.0)   # start-up and discovery
        processes = [psutil.Process(sim.pid), psutil.Process(camera.pid)]
        # the node runs in a child of the console-script wrapper when one exists
        processes = [p.children(recursive=True)[-1] if p.children(recursive=True) else p
                     for p in processes]
        for p in processes:
            p.cpu_percent(None)
        deadline = time.monotonic() + seconds + 1.5
        time.sleep(seconds)
        cpu = [p.cpu_percent(None) for p in processes]
        rtf = float('nan')
        while time.monotonic() < deadline:
            found = re.findall(r'real-time factor ([0-9.]+)', sim.log_tail(200))
            if found:
                rtf = float(found[-1])
                break
            time.sleep(0.2)
        return rtf, cpu[0], cpu[1]
    finally:
        camera.stop()
        sim.stop()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--seconds', type=float, default=20.0)
    parser.add_argument('--domain', type=int, default=int(os.environ.get('ROS_DOMAIN_ID', 11)))
    args = parser.parse_args()
    os.chdir(REPO)
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    print(f'running: physics, camera and shm micro-benchmarks, then sim_node + camera_node for '
          f'{args.seconds:.0f} s on domain {args.domain}', flush=True)
    field_run = drive_run(1, 1.0, 1.0, 4.0)
    keeper_run = drive_run(0, 1.0, 1.0, 4.0)
    field_turn = drive_run(1, 1.0, -1.0, 1.0)
    keeper_turn = drive_run(0, 1.0, -1.0, 1.0)
    decel, restitution = ball_run()
    rows = [('field robot peak accel, PWM 1.0 from rest (m/s^2)', f'{field_run[0]:.2f}'),
            ('field robot speed after 4 s at PWM 1.0 (m/s)', f'{field_run[1]:.2f}'),
            ('goalkeeper peak accel (m/s^2)', f'{keeper_run[0]:.2f}'),
            ('goalkeeper speed after 4 s (m/s)', f'{keeper_run[1]:.2f}'),
            ('field robot spin PWM +1/-1: peak rad/s^2', f'{field_turn[2]:.0f}'),
            ('field robot spin PWM +1/-1: rate after 1 s (rad/s)', f'{field_turn[3]:.1f}'),
            ('goalkeeper spin: peak rad/s^2', f'{keeper_turn[2]:.0f}'),
            ('goalkeeper spin: rate after 1 s (rad/s)', f'{keeper_turn[3]:.1f}'),
            ('ball rolling deceleration (m/s^2)', f'{decel:.3f}'),
            ('ball-wall restitution at 1 m/s', f'{restitution:.3f}'),
            ('physics step, 10 robots + ball (us)', f'{physics_step_us(5000):.0f}'),
            ('camera render, nominal light (ms/frame)', f'{camera_ms(200):.2f}'),
            ('shm hardware read+write, both sides, per robot per ms (us)', f'{shm_us(20000):.1f}')]
    rtf, sim_cpu, camera_cpu = node_run(args.seconds, args.domain)
    rows += [(f'sim_node real-time factor over {args.seconds:.0f} s', f'{rtf:.3f}'),
             ('sim_node CPU, 10 robots, 1 kHz, shm (% of a core)', f'{sim_cpu:.0f}'),
             ('camera_node CPU, 25 Hz (% of a core)', f'{camera_cpu:.0f}')]
    width = max(len(name) for name, _ in rows)
    print(f'| {"measure":<{width}} |  value |')
    print(f'|{"-" * (width + 2)}|--------|')
    for name, value in rows:
        print(f'| {name:<{width}} | {value:>6} |')
    return 0 if np.isfinite(rtf) else 1


if __name__ == '__main__':
    sys.exit(main())
