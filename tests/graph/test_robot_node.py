"""robot_node as a real process: packets in, status/grid out, bad packets, link loss, and a GOTO
around a parked robot with the real simulator (sim_node) over DDS."""
import math
import os
import threading
import time

import pytest
from nav_msgs.msg import OccupancyGrid

from roboroos_common import field
from roboroos_common.hardware_interface import EncoderSample, SharedHardwareBlock, block_name
from roboroos_msgs.msg import (
    BallObservation,
    PlannerCommand,
    RfPacket,
    RobotObservation,
    RobotStatus,
    VisionFrame,
)

pytestmark = pytest.mark.graph
ROBOT_ID = 1


def make_packet(sequence, stamp, robots, ball_xy, command):
    msg = RfPacket()
    msg.header.stamp = stamp
    msg.header.frame_id = 'field'
    msg.sequence = sequence
    msg.frame_age.sec, msg.frame_age.nanosec = 0, 20_000_000
    msg.robots = robots
    msg.ball = BallObservation(x=ball_xy[0], y=ball_xy[1], confidence=1.0, valid=True)
    msg.commands = [command]
    return msg


def observation(team, robot_id, x, y, heading):
    return RobotObservation(team=team, id=robot_id, x=x, y=y, heading=heading, confidence=1.0,
                            valid=True)


def goto(cell):
    return PlannerCommand(robot_id=ROBOT_ID, command=PlannerCommand.GOTO, x=float(cell.col),
                          y=float(cell.row))


def test_status_grid_rejections_and_no_link(graph):
    run_id = f'g{os.getpid()}'
    block = SharedHardwareBlock(block_name(run_id, 'ours', ROBOT_ID), create=True)
    try:
        block.write_encoders(EncoderSample(0, 0, time.time_ns()))
        graph.start('roboroos_robot', 'robot_node', namespace=f'/robot_{ROBOT_ID}',
                    params={'robot_id': ROBOT_ID, 'hw_run_id': run_id, 'packet_timeout_s': 0.5})
        publisher = graph.publisher(f'/robot_{ROBOT_ID}/rf/packet', RfPacket)
        graph.wait_for_topic(f'/robot_{ROBOT_ID}/status', timeout_s=20.0)
        robots = [observation(0, ROBOT_ID, -0.5, 0.0, 0.0), observation(1, 2, 0.0, 0.0, 0.0)]
        goal = field.world_to_cell(0.5, 0.0)
        stop = threading.Event()
        bad = threading.Event()

        def feed():
            sequence = 0
            while not stop.is_set():
                sequence += 1
                packet = make_packet(sequence, graph.node.get_clock().now().to_msg(), robots,
                                     (1.0, 0.5), goto(goal))
                if bad.is_set():
                    packet.robots[1].x = math.nan
                publisher.publish(packet)
                time.sleep(0.04)

        feeder = threading.Thread(target=feed, daemon=True)
        feeder.start()
        try:
            navigating = graph.collect(
                f'/robot_{ROBOT_ID}/status', RobotStatus, timeout_s=20.0,
                until=lambda m: m.mode == RobotStatus.MODE_NAVIGATE and m.schema_rate_hz > 0.0)
            status = navigating[-1]
            assert (status.target_cell_x, status.target_cell_y) == (goal.col, goal.row)
            assert status.next_cell_x >= 0 and status.packets_rejected == 0
            assert status.schema_rate_hz > 0.0
            grid = graph.collect(f'/robot_{ROBOT_ID}/grid', OccupancyGrid, timeout_s=10.0)[0]
            assert (grid.info.width, grid.info.height) == (field.GRID_COLS, field.GRID_ROWS)
            assert grid.header.frame_id == 'field'
            parked = field.world_to_cell(0.0, 0.0)
            assert grid.data[parked.row * field.GRID_COLS + parked.col] == 100
            assert grid.data[goal.row * field.GRID_COLS + goal.col] == 0
            assert block.read_pwm().write_time_ns > 0           # the 1 kHz loop drives it
            bad.set()
            rejected = graph.collect(f'/robot_{ROBOT_ID}/status', RobotStatus, timeout_s=10.0,
                                     until=lambda m: m.packets_rejected >= 5)
            assert rejected[-1].mode == RobotStatus.MODE_NAVIGATE   # kept going on what it had
        finally:
            stop.set()
            feeder.join(timeout=2.0)
        halted = graph.collect(f'/robot_{ROBOT_ID}/status', RobotStatus, timeout_s=10.0,
                               until=lambda m: m.mode == RobotStatus.MODE_NO_LINK
                               and m.schema == RobotStatus.SCHEMA_HALT)
        assert halted[-1].packets_received >= halted[-1].packets_rejected >= 5
    finally:
        block.close()


