"""SpinThread on a real rclpy context: close() while a timer fires every millisecond reports no
error, and the error policy (spin on, stop, raise) does what it says."""
import threading
import time

import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from roboroos_common.spin_thread import SpinThread


@pytest.fixture
def thread_errors(monkeypatch):
    """Exceptions that ended a thread (threading.excepthook), collected instead of printed."""
    errors: list[BaseException] = []
    monkeypatch.setattr(threading, 'excepthook', lambda args: errors.append(args.exc_value))
    return errors


def spun(allocate_domain_id, callback, on_error=None, period_s=0.001) -> SpinThread:
    context = Context()
    rclpy.init(context=context, domain_id=allocate_domain_id())
    node = rclpy.create_node('spin_thread_test', context=context)
    node.create_timer(period_s, callback)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    return SpinThread(context, executor, node, timeout_s=0.05, on_error=on_error)


def wait_for(condition, timeout_s=5.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(0.01)
    return False


def test_close_while_a_timer_fires_reports_nothing(allocate_domain_id, thread_errors):
    ticks = []
    for _ in range(5):
        spinner = spun(allocate_domain_id, lambda: ticks.append(1))
        assert wait_for(lambda: len(ticks) > 20)
        spinner.close()
        assert not spinner.ended and not spinner.context.ok()
    assert thread_errors == []


def test_an_error_it_may_spin_on_keeps_the_callbacks_coming(allocate_domain_id, thread_errors):
    ticks, seen = [], []

    def tick():
        ticks.append(1)
        if len(ticks) == 3:
            raise ValueError('third tick')

    spinner = spun(allocate_domain_id, tick,
                   on_error=lambda error: seen.append(error) or True)
    try:
        assert wait_for(lambda: len(ticks) > 30)
        assert [str(error) for error in seen] == ['third tick']
        assert not spinner.ended
    finally:
        spinner.close()
    assert thread_errors == []


def broken_tick():
    raise RuntimeError('broken callback')


@pytest.mark.parametrize('on_error, reported', [(lambda error: False, []),
                                                (None, ['broken callback'])],
                         ids=['a policy that stops', 'no policy'])
def test_an_error_that_is_not_spun_on_ends_the_thread(allocate_domain_id, thread_errors,
                                                      on_error, reported):
    """Stopped by the policy, ended quietly; without one, the excepthook hears of it."""
    spinner = spun(allocate_domain_id, broken_tick, on_error=on_error)
    try:
        assert wait_for(lambda: spinner.ended)
    finally:
        spinner.close()
    assert [str(error) for error in thread_errors] == reported
