"""A node that runs and says nothing while its input flows: the match has it killed, and the
supervisor restarts it.

The supervisor (supervisor.py) sees exits only. Seen once in tests/graph/test_faults.py
(2026-12-25): after the camera and then vision were killed -9 and restarted, the new vision
process spun in rcl take on its image subscription without ever getting an image (a Fast DDS
reader stuck after a killed shared-memory writer, as in eProsima/Fast-DDS#5053), at 46 % of a
core, for the rest of the match: no frame, no packet, every robot halted, and the test timed out.
A fresh process reads again. The same can befall any node that reads a topic whose writer was
killed, so the PC's pipeline is watched: vision (camera images in, frames out), MAPS (frames in,
commands out) and RF (commands in, packets out), each of which publishes for every input message.
The robots are not: one whose packet reader is stuck still publishes its status (NO_LINK), and
on a host of its own (scripts/hosts.py) what the match hears of its packets is not what it hears.
No ROS and no clock here: match.py passes monotonic seconds.
"""
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass

from roboroos_common import topics

# a node's silence (s) that counts as a hang: a restarted camera or vision is back within 2-6 s
# (tests/graph/test_faults.py recovery tables), a SIGSTOP lasts 2 s there
HANG_S = 10.0
# its input must have been heard this recently (s): a node whose input stopped is waiting, not hung
INPUT_HEARD_S = 2.0
# kills of one node in a match: a node that is silent again after this many fresh starts is not
# helped by another (or the monitor's own reader is the stuck one); the watch leaves it alone
MAX_KILLS = 3


@dataclass(frozen=True)
class Watched:
    """A node (its supervisor key) that publishes on output whenever input brings a message."""

    node: str
    input_node: str                 # who publishes input_topic
    input_topic: str
    output_topics: tuple[str, ...]  # any of them heard is output
    what: str                       # what it sends, for the log: 'frame', 'command list', ...


def pipeline(robot_count: int) -> tuple[Watched, ...]:
    """The watched nodes (supervisor keys, match_config.node_specs) of a match with robot_count
    robots of ours: RF's output is every robot's packets (its channel may lose all of one's)."""
    packets = tuple(f'{topics.robot_namespace(robot_id)}/{topics.RF_PACKET}'
                    for robot_id in range(robot_count))
    return (Watched('vision', 'camera', topics.CAMERA_IMAGE, (topics.VISION_FRAME,), 'frame'),
            Watched('maps', 'vision', topics.VISION_FRAME, (topics.MAPS_COMMANDS,),
                    'command list'),
            Watched('rf', 'maps', topics.MAPS_COMMANDS, packets, 'packet'))


def quiet_s(last_output_s: float | None, started_s: float, now_s: float) -> float:
    """How long a node started at started_s has said nothing: since its start or its last output
    at last_output_s (None: none yet), whichever is later."""
    return now_s - (started_s if last_output_s is None else max(last_output_s, started_s))


def hung(last_output_s: float | None, started_s: float, last_input_s: float | None,
         input_started_s: float, now_s: float, hang_s: float = HANG_S) -> bool:
    """True when the node (as quiet_s) has said nothing for hang_s while its input's publisher,
    started at input_started_s, has run for hang_s too (a restarted one explains a silence) and
    was heard in the last INPUT_HEARD_S (a node whose input stopped waits for it)."""
    return (quiet_s(last_output_s, started_s, now_s) >= hang_s
            and now_s - input_started_s >= hang_s
            and last_input_s is not None and now_s - last_input_s <= INPUT_HEARD_S)


def hung_nodes(watched: tuple[Watched, ...], heard_s: Mapping[str, float],
               started_at: Callable[[str], float | None], kills: Mapping[str, int],
               now_s: float) -> Iterator[tuple[Watched, float]]:
    """(node, its silence in s) for each running watched node that is hung now and has been
    killed fewer than MAX_KILLS times.

    Args:
        heard_s: {topic: when the match last heard it (monotonic s)}.
        started_at: the supervisor's start time of a node's running process (None: not running,
            or no such node: it and what it feeds are not watched).
        kills: {node: times this watch killed it}.
    """
    for entry in watched:
        started_s, input_started_s = started_at(entry.node), started_at(entry.input_node)
        if (started_s is None or input_started_s is None
                or kills.get(entry.node, 0) >= MAX_KILLS):
            continue
        last_output_s = max((heard_s[topic] for topic in entry.output_topics
                             if topic in heard_s), default=None)
        if hung(last_output_s, started_s, heard_s.get(entry.input_topic), input_started_s,
                now_s):
            yield entry, quiet_s(last_output_s, started_s, now_s)
