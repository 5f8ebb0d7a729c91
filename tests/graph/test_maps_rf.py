"""maps_node + rf_node over DDS: a vision frame in, a packet out at a robot's receiver.

The test publishes VisionFrames (capture stamp = wall clock now) and a PLAY referee state; the
ball's x carries the frame index in whole millimetres so each received packet can be matched to
the capture stamp of the frame it was built from.
"""
import math
import threading
import time

import pytest
from nav_msgs.msg import OccupancyGrid

from roboroos_common.stamps import time_msg_s, to_s
from roboroos_msgs.msg import (
    BallObservation,
    CommandList,
    PlannerCommand,
    RefereeState,
    RfPacket,
    RobotObservation,
    VisionFrame,
)

pytestmark = pytest.mark.graph
DELAY_S = 0.08
OURS = [(-1.30, 0.0, 0.0), (-0.40, 0.20, 0.0), (-0.60, -0.30, 0.5), (0.30, 0.40, 3.0),
        (0.20, -0.45, -1.0)]
THEIRS = [(1.30, 0.0, math.pi), (0.50, 0.10, 3.0), (0.70, -0.40, 2.0), (-0.20, 0.50, 0.0),
          (0.90, 0.30, -2.5)]


def ball_x(index: int) -> float:
    return -0.5 + 0.001 * (index % 900)


def make_frame(index: int, stamp_s: float, poison: str = '') -> VisionFrame:
    msg = VisionFrame()
    msg.header.stamp = time_msg_s(stamp_s)
    msg.header.frame_id = 'field'
    msg.frame_number = index
    for team, poses in ((RobotObservation.TEAM_OURS, OURS), (RobotObservation.TEAM_THEIRS,
                                                              THEIRS)):
        for robot_id, (x, y, heading) in enumerate(poses):
            msg.robots.append(RobotObservation(team=team, id=robot_id, x=x, y=y, heading=heading,
                                               confidence=1.0, valid=True))
    if poison == 'nan':   # the ball stays good: it carries the frame index
        msg.robots[1].x = math.nan
        msg.robots[7].heading = math.inf
    elif poison == 'missing':
        msg.robots = msg.robots[:3]
    msg.ball = BallObservation(x=ball_x(index), y=0.1, confidence=1.0, valid=True)
    return msg


