"""Pacing a fast loop by absolute deadlines on the monotonic clock (no ROS).

A plain thread that sleeps to absolute deadlines holds 1 kHz at a few % of a core where an rclpy
timer costs a quarter of one (measured: docs/robot.md, "Threads"). Ticks the OS made late are caught
up back to back, so the loop keeps its rate through the short delays a loaded machine causes
every few milliseconds; after a real stall (behind by more than max_catch_up_s) it gives the lost
time up instead of bursting. Callers integrate with the measured time step either way.
The same pacer runs the robots' schema loops, the simulator's physics, the opponents' control loop
and the bare reference loop of the benchmarks, so their tick rates compare like for like.
"""
import time
from collections.abc import Callable


class DeadlinePacer:
    """wait() returns at successive deadlines period_s apart (clock and sleep injectable)."""

    def __init__(self, period_s: float, max_catch_up_s: float = 0.02,
                 clock_ns: Callable[[], int] = time.monotonic_ns,
                 sleep: Callable[[float], None] = time.sleep):
        self._period_ns = int(period_s * 1e9)
        self._max_behind_ns = int(max_catch_up_s * 1e9)
        self._clock_ns = clock_ns
        self._sleep = sleep
        self._next_ns = clock_ns()
        self.resyncs = 0   # stalls given up (behind by more than max_catch_up_s)

    def wait(self) -> None:
        self._next_ns += self._period_ns
        now_ns = self._clock_ns()
        if now_ns - self._next_ns > self._max_behind_ns:
            self._next_ns = now_ns
            self.resyncs += 1
            return
        delay_ns = self._next_ns - now_ns
        if delay_ns > 0:
            self._sleep(delay_ns * 1e-9)
