"""The rotating frame buffer: the newest frame wins, a late frame is never processed."""
import threading

import pytest

from roboroos_vision.frame_buffer import FrameBuffer


def test_worker_gets_the_newest_frame_and_older_ones_are_counted_dropped():
    buffer = FrameBuffer(slots=2)
    for k in range(5):
        assert buffer.put(f'image {k}', stamp_s=1.0 + 0.04 * k, received_s=float(k))
    frame = buffer.take(timeout_s=0.0)
    assert frame.payload == 'image 4' and frame.stamp_s == pytest.approx(1.16)
    counts = buffer.counts()
    assert (counts.stored, counts.taken, counts.dropped, counts.late) == (5, 1, 4, 0)
    assert buffer.take(timeout_s=0.0) is None


def test_a_late_frame_is_refused_after_a_newer_one():
    buffer = FrameBuffer(slots=2)
    assert buffer.put('new', stamp_s=2.0, received_s=0.0)
    assert buffer.take(timeout_s=0.0).payload == 'new'
    assert not buffer.put('late', stamp_s=1.96, received_s=0.1)
    assert not buffer.put('repeat', stamp_s=2.0, received_s=0.2)
    assert buffer.take(timeout_s=0.0) is None
    assert buffer.counts().late == 2


def test_a_waiting_worker_is_woken_by_a_frame_and_by_close():
    buffer = FrameBuffer(slots=2)
    taken = []
    worker = threading.Thread(target=lambda: taken.append(buffer.take(timeout_s=5.0)))
    worker.start()
    buffer.put('image', stamp_s=1.0, received_s=0.0)
    worker.join(timeout=5.0)
    assert not worker.is_alive() and taken[0].payload == 'image'
    worker = threading.Thread(target=lambda: taken.append(buffer.take(timeout_s=5.0)))
    worker.start()
    buffer.close()
    worker.join(timeout=5.0)
    assert not worker.is_alive() and taken[1] is None


def test_buffer_needs_a_slot():
    with pytest.raises(ValueError):
        FrameBuffer(slots=0)
