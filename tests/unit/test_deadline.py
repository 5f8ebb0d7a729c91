"""Deadline pacing on a fake clock: late ticks are caught up, stalls are given up."""
from roboroos_common.deadline import DeadlinePacer


class FakeClock:
    def __init__(self):
        self.now_ns = 0
        self.sleeps = []

    def clock(self) -> int:
        return self.now_ns

    def sleep(self, seconds: float) -> None:
        self.sleeps.append(seconds)
        self.now_ns += int(round(seconds * 1e9))


def make_pacer(max_catch_up_s=0.02):
    clock = FakeClock()
    return DeadlinePacer(0.001, max_catch_up_s, clock.clock, clock.sleep), clock


def test_ticks_land_on_absolute_deadlines():
    pacer, clock = make_pacer()
    for _ in range(10):
        clock.now_ns += 200_000   # each tick works for 0.2 ms
        pacer.wait()
    assert clock.now_ns == 10_000_000
    assert all(abs(s - 0.0008) < 1e-9 for s in clock.sleeps)


def test_a_short_delay_is_caught_up_back_to_back():
    pacer, clock = make_pacer()
    pacer.wait()
    clock.now_ns += 8_000_000     # an 8 ms delay, under the 20 ms catch-up limit
    sleeps_before = len(clock.sleeps)
    for _ in range(8):
        pacer.wait()              # the 8 missed deadlines pass without sleeping
    assert len(clock.sleeps) == sleeps_before
    pacer.wait()
    assert clock.now_ns == 10_000_000 and pacer.resyncs == 0


def test_a_stall_is_given_up_not_burst():
    pacer, clock = make_pacer()
    pacer.wait()
    clock.now_ns += 60_000_000    # a machine stall of 60 ms
    pacer.wait()                  # resyncs instead of 60 ticks back to back
    assert pacer.resyncs == 1
    pacer.wait()
    assert clock.sleeps[-1] == 0.001   # the next tick waits a full period again
