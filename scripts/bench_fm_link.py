#!/usr/bin/env python3
"""What a robot link capped at the 1998 FM rate carries: the RF packet as we send it, and as the
74-byte frame of roboroos_maps.rf_codec.

    sudo .venv/bin/python scripts/bench_fm_link.py --measure-s 15

A PC host and one robot host (roboroos_bringup.hosts, static unicast peers). Capped with tbf at
--rate-kbitps (default 40) from the start, even this one topic's discovery never got through
(nothing received in 20 s, in both cases), so the link is capped after --warmup-s of uncapped
discovery, and measured from --settle-s after that. A sender on the PC publishes 25 Hz
on one topic; a receiver on the robot counts what arrives and how late (send time in the
message, one machine's clock). Cases: roboroos_msgs/RfPacket as rf_node sends it (408 bytes
serialized, reliable, depth 10), and std_msgs/UInt8MultiArray carrying rf_codec.PACKET_BYTES
bytes, best effort, depth 1. Prints delivery, latency and the link's bytes per second. Root only.
"""
import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

RATE_HZ = 25.0
CASES = ('rfpacket_reliable', 'codec_best_effort')


def _qos(case: str):
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    if case == 'rfpacket_reliable':
        return QoSProfile(depth=10, history=HistoryPolicy.KEEP_LAST,
                          reliability=ReliabilityPolicy.RELIABLE)
    return QoSProfile(depth=1, history=HistoryPolicy.KEEP_LAST,
                      reliability=ReliabilityPolicy.BEST_EFFORT)


def _message(case: str, number: int):
    """A message of the case's type and size, carrying its number and send time."""
    if case == 'rfpacket_reliable':
        from roboroos_msgs.msg import RfPacket, RobotObservation
        msg = RfPacket(robots=[RobotObservation() for _ in range(10)])
        msg.sequence = number
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(time.time_ns(), 10**9)
        return msg
    from std_msgs.msg import UInt8MultiArray

    from roboroos_maps.rf_codec import PACKET_BYTES
    body = number.to_bytes(4, 'little') + time.time_ns().to_bytes(8, 'little')
    return UInt8MultiArray(data=list(body + bytes(PACKET_BYTES - len(body))))


def _decode(case: str, msg) -> tuple[int, int]:
    """(number, send time ns) of a received message."""
    if case == 'rfpacket_reliable':
        return msg.sequence, msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec
    data = bytes(msg.data)
    return int.from_bytes(data[:4], 'little'), int.from_bytes(data[4:12], 'little')


def _type(case: str):
    if case == 'rfpacket_reliable':
        from roboroos_msgs.msg import RfPacket
        return RfPacket
    from std_msgs.msg import UInt8MultiArray
    return UInt8MultiArray


def sender(case: str, run_s: float) -> None:
    import rclpy

    from roboroos_common.deadline import DeadlinePacer
    rclpy.init()
    node = rclpy.create_node('fm_sender')
    publisher = node.create_publisher(_type(case), '/robot_0/fm_test', _qos(case))
    pacer, number, start = DeadlinePacer(1.0 / RATE_HZ), 0, time.monotonic()
    sent_ns = []
    while time.monotonic() - start < run_s:
        number += 1
        sent_ns.append(time.time_ns())
        publisher.publish(_message(case, number))
        pacer.wait()
    print(json.dumps(sent_ns), flush=True)
    node.destroy_node()
    rclpy.try_shutdown()


def receiver(case: str, run_s: float) -> None:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    rclpy.init()
    node = rclpy.create_node('fm_receiver')
    arrivals = []

    def on_message(msg) -> None:
        _, sent_ns = _decode(case, msg)
        arrivals.append((sent_ns, time.time_ns()))
    node.create_subscription(_type(case), '/robot_0/fm_test', on_message, _qos(case))
    executor = SingleThreadedExecutor()
    executor.add_node(node)
    start = time.monotonic()
    while time.monotonic() - start < run_s:
        executor.spin_once(timeout_sec=0.05)
    executor.shutdown(timeout_sec=1.0)
    node.destroy_node()
    rclpy.try_shutdown()
    print(json.dumps(arrivals), flush=True)