def test_vision_frame_to_robot_packet_with_delay_and_bad_frames(graph):
    maps = graph.start('roboroos_maps', 'maps_node')
    rf = graph.start('roboroos_maps', 'rf_node', params={
        'delay_mean_s': DELAY_S, 'delay_jitter_s': 0.0, 'seed': 3,
        'frame_age_estimate_mode': 'measured'})
    frames = graph.publisher('/vision/frame', VisionFrame)
    referee = graph.publisher('/referee/state', RefereeState)
    graph.wait_for_topic('/maps/commands', timeout_s=30.0)
    graph.wait_for_topic('/robot_1/rf/packet', timeout_s=30.0)

    captures: dict[int, float] = {}
    stop = threading.Event()

    def publish_loop():
        index = 0
        while not stop.is_set():
            state = RefereeState(stage=RefereeState.STAGE_PLAY, half=1)
            state.header.stamp = time_msg_s(time.time())
            referee.publish(state)
            # Every 10th frame is bad: NaN, a missing half, or a stamp 1 s out of order or far
            # in the future (2038, a frame that once stopped every later one).
            poison = {3: 'nan', 6: 'missing'}.get(index % 10, '')
            stamp_s = {9: time.time() - 1.0, 19: 2147483651.0}.get(index % 20, time.time())
            if index % 10 != 9:
                captures[index] = stamp_s
            frames.publish(make_frame(index, stamp_s, poison))
            index += 1
            stop.wait(0.04)

    publisher = threading.Thread(target=publish_loop, daemon=True)
    publisher.start()
    try:
        commands = graph.collect('/maps/commands', CommandList, count=5, timeout_s=20.0)
        grids = graph.collect('/maps/potential_field', OccupancyGrid, count=1, timeout_s=10.0)
        received = []

        def on_packet(msg):
            received.append((time.time(), msg))
            return len(received) >= 40

        graph.collect('/robot_1/rf/packet', RfPacket, timeout_s=30.0,
                      until=lambda m: on_packet(m))
    finally:
        stop.set()
        publisher.join(timeout=2.0)

    assert maps.alive() and rf.alive()
    command = commands[-1]
    assert len(command.commands) == 5
    assert sum(c.command in (PlannerCommand.KICK, PlannerCommand.KICKOFF)
               for c in command.commands) == 1
    assert to_s(command.header.stamp) == pytest.approx(captures[command.frame_number],
                                                            abs=1e-6)
    grid = grids[0]
    assert grid.header.frame_id == 'field' and grid.info.width * grid.info.height == len(grid.data)
    assert min(grid.data) >= 0 and max(grid.data) <= 100

    sequences = [m.sequence for _, m in received]
    assert sequences == sorted(sequences)
    ages = []
    for arrival_s, packet in received:
        assert len(packet.robots) == 10 and len(packet.commands) == 5
        assert [(r.team, r.id) for r in packet.robots] == [(t, i) for t in (0, 1)
                                                           for i in range(5)]
        assert packet.robots[3].x == pytest.approx(OURS[3][0], abs=0.0006)
        assert packet.robots[9].heading == pytest.approx(THEIRS[4][2], abs=0.013)
        index = round((packet.ball.x + 0.5) * 1000.0)
        capture = [s for i, s in captures.items() if i % 900 == index]
        assert capture, f'packet ball x {packet.ball.x} matches no published frame'
        frame_age = packet.frame_age.sec + packet.frame_age.nanosec * 1e-9
        stamp_s = to_s(packet.header.stamp)
        # 'measured': frame age = transmission stamp - capture stamp of the frame the commands
        # were planned from. Its poses are that frame's, or, when rf never had it (at start-up
        # MAPS can plan on a frame rf's subscription missed), the newest rf had
        # (frame_matcher.FrameMatcher): a CI run saw frame 4's poses with frame 1's plan.
        assert packet.frame_number in captures, packet.frame_number
        assert frame_age == pytest.approx(stamp_s - captures[packet.frame_number], abs=0.002), (
            index, packet.frame_number, packet.sequence, sorted(captures)[-5:])
        assert arrival_s - stamp_s < 0.2
        ages.append(frame_age)
        if packet.robots[1].valid:
            assert packet.robots[1].x == pytest.approx(OURS[1][0], abs=0.0006)
    ages.sort()
    median = ages[len(ages) // 2]
    # Injected 80 ms plus planning and two DDS hops; never less than the injected delay.
    assert ages[0] >= DELAY_S - 0.001
    assert median < DELAY_S + 0.06, f'median frame age {median:.3f} s'


def test_broadcast_loss_hits_every_receiver_alike(graph):
    # rf_node alone, fed by the test; only broadcast loss: robots 1 and 2 miss the same packets.
    graph.start('roboroos_maps', 'rf_node', params={
        'delay_mean_s': 0.02, 'delay_jitter_s': 0.005, 'broadcast_loss_ratio': 0.3,
        'receiver_loss_ratio': 0.0, 'seed': 11})
    frames = graph.publisher('/vision/frame', VisionFrame)
    commands = graph.publisher('/maps/commands', CommandList)
    graph.wait_for_topic('/robot_2/rf/packet', timeout_s=30.0)
    got = {1: {}, 2: {}}
    lock = threading.Lock()

    def keep(robot_id):
        def on_packet(msg):
            with lock:
                got[robot_id][msg.sequence] = to_s(msg.header.stamp)
        return on_packet

    subscriptions = [graph.node.create_subscription(RfPacket, f'/robot_{i}/rf/packet', keep(i),
                                                    10) for i in (1, 2)]
    deadline = time.monotonic() + 10.0
    while not all(s.get_publisher_count() >= 1 for s in subscriptions):
        assert time.monotonic() < deadline, 'probe subscriptions never matched rf_node'
        time.sleep(0.05)
    sent = 60
    for index in range(sent):
        stamp_s = time.time()
        frames.publish(make_frame(index, stamp_s))
        msg = CommandList(frame_number=index)
        msg.header.stamp = time_msg_s(stamp_s)
        msg.commands = [PlannerCommand(robot_id=i, command=PlannerCommand.HALT) for i in range(5)]
        commands.publish(msg)
        time.sleep(0.04)
    time.sleep(0.5)
    for subscription in subscriptions:
        graph.node.destroy_subscription(subscription)
    graph.check_alive()
    with lock:
        assert got[1] and got[2], 'no packet reached robot 1 or robot 2'
        # Compare from the first packet both subscriptions could have seen.
        first = max(min(got[1]), min(got[2]))
        seen = {i: {s for s in got[i] if s >= first} for i in (1, 2)}
        assert seen[1] == seen[2], ('broadcast loss must be the same for every receiver: '
                                    f'only 1: {sorted(seen[1] - seen[2])}, '
                                    f'only 2: {sorted(seen[2] - seen[1])}')
        span = sent - first
        received = len(seen[1])
        assert 0 < received < span, f'{received} of {span} packets: no loss, or all lost'
        # Loss 0.3: 0.7 * span expected, within 4 standard deviations (+1 for the first one).
        assert abs(received - 0.7 * span) < 4 * math.sqrt(span * 0.3 * 0.7) + 1
        for sequence, stamp_s in got[1].items():
            assert got[2][sequence] == stamp_s   # one transmission, one stamp
