"""Fast DDS shared-memory leftovers (roboroos_common.dds_shm): only files no process uses and
that are old enough are stale, and only those are removed."""
import os
import time

from roboroos_common import dds_shm


def make(directory, name: str, age_s: float):
    path = directory / name
    path.write_bytes(b'\0' * 64)
    old = time.time() - age_s
    os.utime(path, (old, old))
    return path


def test_only_unused_old_fast_dds_files_are_stale_and_removed(tmp_path):
    left = make(tmp_path, 'fastrtps_port7411', 60)
    lock = make(tmp_path, 'fastrtps_port7411_el', 60)
    open_one = make(tmp_path, 'fastrtps_65599ba554f0a812', 60)
    young = make(tmp_path, 'fastrtps_port7413', 1)
    mutex = make(tmp_path, 'sem.fastrtps_port7411_mutex', 60)
    other = make(tmp_path, 'roboroos_hw_m7_ours_1', 60)
    with open(open_one, 'rb'):                 # this process uses it: not stale
        assert dds_shm.stale_files(str(tmp_path), min_age_s=10) == [left, lock, mutex]
        assert dds_shm.remove_stale_files(str(tmp_path), min_age_s=10) == [left, lock, mutex]
    assert not left.exists() and not lock.exists() and not mutex.exists()
    assert open_one.exists() and young.exists() and other.exists()


def test_a_mapped_file_counts_as_used(tmp_path):
    import mmap
    path = make(tmp_path, 'fastrtps_mapped', 60)
    with open(path, 'r+b') as stream:
        mapping = mmap.mmap(stream.fileno(), 64)
    try:
        assert dds_shm.stale_files(str(tmp_path)) == []
    finally:
        mapping.close()
    assert dds_shm.stale_files(str(tmp_path)) == [path]


def test_files_used_by_one_process_are_its_own_open_and_mapped_files(tmp_path):
    import mmap
    opened = make(tmp_path, 'fastrtps_opened', 60)
    mapped = make(tmp_path, 'fastrtps_mapped', 60)
    make(tmp_path, 'fastrtps_unused', 60)
    with open(mapped, 'r+b') as stream:
        mapping = mmap.mmap(stream.fileno(), 64)
    try:
        with open(opened, 'rb'):
            assert dds_shm.files_used_by(os.getpid(), str(tmp_path)) == {str(opened), str(mapped)}
    finally:
        mapping.close()
    assert dds_shm.files_used_by(os.getpid(), str(tmp_path)) == set()
    assert dds_shm.files_used_by(2 ** 22 + 1, str(tmp_path)) == set()   # no such process


def test_released_by_waits_for_the_process_to_unmap_its_fast_dds_files(tmp_path):
    import mmap
    import threading
    path = make(tmp_path, 'fastrtps_segment', 60)
    with open(path, 'r+b') as stream:
        mapping = mmap.mmap(stream.fileno(), 64)
    assert not dds_shm.released_by(os.getpid(), timeout_s=0.1, directory=str(tmp_path))
    unmapping = threading.Timer(0.3, mapping.close)
    unmapping.start()
    started_s = time.monotonic()
    assert dds_shm.released_by(os.getpid(), timeout_s=5.0, directory=str(tmp_path))
    assert time.monotonic() - started_s >= 0.25
    unmapping.join()
