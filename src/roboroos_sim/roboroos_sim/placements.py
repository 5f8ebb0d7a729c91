"""Objects moved by hand, and the queue that hands them to the world's owner (no ROS).

A Placement is what the referee asks for (kickoff formations, drop balls, paper 2.3: robots are
"moved by hand") and what /sim/place_objects carries: robot poses in the field frame (m, rad) and
optionally the ball, placed rolling at ball_velocity_mps (m/s; zero for the referee's).

Only the thread that owns a World may touch it (pymunk is not thread-safe), so a request made on
another thread (a service callback) is submitted to a PlacementQueue and waits; the owner calls
apply_pending(world) between physics steps, which carries out every queued placement in order and
answers each. A single-threaded driver submits and applies in the same thread.
"""
import queue
import threading
from dataclasses import dataclass

from roboroos_common.vocabulary import RobotPose


@dataclass(frozen=True)
class Placement:
    """Robots to put down at rest and (unless ball_xy_m is None) the ball."""

    robots: tuple[RobotPose, ...] = ()
    ball_xy_m: tuple[float, float] | None = None
    ball_velocity_mps: tuple[float, float] = (0.0, 0.0)


class PendingPlacement:
    """One submitted placement; done() once the world's owner has applied or refused it."""

    def __init__(self, placement: Placement):
        self.placement = placement
        self.error: str | None = None
        self._done = threading.Event()

    def done(self) -> bool:
        return self._done.is_set()

    def wait(self, timeout_s: float) -> bool:
        """Block until applied or refused; False when timeout_s (s) passed first."""
        return self._done.wait(timeout_s)

    def succeeded(self) -> bool:
        """Applied without error (False while still pending)."""
        return self.done() and self.error is None

    def message(self) -> str:
        """What happened, for the requester: the world's error, or what was placed."""
        if not self.done():
            return 'not applied yet'
        if self.error is not None:
            return self.error
        return (f'placed {len(self.placement.robots)} robots'
                + (' and the ball' if self.placement.ball_xy_m else ''))

    def _finish(self, error: str | None) -> None:
        self.error = error
        self._done.set()


class PlacementQueue:
    """Placements submitted from any thread, applied by the world's owner between steps."""

    def __init__(self):
        self._queue: queue.SimpleQueue = queue.SimpleQueue()

    def submit(self, placement: Placement) -> PendingPlacement:
        """Queue a placement for the next apply_pending(); thread-safe."""
        pending = PendingPlacement(placement)
        self._queue.put(pending)
        return pending

    def apply_pending(self, world) -> int:
        """Carry out every queued placement on world, oldest first; returns how many.

        A placement the world refuses (its WorldError, e.g. an unknown robot) is answered with
        that error and the rest still run. world is a roboroos_sim.world.World (anything with
        place(robots, ball_xy_m, ball_velocity_mps) raising ValueError on a bad request).
        """
        count = 0
        while True:
            try:
                pending = self._queue.get_nowait()
            except queue.Empty:
                return count
            placement = pending.placement
            try:
                world.place(placement.robots, placement.ball_xy_m, placement.ball_velocity_mps)
            except ValueError as error:
                pending._finish(str(error))
            else:
                pending._finish(None)
            count += 1
