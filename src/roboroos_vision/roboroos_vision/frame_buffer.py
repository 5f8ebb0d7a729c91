"""The rotating frame buffer between the camera callback and the vision worker (paper 2.2).

"Frames are placed into a rotating buffer so that the next frame can be grabbed while the current
frame is being processed." The callback only stores (put); the worker takes the newest stored
frame (take). Frames the worker never reached are dropped and counted; a frame whose capture
stamp is not newer than one already accepted is late: it is refused and counted, so a late frame
is never processed after a newer one. Thread-safe; no ROS.
"""
import threading
from collections import deque
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class BufferedFrame:
    payload: Any            # the image (any type)
    stamp_s: float          # capture time (s)
    received_s: float       # monotonic time the callback stored it (s)


@dataclass(frozen=True)
class BufferCounts:
    stored: int
    taken: int
    dropped: int            # overwritten or skipped before the worker reached them
    late: int               # refused: not newer than a frame already accepted


class FrameBuffer:
    """A ring of `slots` frames; the newest wins."""

    def __init__(self, slots: int = 2):
        if slots < 1:
            raise ValueError(f'slots {slots} must be >= 1')
        self._ring: deque[BufferedFrame] = deque(maxlen=slots)
        self._ready = threading.Condition()
        self._newest_stamp_s: float | None = None
        self._stored = self._taken = self._dropped = self._late = 0
        self._closed = False

    def put(self, payload: Any, stamp_s: float, received_s: float) -> bool:
        """Store a frame; False (and counted late) when its stamp is not newer than the newest."""
        with self._ready:
            if self._newest_stamp_s is not None and stamp_s <= self._newest_stamp_s:
                self._late += 1
                return False
            self._newest_stamp_s = stamp_s
            if len(self._ring) == self._ring.maxlen:
                self._dropped += 1       # the oldest slot is overwritten
            self._ring.append(BufferedFrame(payload, stamp_s, received_s))
            self._stored += 1
            self._ready.notify()
            return True

    def take(self, timeout_s: float) -> BufferedFrame | None:
        """The newest stored frame (older ones are dropped), or None after timeout_s / close."""
        with self._ready:
            if not self._ring and not self._closed:
                self._ready.wait(timeout_s)
            if not self._ring:
                return None
            newest = self._ring.pop()
            self._dropped += len(self._ring)
            self._ring.clear()
            self._taken += 1
            return newest

    def close(self) -> None:
        """Wake a waiting worker so it can stop."""
        with self._ready:
            self._closed = True
            self._ready.notify_all()

    def counts(self) -> BufferCounts:
        with self._ready:
            return BufferCounts(self._stored, self._taken, self._dropped, self._late)
