"""robot_node as a real process: packets in, status/grid out, bad packets, link loss, and a GOTO
around a parked robot with the real simulator (sim_node) over DDS."""
import math
import os
import threading
import time

import pytest
from nav_msgs.msg import OccupancyGrid

from roboroos_common import field
from roboroos_common.hardware_interface import (
    EncoderSample,
    HardwareInterfaceError,
    SharedHardwareBlock,
    block_name,
)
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


def read_pwm(block, attempts=5):
    """block.read_pwm(), retried: the node's writer may be descheduled mid-write."""
    for _ in range(attempts - 1):
        try:
            return block.read_pwm()
        except HardwareInterfaceError:
            time.sleep(0.01)
    return block.read_pwm()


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
        hostile = threading.Event()
        hostile_sent = threading.Event()

        def feed():
            sequence = 0
            while not stop.is_set():
                sequence += 1
                packet = make_packet(sequence, graph.node.get_clock().now().to_msg(), robots,
                                     (1.0, 0.5), goto(goal))
                if bad.is_set():
                    packet.robots[1].x = math.nan
                if hostile.is_set() and not hostile_sent.is_set():
                    for _ in range(2):      # a far jump: refused, never the gate's last
                        publisher.publish(make_packet(2**32 - 1, packet.header.stamp, robots,
                                                      (1.0, 0.5), goto(goal)))
                        time.sleep(0.015)   # the node keeps the last packet only (system QoS)
                    # the genuine next packet, its ball flagged invalid at (inf, 123456)
                    packet.ball = BallObservation(x=math.inf, y=123456.0, valid=False)
                    hostile_sent.set()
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
            assert read_pwm(block).write_time_ns > 0           # the 1 kHz loop drives it
            hostile.set()
            assert hostile_sent.wait(timeout=5.0)
            before = graph.collect(f'/robot_{ROBOT_ID}/status', RobotStatus, timeout_s=10.0,
                                   until=lambda m: m.packets_rejected >= 2)[-1]
            after = graph.collect(f'/robot_{ROBOT_ID}/status', RobotStatus, timeout_s=10.0,
                                  until=lambda m: m.packets_received
                                  >= before.packets_received + 10)[-1]
            assert after.packets_rejected == 2                  # the genuine ones all accepted
            assert after.mode == RobotStatus.MODE_NAVIGATE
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


def scenario_yaml(me, ball, parked) -> str:
    """Our robot 1 at me (x, y, heading), an opponent parked at parked, everyone else far."""
    far = [('ours', 0, -1.25, 0.0), ('ours', 2, -1.1, 0.62), ('ours', 3, -1.1, -0.62),
           ('ours', 4, -0.8, -0.62), ('theirs', 0, 1.25, 0.0), ('theirs', 2, 0.8, 0.62),
           ('theirs', 3, 0.8, -0.62), ('theirs', 4, 1.1, -0.62)]
    lines = ['name: robot_node_test', 'description: robot 1 and one parked opponent',
             f'ball: {{x_m: {ball[0]}, y_m: {ball[1]}}}', 'robots:',
             f'  - {{team: ours, id: 1, x_m: {me[0]}, y_m: {me[1]}, heading_rad: {me[2]}}}',
             f'  - {{team: theirs, id: 1, x_m: {parked[0]}, y_m: {parked[1]}, '
             'heading_rad: 1.5708}']
    lines += [f'  - {{team: {t}, id: {i}, x_m: {x}, y_m: {y}, heading_rad: 0.0}}'
              for t, i, x, y in far]
    return '\n'.join(lines) + '\n'


# The default backend: shared memory between sim_node and the robot node.
SIM_BACKEND = 'shm'


