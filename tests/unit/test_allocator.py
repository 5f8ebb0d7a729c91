"""allocator.keep_freed_blocks: a megabyte-sized array comes from the heap, not a fresh mmap."""
import ctypes
import ctypes.util

import numpy as np
import pytest

from roboroos_common import allocator


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in (
        'arena', 'ordblks', 'smblks', 'hblks', 'hblkhd', 'usmblks', 'fsmblks', 'uordblks',
        'fordblks', 'keepcost')]


def mmapped_blocks() -> int:
    """glibc's count of blocks served by their own mmap."""
    libc = ctypes.CDLL(ctypes.util.find_library('c') or 'libc.so.6')
    if not hasattr(libc, 'mallinfo2'):
        pytest.skip('no glibc mallinfo2 here')
    libc.mallinfo2.restype = _Mallinfo2
    return libc.mallinfo2().hblks


def test_a_float32_image_is_served_from_the_heap_once_blocks_are_kept():
    before = mmapped_blocks()
    assert allocator.keep_freed_blocks()
    image = np.empty((217, 376, 3), np.float32)         # 979 KB: mmapped by default
    try:
        assert mmapped_blocks() <= before
    finally:
        del image
    assert allocator.keep_freed_blocks()                # again: idempotent
