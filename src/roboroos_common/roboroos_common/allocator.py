"""Keep freed large blocks in the heap (glibc malloc), for processes that churn through images.

glibc serves a block of 128 KiB or more with its own mmap and returns it to the kernel on free,
so a process that allocates and frees the same megabyte-sized arrays every frame (a 376x217x3
image is 245 KB as uint8 and 979 KB as float32; rendering, tracking and the video make several a
frame) page-faults and zeroes every one of them again. Raising the mmap and trim thresholds keeps
those blocks for reuse: measured on the camera node fed 50 Hz ground truth, 9.6 -> 7.2 % of a
core with the same output, and a whole match 93 -> 89 % (docs/results.md, CPU budget). The cost
is memory the process keeps: at most about TRIM_THRESHOLD_BYTES beyond what it uses.
"""
import ctypes

MMAP_THRESHOLD_BYTES = 64 << 20      # blocks below this come from the heap
TRIM_THRESHOLD_BYTES = 128 << 20     # free heap kept before it is given back to the kernel
_M_TRIM_THRESHOLD = -1               # glibc malloc.h
_M_MMAP_THRESHOLD = -3


def keep_freed_blocks() -> bool:
    """Raise glibc's mmap and trim thresholds for this process; False where there is no glibc
    mallopt (another C library), which changes nothing but the CPU."""
    try:
        mallopt = ctypes.CDLL(None).mallopt   # the C library this process runs on
    except (OSError, AttributeError):
        return False
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    return bool(mallopt(_M_MMAP_THRESHOLD, MMAP_THRESHOLD_BYTES)
                and mallopt(_M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
