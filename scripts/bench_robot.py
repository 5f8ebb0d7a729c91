#!/usr/bin/env python3
"""Benchmark the robot node's cores (pure Python, no ROS) and print a table.

    .venv/bin/python scripts/bench_robot.py [--loop-seconds 3]

Rows: occupancy grid build, flood fill, one cognitive step (packet -> schema, GOTO with ten
robots), one schema+servo tick (encoders -> PWM on a fake block), path-integration compensation
of a 120 ms old pose; then the 1 kHz SchemaLoop thread's achieved tick rate next to a bare
deadline loop run at the same time in another process (the ratio is the loop's measure:
docs/architecture.md, timing model).
"""
import argparse
import math
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from roboroos_common import field
from roboroos_common.hardware_interface import EncoderSample
from roboroos_common.vocabulary import CommandKind
from roboroos_robot import occupancy_grid, schemas, servo
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.flood_fill import flood_fill
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator, Pose
from roboroos_robot.schema_loop import SchemaLoop

BARE_LOOP = """
import time, sys
period = 1_000_000; end = time.monotonic_ns() + int(float(sys.argv[1]) * 1e9)
nxt = time.monotonic_ns(); ticks = 0; start = nxt
while nxt < end:
    ticks += 1
    nxt += period
    now = time.monotonic_ns()
    if nxt < now:
        nxt = now + period
    d = nxt - time.monotonic_ns()
    if d > 0:
        time.sleep(d * 1e-9)
print(ticks / ((time.monotonic_ns() - start) * 1e-9))
"""


class FakeHardware:
    def __init__(self):
        self.counts = 0

    def read_encoders(self):
        self.counts += 13
        return EncoderSample(self.counts, self.counts + 1, time.time_ns())

    def write_pwm(self, left, right, write_time_ns):
        pass


