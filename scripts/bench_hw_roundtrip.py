#!/usr/bin/env python3
"""Encoder-to-PWM round trip over the topic hardware backend, across hosts and on one host.

    sudo .venv/bin/python scripts/bench_hw_roundtrip.py --measure-s 10

A simulator side (hardware_topics.TopicSimSide, encoders at 100 Hz) and a robot side
(TopicRobotSide with the robot node's default 100 Hz command limit, written every 1 ms like the
servo loop) run as two processes: in two network namespaces joined by a bridge (PC and robot
hosts of roboroos_bringup.hosts, static unicast peers), then both in the PC's namespace. The
robot side echoes the newest encoder sample's number in its PWM duty; the simulator side times
each number from its send to the first command carrying it (its own monotonic clock, both ends).
Neither spins an executor: each side's loop takes its messages, as the nodes' loops do.
Prints median and p99 per layout. Root only.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time

ECHO_MODULUS = 1000   # sample numbers travel as a duty of number % 1000 / 1000


def close(node) -> None:
    """Destroy the node and shut rclpy down (no executor: the sides' reads take their messages,
    hardware_topics.py)."""
    import rclpy
    node.destroy_node()
    rclpy.try_shutdown()


def sim_side(warmup_s: float, measure_s: float) -> None:
    """Send numbered encoder samples at 100 Hz; print the round trips (s) as JSON."""
    import rclpy

    from roboroos_common.deadline import DeadlinePacer
    from roboroos_common.hardware_interface import EncoderSample
    from roboroos_common.hardware_topics import TopicSimSide
    rclpy.init()
    node = rclpy.create_node('bench_sim_side')
    side = TopicSimSide(node, '/robot_0', rate_hz=200.0)   # every 10 ms call goes out
    sent_ns: dict[int, int] = {}
    trips, seen, number = [], set(), 0
    pacer = DeadlinePacer(0.010)
    start = time.monotonic()
    while time.monotonic() - start < warmup_s + measure_s:
        number += 1
        sent_ns[number % ECHO_MODULUS] = time.monotonic_ns()
        side.write_encoders(EncoderSample(number, 0, time.time_ns()))
        command = side.read_pwm()
        echoed = round(command.left_pwm * ECHO_MODULUS)
        key = (echoed, command.write_time_ns)
        if command.write_time_ns and echoed in sent_ns and key not in seen and echoed > 0:
            seen.add(key)
            trip_s = (side.last_receive_ns - sent_ns.pop(echoed)) * 1e-9
            if time.monotonic() - start > warmup_s and trip_s >= 0:
                trips.append(trip_s)
        pacer.wait()
    close(node)
    print(json.dumps(trips), flush=True)


def robot_side(run_s: float) -> None:
    """Every 1 ms, write the newest encoder sample's number as the left duty."""
    import rclpy

    from roboroos_common.deadline import DeadlinePacer
    from roboroos_common.hardware_topics import TopicRobotSide
    rclpy.init()
    node = rclpy.create_node('bench_robot_side')
    side = TopicRobotSide(node, '/robot_0')
    pacer = DeadlinePacer(0.001)
    start = time.monotonic()
    while time.monotonic() - start < run_s:
        sample = side.read_encoders()
        duty = (sample.left_counts % ECHO_MODULUS) / ECHO_MODULUS
        if sample.sample_time_ns:
            side.write_pwm(duty, 0.0, time.time_ns())
        pacer.wait()
    close(node)


def measure(layout, robot_host: str, warmup_s: float, measure_s: float,
            domain_id: int) -> list[float]:
    base = [sys.executable, os.path.abspath(__file__)]
    env = {'ROS_DOMAIN_ID': str(domain_id)}
    robot = subprocess.Popen(layout.exec_argv(
        robot_host, base + ['--role', 'robot', '--run-s', str(warmup_s + measure_s + 2)],
        dict(env, **layout.discovery_env(robot_host, 'static'))))
    try:
        sim = subprocess.run(layout.exec_argv(
            'pc', base + ['--role', 'sim', '--warmup-s', str(warmup_s),
                          '--measure-s', str(measure_s)],
            dict(env, **layout.discovery_env('pc', 'static'))),
            capture_output=True, text=True, timeout=warmup_s + measure_s + 30)
    finally:
        robot.wait(timeout=warmup_s + measure_s + 10)
    if sim.returncode != 0:
        raise RuntimeError(f'sim side failed: {sim.stderr[-2000:]}')
    return json.loads(sim.stdout.strip().splitlines()[-1])


def _ms(value_s: float | None) -> str:
    return '-' if value_s is None else f'{value_s * 1e3:.1f}'


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--measure-s', type=float, default=10.0, help='measured time per layout')
    parser.add_argument('--warmup-s', type=float, default=4.0, help='discovery and settling (s)')
    parser.add_argument('--domain-id', type=int, default=95)
    parser.add_argument('--role', choices=('sim', 'robot'), help=argparse.SUPPRESS)
    parser.add_argument('--run-s', type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role == 'sim':
        sim_side(args.warmup_s, args.measure_s)
        return 0
    if args.role == 'robot':
        robot_side(args.run_s)
        return 0
    from roboroos_bringup.hosts import HostSet, clean_stale, netns_usable
    problem = netns_usable()
    if problem:
        print(f'bench_hw_roundtrip: {problem}', file=sys.stderr)
        return 2
    clean_stale()
    rows = []
    with HostSet(robot_count=1) as layout:
        for name, robot_host in (('across hosts (PC and robot namespaces)', 'robot_0'),
                                 ('one host (both in the PC namespace)', 'pc')):
            trips = measure(layout, robot_host, args.warmup_s, args.measure_s, args.domain_id)
            ordered = sorted(trips)
            p99 = ordered[min(len(ordered) - 1, int(0.99 * len(ordered)))] if ordered else None
            rows.append((name, len(trips), statistics.median(trips) if trips else None, p99))
    print('\n| layout | round trips | median (ms) | p99 (ms) |\n|---|---|---|---|')
    for name, count, median, p99 in rows:
        print(f'| {name} | {count} | {_ms(median)} | {_ms(p99)} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
