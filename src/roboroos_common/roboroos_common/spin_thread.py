"""One executor spun in a daemon thread, and closed in the only safe order.

The match monitor, the fault probe and the graph tests' probe each listen on a match's domain
from a process whose main thread has other work. Closing one used to race its thread: shutting
the executor down or destroying the node while the thread was inside `spin_once` made it raise
InvalidHandle or 'Attempt to spin an already-spinning Executor' (a run of
tests/graph/test_faults.py failed on the first, the end of a match reported the monitor dead on
the second). `close()` therefore stops and joins the thread first, then the executor, the node
and the context.
"""
import threading
from collections.abc import Callable

import rclpy


class SpinThread:
    """Spins `executor` (which holds `node`) until close() or the context shuts down.

    on_error decides what an exception raised while spinning means: return True to spin on
    (a probe whose subscription was destroyed under the wait), False to stop the thread (it is
    then reported by `ended`), or raise. Without on_error the exception ends the thread and
    pytest or the threading excepthook reports it. Exceptions raised once closing has begun
    are the close itself and are not reported.
    """

    def __init__(self, context, executor, node, *, timeout_s: float,
                 on_error: Callable[[Exception], bool] | None = None, name: str = 'spin'):
        self.context = context
        self.executor = executor
        self.node = node
        self._timeout_s = timeout_s
        self._on_error = on_error
        self._closing = threading.Event()
        self._thread = threading.Thread(target=self._spin, name=name, daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        while self.context.ok() and not self._closing.is_set():
            try:
                self.executor.spin_once(timeout_sec=self._timeout_s)
            except Exception as error:
                if self._closing.is_set() or not self.context.ok():
                    return
                if self._on_error is None:
                    raise
                if not self._on_error(error):
                    return

    @property
    def ended(self) -> bool:
        """The thread stopped by itself: not closed, context still up."""
        return (not self._thread.is_alive() and self.context.ok()
                and not self._closing.is_set())

    def close(self, join_timeout_s: float = 2.0) -> None:
        """Stop and join the thread, then shut down the executor, the node and the context."""
        self._closing.set()
        self._thread.join(timeout=join_timeout_s)
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
