"""Faults injected into a running match, and how long the graph takes to recover from each.

A FaultProbe joins the match's ROS domain with one rclpy node that only listens: for every node
of the match it knows the topic that stops when that node stops (the simulator's ground truth,
vision's frames, MAPS's command lists, the packets RF sends, each robot's status, the referee's
state) and notes when each message arrives. inject() then hurts one node through its process
group, found in the match's processes.json (the supervisor keeps it current):
- 'kill': SIGKILL; the supervisor restarts the node;
- 'stop': SIGSTOP for stop_s, then SIGCONT (a node that hangs, then comes back).
The recovery time is from the kill (or the SIGCONT) until the node's topic flows again after the
gap the fault made: the first message after a silence of at least SILENCE_S, so one already on its
way when the node died does not count. The opponents publish nothing of their own; theirs is the
time until their restarted process has attached the five hardware blocks again (its log).
"""
import json
import math
import os
import signal
import threading
import time
from dataclasses import dataclass
from pathlib import Path

import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from roboroos_common import topics
from roboroos_common.spin_thread import SpinThread
from roboroos_msgs.msg import CommandList, RefereeState, RfPacket, RobotStatus, VisionFrame

SILENCE_S = 0.3
STANDING_M = 0.001      # an opponent moving less than this between ground-truth states stands
DRIVING_M = 0.003       # and one moving more than this drives
_RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
_LATCHED = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                      durability=DurabilityPolicy.TRANSIENT_LOCAL)


def watched_topic(node_key: str) -> tuple[str, type] | None:
    """The topic (and type) that stops flowing when node_key stops; None for the opponents
    (see opponents_drive_again)."""
    if node_key.startswith('robot_'):
        return f'/{node_key}/{topics.ROBOT_STATUS}', RobotStatus
    return {
        'sim': (topics.GROUND_TRUTH, VisionFrame),
        'camera': (topics.VISION_FRAME, VisionFrame),       # no image, no vision frame
        'vision': (topics.VISION_FRAME, VisionFrame),
        'maps': (topics.MAPS_COMMANDS, CommandList),
        'rf': (f'{topics.robot_namespace(1)}/{topics.RF_PACKET}', RfPacket),
        'referee': (topics.REFEREE_STATE, RefereeState),
    }.get(node_key)


@dataclass(frozen=True)
class Recovery:
    """One fault: which node, what was done, and the seconds until it worked again (None: it
    did not within the timeout)."""

    node: str
    fault: str
    recovery_s: float | None


