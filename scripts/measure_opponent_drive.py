#!/usr/bin/env python3
"""Measure how PWM maps to settled speed and turn rate in roboroos_sim.world (no ROS).

The numbers behind roboroos_sim.drive_model.FIELD_ROBOT_RESPONSE / GOALKEEPER_RESPONSE (the
opponents' feed-forward). Each row holds one PWM on an open plane for SETTLE_S and prints the body's
speed (both wheels at +pwm) and turn rate (left -pwm, right +pwm), for a field robot (their 1)
and the goalkeeper (their 0), next to what the SettledResponse predicts.

Run from anywhere: .venv/bin/python scripts/measure_opponent_drive.py
"""
import math
import os
import sys
from pathlib import Path

from roboroos_common.vocabulary import Team
from roboroos_sim import world
from roboroos_sim.opponents import settled_response

SETTLE_S = 4.0      # the field robot's speed time constant is ~0.6 s
STEP_S = 0.001
PWMS = (0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.6, 0.7, 0.8, 1.0)


def settle(sim: world.World, robot_id: int, left: float, right: float):
    sim.place_far(Team.THEIRS, robot_id)
    state = sim.robot_state(Team.THEIRS, robot_id)
    # face +y: every robot is parked on one line along x, so nothing is in the way
    sim.place_robot(Team.THEIRS, robot_id, state.x_m, state.y_m, math.pi / 2.0)
    sim.set_pwm(Team.THEIRS, robot_id, left, right)
    for _ in range(round(SETTLE_S / STEP_S)):
        sim.step(STEP_S)
    state = sim.robot_state(Team.THEIRS, robot_id)
    sim.set_pwm(Team.THEIRS, robot_id, 0.0, 0.0)
    sim.place_far(Team.THEIRS, robot_id)
    return math.hypot(state.vx_mps, state.vy_mps), state.omega_radps


def main() -> int:
    os.chdir(Path(__file__).resolve().parents[1])
    print(f'{sys.executable} scripts/measure_opponent_drive.py  (settle {SETTLE_S} s, '
          f'step {STEP_S * 1e3:.0f} ms)')
    sim = world.World(field_walls=False)
    for team, robot_id in sim.robot_keys():
        sim.place_far(team, robot_id)
    print('| PWM | field m/s (model) | field rad/s (model) | keeper m/s (model) '
          '| keeper rad/s (model) |')
    print('|---|---|---|---|---|')
    for pwm in PWMS:
        cells = []
        for robot_id in (1, 0):
            model = settled_response(robot_id)
            speed, _ = settle(sim, robot_id, pwm, pwm)
            _, turn = settle(sim, robot_id, -pwm, pwm)
            cells.append(f'{speed:.3f} ({model.settled_speed_mps(pwm):.3f})')
            cells.append(f'{turn:.2f} ({model.settled_turn_radps(pwm):.2f})')
        print(f'| {pwm:.2f} | ' + ' | '.join(cells) + ' |')
    return 0


if __name__ == '__main__':
    sys.exit(main())