def run_case(layout, case: str, rate_kbitps: float, warmup_s: float, settle_s: float,
             measure_s: float, domain_id: int) -> dict:
    script = [sys.executable, str(Path(__file__).resolve()), '--case', case]
    env = {'ROS_DOMAIN_ID': str(domain_id)}
    receive = subprocess.Popen(
        layout.exec_argv('robot_0', script + ['--role', 'receiver', '--run-s',
                                              str(warmup_s + settle_s + measure_s + 3)],
                         dict(env, **layout.discovery_env('robot_0', 'static'))),
        stdout=subprocess.PIPE, text=True)
    time.sleep(0.5)
    send = subprocess.Popen(
        layout.exec_argv('pc', script + ['--role', 'sender', '--run-s',
                                         str(warmup_s + settle_s + measure_s)],
                         dict(env, **layout.discovery_env('pc', 'static'))),
        stdout=subprocess.PIPE, text=True)
    time.sleep(warmup_s)
    layout.cap(0, rate_kbitps)
    time.sleep(settle_s)
    measured_from_ns = time.time_ns()
    rx0, _ = layout.link_counters('robot_0')
    time.sleep(measure_s)
    rx1, _ = layout.link_counters('robot_0')
    measured_to_ns = time.time_ns()
    sent = json.loads(send.communicate(timeout=30)[0].strip().splitlines()[-1])
    arrivals = json.loads(receive.communicate(timeout=30)[0].strip().splitlines()[-1])
    window = range(measured_from_ns, measured_to_ns + 1)     # sent while measuring
    late = sorted((got - put) * 1e-9 for put, got in arrivals if put in window)
    return {'case': case, 'sent': sum(ns in window for ns in sent), 'received': len(late),
            'latency_median_s': statistics.median(late) if late else None,
            'latency_p95_s': late[int(0.95 * (len(late) - 1))] if late else None,
            'link_Bps': (rx1 - rx0) / measure_s,
            'drops_to_robot': layout.qdisc_stats(0)['to_robot']['drops']}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--rate-kbitps', type=float, default=40.0, help='tbf cap (kbit/s)')
    parser.add_argument('--measure-s', type=float, default=15.0)
    parser.add_argument('--warmup-s', type=float, default=4.0,
                        help='uncapped discovery before the cap (s)')
    parser.add_argument('--settle-s', type=float, default=3.0,
                        help='after the cap, before measuring: queues drain (s)')
    parser.add_argument('--domain-id', type=int, default=96)
    parser.add_argument('--case', choices=CASES, help=argparse.SUPPRESS)
    parser.add_argument('--role', choices=('sender', 'receiver'), help=argparse.SUPPRESS)
    parser.add_argument('--run-s', type=float, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.role == 'sender':
        sender(args.case, args.run_s)
        return 0
    if args.role == 'receiver':
        receiver(args.case, args.run_s)
        return 0
    from roboroos_bringup.hosts import HostSet, clean_stale, netns_usable
    problem = netns_usable()
    if problem:
        print(f'bench_fm_link: {problem}', file=sys.stderr)
        return 2
    clean_stale()
    rows = []
    for case in CASES:
        with HostSet(robot_count=1) as layout:     # a fresh link: no queue of the last case
            rows.append(run_case(layout, case, args.rate_kbitps, args.warmup_s, args.settle_s,
                                 args.measure_s, args.domain_id))
            print(rows[-1], flush=True)
    print(f'\nlink capped at {args.rate_kbitps} kbit/s = {args.rate_kbitps * 125:.0f} B/s after '
          f'{args.warmup_s:.0f} s; {RATE_HZ:.0f} Hz, measured over {args.measure_s:.0f} s')
    print('| case | sent | received | latency median / p95 (ms) | link B/s | tbf drops (all) |\n'
          '|---|---|---|---|---|---|')
    for r in rows:
        latency = ('-' if r['latency_median_s'] is None else
                   f'{r["latency_median_s"] * 1e3:.0f} / {r["latency_p95_s"] * 1e3:.0f}')
        print(f'| {r["case"]} | {r["sent"]} | {r["received"]} | {latency} | '
              f'{r["link_Bps"]:.0f} | {r["drops_to_robot"]} |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