class FaultProbe:
    """A listening node on the match's domain and the faults it injects (always close() it)."""

    def __init__(self, domain_id: int, out_dir: Path, node_keys: list[str]):
        self.out_dir = Path(out_dir)
        self._arrivals: dict[str, list[float]] = {}
        self._theirs: list[tuple[float, tuple]] = []   # (arrival, their robots' positions)
        self._lock = threading.Lock()
        self._context = rclpy.Context()
        rclpy.init(context=self._context, domain_id=domain_id)
        self._node = rclpy.create_node('fault_probe', context=self._context)
        self._node.create_subscription(VisionFrame, topics.GROUND_TRUTH, self._on_truth,
                                       _RELIABLE)
        for key in node_keys:
            watched = watched_topic(key)
            if watched is None or watched[0] in self._arrivals:
                continue
            topic, msg_type = watched
            self._arrivals[topic] = []
            qos = _LATCHED if msg_type is RefereeState else _RELIABLE
            self._node.create_subscription(msg_type, topic,
                                           lambda _msg, topic=topic: self._arrived(topic), qos)
        executor = SingleThreadedExecutor(context=self._context)
        executor.add_node(self._node)
        self._spinner = SpinThread(self._context, executor, self._node, timeout_s=0.05,
                                   name='fault_probe')

    def _arrived(self, topic: str) -> None:
        with self._lock:
            self._arrivals[topic].append(time.monotonic())

    def _on_truth(self, msg: VisionFrame) -> None:
        theirs = tuple((r.x, r.y) for r in msg.robots if r.team == 1)
        with self._lock:
            self._theirs.append((time.monotonic(), theirs))

    def arrivals(self, topic: str) -> list[float]:
        with self._lock:
            return list(self._arrivals.get(topic, ()))

    def pid(self, node_key: str) -> int:
        table = json.loads((self.out_dir / 'processes.json').read_text())
        return int(table[node_key]['pid'])

    def inject(self, node_key: str, fault: str, stop_s: float = 2.0,
               timeout_s: float = 30.0) -> Recovery:
        """Hurt node_key ('kill' or 'stop') and wait for it to recover; see the module doc."""
        pid = self.pid(node_key)
        at_s = time.monotonic()
        if fault == 'kill':
            os.killpg(pid, signal.SIGKILL)
        elif fault == 'stop':
            os.killpg(pid, signal.SIGSTOP)
            time.sleep(stop_s)
            os.killpg(pid, signal.SIGCONT)
            at_s = time.monotonic()          # recovery counts from the moment it runs again
        else:
            raise ValueError(f"fault {fault!r} is not 'kill' or 'stop'")
        watched = watched_topic(node_key)
        deadline = at_s + timeout_s
        while time.monotonic() < deadline:
            if watched is not None:
                recovered_at = _first_after_silence(self.arrivals(watched[0]), at_s)
            else:
                with self._lock:
                    theirs = [sample for sample in self._theirs if sample[0] > at_s - 0.5]
                recovered_at = opponents_drive_again(theirs, at_s)
            if recovered_at is not None:
                return Recovery(node_key, fault, recovered_at - at_s)
            time.sleep(0.05)
        return Recovery(node_key, fault, None)

    def close(self) -> None:
        self._spinner.close()


def opponents_drive_again(samples: list[tuple[float, tuple]], since_s: float) -> float | None:
    """When their robots drive again after since_s: the first ground-truth state after one in
    which all of them stood (moved less than STANDING_M since the state before) where one moved
    more than DRIVING_M; None if that has not happened (yet)."""
    stood = False
    for (_, before), (arrival, after) in zip(samples, samples[1:], strict=False):
        if arrival <= since_s or len(before) != len(after):
            continue
        moved = max((math.hypot(x1 - x0, y1 - y0)
                     for (x0, y0), (x1, y1) in zip(before, after, strict=True)), default=0.0)
        if moved < STANDING_M:
            stood = True
        elif stood and moved > DRIVING_M:
            return arrival
    return None


def _first_after_silence(arrivals: list[float], since_s: float) -> float | None:
    """The first arrival after since_s that ends a silence of at least SILENCE_S (the gap may
    begin before since_s: a message was about to be due when the node died)."""
    previous = max((t for t in arrivals if t <= since_s), default=since_s)
    for arrival in (t for t in arrivals if t > since_s):
        if arrival - previous >= SILENCE_S:
            return arrival
        previous = arrival
    return None


def run_faults(probe: FaultProbe, kills: list[str], stops: list[str], stop_s: float = 2.0,
               settle_s: float = 1.0, timeout_s: float = 30.0) -> list[Recovery]:
    """kill -9 each node of kills, then SIGSTOP each of stops for stop_s; settle_s between."""
    results = []
    for key in kills:
        results.append(probe.inject(key, 'kill', timeout_s=timeout_s))
        time.sleep(settle_s)
    for key in stops:
        results.append(probe.inject(key, 'stop', stop_s=stop_s, timeout_s=timeout_s))
        time.sleep(settle_s)
    return results


def recovery_table(results: list[Recovery]) -> str:
    """Markdown: one row per fault, the recovery time in seconds ('-': did not recover)."""
    lines = ['| node | fault | recovered after (s) |', '|---|---|---|']
    for result in results:
        value = '-' if result.recovery_s is None else f'{result.recovery_s:.2f}'
        lines.append(f'| {result.node} | {result.fault} | {value} |')
    return '\n'.join(lines)
