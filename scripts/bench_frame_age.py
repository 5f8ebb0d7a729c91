#!/usr/bin/env python3
"""Benchmark the robot's frame-age estimator (roboroos_robot.frame_age) and print a table.

    .venv/bin/python scripts/bench_frame_age.py [--seconds 20] [--seed 1]

No ROS. A synthetic robot weaves; 25 Hz packets arrive 0.18 s after capture plus exponential
jitter (2 ms), 5 % dropped, each with a fixed frame_age of 0.12 s. The encoder heading is fed at
1 kHz. Prints the CPU time per call (time.thread_time, so preemption on a loaded machine is not
counted) of observe_motion() and observe_packet() (the latter includes a motion fit every
fit_every_packets packets), the worst call after the first, and the final errors.
"""
import argparse
import math
import sys
import time

import numpy as np

from roboroos_robot.frame_age import FrameAgeConfig, FrameAgeEstimator

PERIOD_S = 0.04
TRUE_DELAY_S = 0.18
REPORTED_AGE_S = 0.12


def heading(t_s: float) -> float:
    return 0.6 * math.sin(2 * math.pi * 0.3 * t_s) + 0.3 * math.sin(2 * math.pi * 0.9 * t_s + 1.0)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=20.0)
    parser.add_argument('--seed', type=int, default=1)
    args = parser.parse_args()
    print(f'synthetic run: {args.seconds} s, seed {args.seed}, true delay {TRUE_DELAY_S} s, '
          f'reported {REPORTED_AGE_S} s')
    rng = np.random.default_rng(args.seed)
    config = FrameAgeConfig()
    estimator = FrameAgeEstimator(config)
    frames = int(args.seconds / PERIOD_S)
    captures = np.arange(frames) * PERIOD_S
    arrivals = np.maximum.accumulate(captures + TRUE_DELAY_S
                                     + rng.exponential(0.002, frames))
    kept = rng.random(frames) >= 0.05
    noise = rng.normal(0.0, 0.01, frames)
    motion_s, packet_s, worst_packet_s = [], [], 0.0
    packet_errors = []
    next_frame = 0
    for step in range(int((args.seconds + 0.5) / 0.001)):
        now = step * 0.001
        start = time.thread_time()
        estimator.observe_motion(now, heading(now) + 0.7)
        motion_s.append(time.thread_time() - start)
        while next_frame < frames and arrivals[next_frame] <= now:
            i = next_frame
            next_frame += 1
            if not kept[i]:
                continue
            vision = math.remainder(heading(captures[i]) + noise[i], 2 * math.pi)
            start = time.thread_time()
            age = estimator.observe_packet(i, float(arrivals[i]), REPORTED_AGE_S, vision)
            elapsed = time.thread_time() - start
            packet_s.append(elapsed)
            if len(packet_s) > 1:       # the first call pays numpy's one-off warm-up
                worst_packet_s = max(worst_packet_s, elapsed)
            if age is not None:
                packet_errors.append(age - (arrivals[i] - captures[i]))
    result = estimator.estimate()
    late = np.abs(np.array(packet_errors[len(packet_errors) // 2:]))
    rows = [
        ('observe_motion mean (us)', f'{1e6 * np.mean(motion_s):.1f}'),
        ('observe_packet mean (us)', f'{1e6 * np.mean(packet_s):.1f}'),
        ('observe_packet max after the first (ms)', f'{1e3 * worst_packet_s:.2f}'),
        ('first observe_packet (ms)', f'{1e3 * packet_s[0]:.2f}'),
        ('CPU share at 1 kHz + 25 Hz (%)',
         f'{100 * (1000 * np.mean(motion_s) + 25 * np.mean(packet_s)):.2f}'),
        ('fits accepted / rejected', f'{result.fits_accepted} / {result.fits_rejected}'),
        ('final typical age (s)', f'{result.age_s:.4f} (ready {result.ready})'),
        ('per-packet age error, 2nd half, max (ms)', f'{1e3 * late.max():.2f}'),
    ]
    width = max(len(name) for name, _ in rows)
    for name, value in rows:
        print(f'{name:<{width}}  {value}')
    return 0 if result.ready else 1


if __name__ == '__main__':
    sys.exit(main())