SCENARIO = """name: robot_goto_test
description: our robot 1 west of an opponent parked on the centre spot; everyone else far.
ball: {x_m: 1.1, y_m: 0.62}
robots:
  - {team: ours, id: 0, x_m: -1.25, y_m: 0.0, heading_rad: 0.0}
  - {team: ours, id: 1, x_m: -0.55, y_m: 0.0, heading_rad: 0.0}
  - {team: ours, id: 2, x_m: -1.1, y_m: 0.62, heading_rad: 0.0}
  - {team: ours, id: 3, x_m: -1.1, y_m: -0.62, heading_rad: 0.0}
  - {team: ours, id: 4, x_m: -0.8, y_m: -0.62, heading_rad: 0.0}
  - {team: theirs, id: 0, x_m: 1.25, y_m: 0.0, heading_rad: 3.14159}
  - {team: theirs, id: 1, x_m: 0.0, y_m: 0.0, heading_rad: 1.5708}
  - {team: theirs, id: 2, x_m: 0.8, y_m: 0.62, heading_rad: 0.0}
  - {team: theirs, id: 3, x_m: 0.8, y_m: -0.62, heading_rad: 0.0}
  - {team: theirs, id: 4, x_m: 1.1, y_m: -0.62, heading_rad: 0.0}
"""


def test_goto_around_a_parked_robot_with_the_simulator(graph, tmp_path):
    scenario = tmp_path / 'robot_goto.yaml'
    scenario.write_text(SCENARIO)
    run_id = f's{os.getpid()}'
    graph.start('roboroos_sim', 'sim_node', params={'scenario': str(scenario),
                                                    'hw_run_id': run_id})
    graph.wait_for_topic('/sim/ground_truth', timeout_s=20.0)
    graph.start('roboroos_robot', 'robot_node', namespace=f'/robot_{ROBOT_ID}',
                params={'robot_id': ROBOT_ID, 'hw_run_id': run_id})
    graph.wait_for_topic(f'/robot_{ROBOT_ID}/status', timeout_s=20.0)
    publisher = graph.publisher(f'/robot_{ROBOT_ID}/rf/packet', RfPacket)
    goal = field.world_to_cell(0.6, 0.0)
    latest: list[VisionFrame] = []
    closest = [math.inf]
    reached = threading.Event()

    def on_truth(frame: VisionFrame) -> None:
        latest[:] = [frame]
        me = [r for r in frame.robots if r.team == 0 and r.id == ROBOT_ID][0]
        parked = [r for r in frame.robots if r.team == 1 and r.id == 1][0]
        closest[0] = min(closest[0], math.hypot(me.x - parked.x, me.y - parked.y))
        if field.in_field(me.x, me.y) and field.world_to_cell(me.x, me.y) == goal:
            reached.set()

    graph.node.create_subscription(VisionFrame, '/sim/ground_truth', on_truth, 10)
    deadline = time.monotonic() + 30.0
    sequence = 0
    while not reached.is_set() and time.monotonic() < deadline:
        graph.check_alive()
        time.sleep(0.04)
        if not latest:
            continue
        frame = latest[0]
        sequence += 1
        packet = make_packet(sequence, graph.node.get_clock().now().to_msg(),
                             list(frame.robots), (frame.ball.x, frame.ball.y), goto(goal))
        age_ns = max(0, time.time_ns() - (frame.header.stamp.sec * 10**9
                                          + frame.header.stamp.nanosec))
        packet.frame_age.sec, packet.frame_age.nanosec = divmod(age_ns, 10**9)
        publisher.publish(packet)
    assert reached.is_set(), (f'robot {ROBOT_ID} did not reach cell ({goal.col}, {goal.row}) '
                              f'in 30 s; closest approach to the parked robot {closest[0]:.3f} m')
    assert closest[0] > (field.ROBOT_LENGTH_M + field.ROBOT_WIDTH_M) / 2.0
