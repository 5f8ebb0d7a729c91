"""Closed loop without ROS: cognition + schema loop + servo driving a simulated robot.

A differential-drive robot with first-order motors (as in test_servo) gets 25 Hz packets whose
poses are 120 ms old; its 1 kHz SchemaLoop reads simulated encoders. It must reach a GOTO cell
around a parked opponent, never entering the opponent's footprint.
"""
import collections
import math

import numpy as np
import pytest

from roboroos_common import field, robot_hardware
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import cognition, packet_checks, schemas, servo
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator
from roboroos_robot.schema_loop import SchemaLoop

ROBOT_ID = 1
TAU_S = robot_hardware.FIELD_TOP_SPEED_MPS / robot_hardware.FIELD_MAX_ACCEL_MPS2


class SimRobot:
    """Kinematic differential drive with first-order wheel motors; serves the hardware API."""

    def __init__(self, x_m, y_m, heading_rad):
        self.x, self.y, self.heading = x_m, y_m, heading_rad
        self.v_left = self.v_right = 0.0
        self.left_m = self.right_m = 0.0
        self.pwm = (0.0, 0.0)
        self.time_ns = 1_000_000

    def read_encoders(self):
        from roboroos_common.hardware_interface import EncoderSample
        per = robot_hardware.METRES_PER_COUNT
        return EncoderSample(math.floor(self.left_m / per), math.floor(self.right_m / per),
                             self.time_ns)

    def write_pwm(self, left, right, write_time_ns):
        self.pwm = (left, right)

    def step(self, dt_s):
        top = robot_hardware.FIELD_TOP_SPEED_MPS
        self.v_left += (self.pwm[0] * top - self.v_left) / TAU_S * dt_s
        self.v_right += (self.pwm[1] * top - self.v_right) / TAU_S * dt_s
        self.left_m += self.v_left * dt_s
        self.right_m += self.v_right * dt_s
        v = (self.v_left + self.v_right) / 2
        w = (self.v_right - self.v_left) / robot_hardware.WHEEL_TRACK_M
        self.x += v * math.cos(self.heading + w * dt_s / 2) * dt_s
        self.y += v * math.sin(self.heading + w * dt_s / 2) * dt_s
        self.heading = field.wrap_angle(self.heading + w * dt_s)
        self.time_ns += int(dt_s * 1e9)


def run_match(start, goal_cell, parked, seconds, latency_s=0.12, integrate=True):
    robot = SimRobot(*start)
    integrator = PathIntegrator(0.5, integrate)
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID), integrator)
    loop = SchemaLoop(lambda: robot, schemas.SchemaRunner(schemas.RunnerLimits(3.0, 40.0)),
                      servo.ServoConfig(), integrator)
    history = collections.deque()
    trace, aligns, last_kind = [], 0, None
    sequence = 0
    for tick in range(int(seconds * 1000)):
        now_ns = robot.time_ns
        history.append((now_ns, robot.x, robot.y, robot.heading))
        if tick % 40 == 0 and tick > 0:
            capture_ns = now_ns - int(latency_s * 1e9)
            old = next(h for h in history if h[0] >= capture_ns)
            while history and history[0][0] < capture_ns - 10**8:
                history.popleft()
            sequence += 1
            packet = Packet(sequence, now_ns, latency_s,
                            (RobotReport(0, ROBOT_ID, old[1], old[2], old[3], True),
                             RobotReport(1, 0, parked[0], parked[1], 0.0, True)),
                            BallReport(1.2, 0.6, True),
                            (CommandReport(ROBOT_ID, CommandKind.GOTO, goal_cell.col,
                                           goal_cell.row),))
            assert packet_checks.packet_problems(packet, packet_checks.CheckConfig()) == []
            decision = brain.step(packet, now_ns, False)
            assert decision.mode == cognition.MODE_NAVIGATE
            assert not decision.problem, decision.problem
            loop.slot.put(decision.schema)
            if decision.schema.kind == schemas.SchemaKind.ALIGN and last_kind != 'align':
                aligns += 1
            last_kind = 'align' if decision.schema.kind == schemas.SchemaKind.ALIGN else 'other'
        loop.tick(now_ns)
        robot.step(0.001)
        trace.append((robot.x, robot.y))
    return robot, np.array(trace), aligns


def test_goto_reaches_the_goal_cell_around_a_parked_robot():
    parked = (0.0, 0.0)
    goal = field.world_to_cell(0.6, 0.0)
    robot, trace, _ = run_match((-0.6, 0.0, 0.0), goal, parked, seconds=6.0)
    assert field.world_to_cell(robot.x, robot.y) == goal
    assert math.hypot(robot.v_left, robot.v_right) < 0.05          # halted there
    closest = np.hypot(trace[:, 0] - parked[0], trace[:, 1] - parked[1]).min()
    assert closest > field.ROBOT_WIDTH_M                             # never touched it