class SimulatedMatch:
    """sim_node + robot_node 1; the test plays vision, MAPS and radio from ground truth."""

    def __init__(self, graph, tmp_path, me, ball, parked, backend=SIM_BACKEND):
        scenario = tmp_path / 'robot_node_test.yaml'
        scenario.write_text(scenario_yaml(me, ball, parked))
        run_id = f's{os.getpid()}'
        self.graph = graph
        graph.start('roboroos_sim', 'sim_node', params={'scenario': str(scenario),
                                                        'hw_run_id': run_id,
                                                        'hw_backend': backend})
        graph.wait_for_topic('/sim/ground_truth', timeout_s=20.0)
        graph.start('roboroos_robot', 'robot_node', namespace=f'/robot_{ROBOT_ID}',
                    params={'robot_id': ROBOT_ID, 'hw_run_id': run_id, 'hw_backend': backend})
        graph.wait_for_topic(f'/robot_{ROBOT_ID}/status', timeout_s=20.0)
        self.publisher = graph.publisher(f'/robot_{ROBOT_ID}/rf/packet', RfPacket)
        self.latest: list[VisionFrame] = []
        self.frames = 0
        self.statuses: list[RobotStatus] = []
        self.watchers = []
        graph.node.create_subscription(VisionFrame, '/sim/ground_truth', self._on_truth, 10)
        graph.node.create_subscription(RobotStatus, f'/robot_{ROBOT_ID}/status',
                                       self.statuses.append, 10)

    def _on_truth(self, frame: VisionFrame) -> None:
        self.frames += 1
        self.latest[:] = [frame]
        for watcher in self.watchers:
            watcher(frame)

    def run(self, command, done: threading.Event, timeout_s: float) -> None:
        """Send 25 Hz packets built from the newest ground truth until done or timeout."""
        deadline = time.monotonic() + timeout_s
        sequence = 0
        while not done.is_set() and time.monotonic() < deadline:
            self.graph.check_alive()
            time.sleep(0.04)
            if not self.latest:
                continue
            frame = self.latest[0]
            sequence += 1
            packet = make_packet(sequence, self.graph.node.get_clock().now().to_msg(),
                                 list(frame.robots), (frame.ball.x, frame.ball.y), command)
            age_ns = max(0, time.time_ns() - (frame.header.stamp.sec * 10**9
                                              + frame.header.stamp.nanosec))
            packet.frame_age.sec, packet.frame_age.nanosec = divmod(age_ns, 10**9)
            self.publisher.publish(packet)

    def report(self) -> str:
        me = None
        if self.latest:
            me = [r for r in self.latest[0].robots if r.team == 0 and r.id == ROBOT_ID][0]
            me = (round(me.x, 3), round(me.y, 3), round(me.heading, 2))
        ball = (round(self.latest[0].ball.x, 3), round(self.latest[0].ball.y, 3)) \
            if self.latest else None
        trail = [(m.mode, m.schema, m.kick_case, m.next_cell_x, m.next_cell_y,
                  round(m.compensated_pose.x, 3), round(m.compensated_pose.y, 3),
                  round(m.compensated_pose.theta, 2)) for m in self.statuses[-8:]]
        rejected = self.statuses[-1].packets_rejected if self.statuses else None
        return (f'truth robot {me} ball {ball}; {self.frames} frames; rejected {rejected}; '
                f'last statuses (mode, schema, kick case, next cell, pose) {trail}'
                + self.graph._logs())


def _robot(frame, team, robot_id):
    return [r for r in frame.robots if r.team == team and r.id == robot_id][0]


def test_goto_around_a_parked_robot_with_the_simulator(graph, tmp_path):
    parked = (0.0, 0.0)
    match = SimulatedMatch(graph, tmp_path, (-0.55, 0.0, 0.0), (1.1, 0.62), parked)
    goal = field.world_to_cell(0.6, 0.0)
    closest = [math.inf]
    reached = threading.Event()

    def watch(frame: VisionFrame) -> None:
        me = _robot(frame, 0, ROBOT_ID)
        closest[0] = min(closest[0], math.hypot(me.x - parked[0], me.y - parked[1]))
        if field.in_field(me.x, me.y) and field.world_to_cell(me.x, me.y) == goal:
            reached.set()

    match.watchers.append(watch)
    match.run(goto(goal), reached, timeout_s=30.0)
    assert reached.is_set(), (f'robot {ROBOT_ID} did not reach cell ({goal.col}, {goal.row}) '
                              f'in 30 s; closest approach to the parked robot {closest[0]:.3f} m; '
                              + match.report())
    assert closest[0] > (field.ROBOT_LENGTH_M + field.ROBOT_WIDTH_M) / 2.0


def test_kick_sends_the_ball_toward_the_target_with_the_simulator(graph, tmp_path):
    """The robot starts beside and behind the ball; it must get behind it and kick it on."""
    ball = (0.0, 0.0)
    match = SimulatedMatch(graph, tmp_path, (-0.5, 0.35, 0.0), ball, (0.0, -0.55))
    target = (field.FIELD_LENGTH_M / 2.0, 0.0)
    kicked = threading.Event()
    cases = set()
    match.graph.node.create_subscription(RobotStatus, f'/robot_{ROBOT_ID}/status',
                                         lambda m: cases.add(m.kick_case), 10)

    def watch(frame: VisionFrame) -> None:
        if frame.ball.x > ball[0] + 0.3:
            kicked.set()

    match.watchers.append(watch)
    command = PlannerCommand(robot_id=ROBOT_ID, command=PlannerCommand.KICK, x=target[0],
                             y=target[1])
    match.run(command, kicked, timeout_s=30.0)
    assert kicked.is_set(), f'ball not kicked 0.3 m toward {target} in 30 s; ' + match.report()
    assert 4 in cases and 1 in cases