def timed(function, repeats):
    """Median and 95th percentile of function() in microseconds."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter_ns()
        function()
        samples.append((time.perf_counter_ns() - start) / 1000.0)
    samples.sort()
    return statistics.median(samples), samples[int(0.95 * len(samples)) - 1]


def make_packet(sequence):
    ours = [RobotReport(0, i, -1.0 + 0.35 * i, 0.3 * math.sin(i), 0.0, True) for i in range(5)]
    theirs = [RobotReport(1, i, 0.2 + 0.25 * i, -0.4 + 0.2 * i, math.pi, True) for i in range(5)]
    goal = field.world_to_cell(1.0, -0.5)
    return Packet(sequence, time.time_ns(), 0.12, tuple(ours + theirs), BallReport(0.4, 0.1, True),
                  (CommandReport(2, CommandKind.GOTO, goal.col, goal.row),))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--loop-seconds', type=float, default=3.0)
    args = parser.parse_args()
    os.chdir(Path(__file__).resolve().parent.parent)
    config = occupancy_grid.GridConfig()
    packet = make_packet(1)
    obstacles_list = [occupancy_grid.Obstacle(r.x_m, r.y_m, 0.15) for r in packet.robots[1:]]
    obstacles = occupancy_grid.build_obstacles(obstacles_list, config)
    goal = field.world_to_cell(1.0, -0.5)

    integrator = PathIntegrator()
    now = time.time_ns()
    for tick in range(500):
        integrator.record(now - (500 - tick) * 1_000_000, tick * 0.001, tick * 0.002)
    brain = Cognition(CognitionConfig(robot_id=2), integrator)
    sequence = [1]

    def cognitive_step():
        sequence[0] += 1
        brain.step(make_packet(sequence[0]), time.time_ns(), False)

    loop = SchemaLoop(FakeHardware, schemas.SchemaRunner(schemas.RunnerLimits()),
                      servo.ServoConfig(), PathIntegrator())
    loop.slot.put(schemas.traverse(100.0, 1.0, 2.0))
    tick_time = [time.monotonic_ns()]

    def schema_tick():
        tick_time[0] += 1_000_000
        loop.tick(tick_time[0])

    rows = [
        ('occupancy grid build (10 obstacles)', timed(
            lambda: occupancy_grid.build_obstacles(obstacles_list, config), 2000)),
        ('flood fill 30x15', timed(lambda: flood_fill(obstacles, goal), 2000)),
        ('cognitive step (GOTO, 10 robots)', timed(cognitive_step, 1000)),
        ('schema + servo tick', timed(schema_tick, 20000)),
        ('path integration, 120 ms of history', timed(
            lambda: integrator.compensate(Pose(0.0, 0.0, 0.0), now - 120_000_000), 2000)),
    ]
    print(f'{"what":40s} {"median us":>10s} {"p95 us":>10s}')
    for name, (median, p95) in rows:
        print(f'{name:40s} {median:10.1f} {p95:10.1f}')

    print(f'\nSchemaLoop thread vs bare deadline loop (separate process), '
          f'{args.loop_seconds:.1f} s side by side:')
    threaded = SchemaLoop(FakeHardware, schemas.SchemaRunner(schemas.RunnerLimits()),
                          servo.ServoConfig(), PathIntegrator())
    bare = subprocess.Popen([sys.executable, '-c', BARE_LOOP, str(args.loop_seconds)],
                            stdout=subprocess.PIPE, text=True)
    start_ticks = threaded.state.ticks
    start = time.monotonic()
    threaded.start()
    time.sleep(args.loop_seconds)
    ticks = threaded.state.ticks - start_ticks
    elapsed = time.monotonic() - start
    threaded.stop()
    bare_rate = float(bare.communicate(timeout=args.loop_seconds + 10)[0])
    rate = ticks / elapsed
    print(f'{"schema loop":40s} {rate:10.1f} ticks/s')
    print(f'{"bare loop":40s} {bare_rate:10.1f} ticks/s')
    print(f'{"ratio":40s} {rate / bare_rate:10.3f}')
    servo_against_world()
    return 0


def servo_against_world(ticks: int = 1500) -> None:
    """The PI servo driving robot 1 in roboroos_sim's World (open plane), 1 ms steps."""
    import numpy as np

    from roboroos_common.vocabulary import Team
    from roboroos_sim.world import World

    def response(forward, rotation):
        world = World(field_walls=False)
        for team, robot_id in world.robot_keys():
            world.place_far(team, robot_id)
        config = servo.ServoConfig()
        controller = servo.Servo(config)
        odometry = servo.WheelOdometry(config.speed_window_s)
        measured = []
        for tick, (v, w) in enumerate(zip(forward, rotation, strict=True)):
            odometry.update(*world.encoder_counts(Team.OURS, 1), tick * 1_000_000)
            world.set_pwm(Team.OURS, 1, *controller.step(v, w, odometry.left_mps,
                                                        odometry.right_mps, 0.001))
            world.step(0.001)
            measured.append((odometry.forward_mps, odometry.rotation_radps))
        return np.array(measured)

    zeros = np.zeros(ticks)
    step = response(np.full(ticks, 1.0), zeros)
    ramp = np.minimum(np.arange(ticks) * 0.002, 1.0)
    ramped = response(ramp, zeros)
    turn = np.minimum(np.arange(ticks) * 0.04, 8.0)
    turned = response(zeros, turn)
    print('\nPI servo (default gains) against roboroos_sim World, field robot:')
    print(f'{"1 m/s step: overshoot":40s} {100 * (step[:, 0].max() - 1.0):10.1f} %')
    print(f'{"1 m/s step: time to 95 %":40s} {np.argmax(step[:, 0] > 0.95):10d} ms')
    print(f'{"2 m/s^2 ramp: worst lag 0.1-0.5 s":40s} '
          f'{np.abs(ramped[100:500, 0] - ramp[100:500]).max():10.3f} m/s')
    print(f'{"40 rad/s^2 ramp to 8 rad/s: overshoot":40s} '
          f'{100 * (turned[:, 1].max() / 8.0 - 1.0):10.1f} %')


if __name__ == '__main__':
    sys.exit(main())