def test_without_path_integration_the_robot_turns_more_often():
    parked = (0.0, 0.0)
    goal = field.world_to_cell(0.6, 0.0)
    _, _, with_pi = run_match((-0.6, 0.0, 0.0), goal, parked, 6.0)
    _, _, without_pi = run_match((-0.6, 0.0, 0.0), goal, parked, 6.0, integrate=False)
    assert without_pi > with_pi


def test_link_watchdog_expires_after_its_timeout():
    watchdog = packet_checks.LinkWatchdog(0.5)
    assert watchdog.expired(0.0)                 # nothing received yet
    watchdog.feed(10.0)
    assert not watchdog.expired(10.4)
    assert watchdog.expired(10.6)


def test_packet_loss_halts_the_robot_smoothly():
    """Packets stop mid-run: the running schema ends at its length, then NO_LINK's Halt."""
    robot = SimRobot(-0.8, 0.0, 0.0)
    integrator = PathIntegrator()
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID), integrator)
    loop = SchemaLoop(lambda: robot, schemas.SchemaRunner(schemas.RunnerLimits(3.0, 40.0)),
                      servo.ServoConfig(), integrator)
    watchdog = packet_checks.LinkWatchdog(0.5)
    goal = field.world_to_cell(1.0, 0.0)
    speeds = []
    for tick in range(3000):
        now_s = tick * 0.001
        if tick % 40 == 0 and tick < 800:        # link lost after 0.8 s, at speed
            packet = Packet(tick + 1, robot.time_ns, 0.0,
                            (RobotReport(0, ROBOT_ID, robot.x, robot.y, robot.heading, True),),
                            BallReport(1.2, 0.6, True),
                            (CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row),))
            loop.slot.put(brain.step(packet, robot.time_ns, False).schema)
            watchdog.feed(now_s)
        if watchdog.expired(now_s) and loop.state.schema.tag != 'no-link':
            loop.slot.put(brain.no_link().schema)
        loop.tick(robot.time_ns)
        robot.step(0.001)
        speeds.append((robot.v_left + robot.v_right) / 2)
    speeds = np.array(speeds)
    assert speeds[790] > 0.8                                  # it was moving when cut off
    assert abs(speeds[-1]) < 0.01 and loop.state.schema.tag == 'no-link'
    assert np.abs(np.diff(speeds)).max() < 0.005              # no jerk: < 5 m/s^2 at 1 ms


class SimKeeper(SimRobot):
    """The four-motor goalkeeper: 8.1 m/s^2 from rest, 2.5 m/s top speed."""

    def step(self, dt_s):
        top = robot_hardware.GOALKEEPER_TOP_SPEED_MPS
        tau = top / robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2
        self.v_left += (self.pwm[0] * top - self.v_left) / tau * dt_s
        self.v_right += (self.pwm[1] * top - self.v_right) / tau * dt_s
        self.left_m += self.v_left * dt_s
        self.right_m += self.v_right * dt_s
        v = (self.v_left + self.v_right) / 2
        w = (self.v_right - self.v_left) / robot_hardware.WHEEL_TRACK_M
        self.x += v * math.cos(self.heading + w * dt_s / 2) * dt_s
        self.y += v * math.sin(self.heading + w * dt_s / 2) * dt_s
        self.heading = field.wrap_angle(self.heading + w * dt_s)
        self.time_ns += int(dt_s * 1e9)


def test_goalkeeper_follows_the_ball_along_its_line_and_stays_in_the_area():
    guard_x = -field.FIELD_LENGTH_M / 2 + 0.10
    keeper = SimKeeper(guard_x, 0.0, 0.0)
    integrator = PathIntegrator()
    brain = Cognition(CognitionConfig(robot_id=0, role='goalkeeper'), integrator)
    keeper_servo = servo.ServoConfig(top_speed_mps=robot_hardware.GOALKEEPER_TOP_SPEED_MPS,
                                     max_accel_mps2=robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2)
    loop = SchemaLoop(lambda: keeper, schemas.SchemaRunner(schemas.RunnerLimits(8.1, 15.0)),
                      keeper_servo, integrator)
    ball_y = [0.2] * 2000 + [-0.2] * 2000
    positions = []
    for tick in range(4000):
        if tick % 40 == 0:
            packet = Packet(tick + 1, keeper.time_ns, 0.0,
                            (RobotReport(0, 0, keeper.x, keeper.y, keeper.heading, True),),
                            BallReport(-0.3, ball_y[tick], True),
                            (CommandReport(0, CommandKind.GOTO, 1, 7),))
            decision = brain.step(packet, keeper.time_ns, False)
            assert decision.mode == cognition.MODE_GOALKEEPER
            loop.slot.put(decision.schema)
        loop.tick(keeper.time_ns)
        keeper.step(0.001)
        positions.append((keeper.x, keeper.y))
    positions = np.array(positions)
    assert positions[1999, 1] == pytest.approx(0.2, abs=0.03)       # followed the ball to +y
    assert positions[-1, 1] == pytest.approx(-0.2, abs=0.03)        # and back across
    assert all(field.in_defence_area(x, y) for x, y in positions)
