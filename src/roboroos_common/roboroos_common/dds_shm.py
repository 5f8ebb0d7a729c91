"""Fast DDS shared-memory files that no process uses any more, and their removal (no ROS).

Fast DDS's shared-memory transport keeps its segments and port queues as files in /dev/shm
(`fastrtps_<id>`, `fastrtps_port<port>`, each with an `_el` lock file) and a POSIX named semaphore
per port (`sem.fastrtps_port<port>_mutex`, mapped by every participant that uses it). A participant
that stops cleanly removes its own; one killed with SIGKILL (a fault, a restart, a test) leaves
them, and they pile up: 66 after three fault runs (issue 19), 400 after a day of tests. A file is
stale when no process has it open or mapped (every /proc/<pid>/fd and /proc/<pid>/maps is read) and
it was last changed more than min_age_s ago, so a participant still setting itself up is left
alone.
"""
import os
import time
from pathlib import Path

PREFIXES = ('fastrtps_', 'sem.fastrtps_')


def files_used_by(pid: int | str, directory: str = '/dev/shm') -> set[str]:
    """Paths under directory that process pid has open or mapped; empty once it has ended or when
    it is not ours to read."""
    root = os.path.realpath(directory) + '/'
    used: set[str] = set()
    try:
        for fd in os.listdir(f'/proc/{pid}/fd'):
            try:
                target = os.readlink(f'/proc/{pid}/fd/{fd}')
            except OSError:
                continue
            if target.startswith(root):
                used.add(target)
        with open(f'/proc/{pid}/maps') as maps:
            for line in maps:
                start = line.find(root)
                if start >= 0:
                    used.add(line[start:].rstrip('\n').removesuffix(' (deleted)'))
    except OSError:            # the process ended while we looked, or is not ours to read
        return used
    return used


def released_by(pid: int | str, timeout_s: float, directory: str = '/dev/shm',
                poll_s: float = 0.05) -> bool:
    """Wait until process pid maps no Fast DDS file; False if it still does after timeout_s.

    rclpy's shutdown returns before Fast DDS lets go of the segments of the peers it heard: one
    stayed mapped 0.75 s after rclpy.try_shutdown here (a killed peer's). Until then that
    file counts as used, so a clean-up that ran at once left it behind (issue 19's fault test)."""
    deadline_s = time.monotonic() + timeout_s
    while any(Path(path).name.startswith(PREFIXES) for path in files_used_by(pid, directory)):
        if time.monotonic() > deadline_s:
            return False
        time.sleep(poll_s)
    return True


def files_in_use(directory: str = '/dev/shm') -> set[str]:
    """Paths under directory that some process has open or mapped (as far as /proc shows)."""
    used: set[str] = set()
    for pid in os.listdir('/proc'):
        if pid.isdigit():
            used |= files_used_by(pid, directory)
    return used


def stale_files(directory: str = '/dev/shm', min_age_s: float = 10.0,
                now_s: float | None = None) -> list[Path]:
    """The Fast DDS files in directory that no process uses and that are older than min_age_s."""
    now_s = time.time() if now_s is None else now_s
    used = files_in_use(directory)
    stale = []
    for path in sorted(p for prefix in PREFIXES for p in Path(directory).glob(prefix + '*')):
        try:
            age_s = now_s - path.stat().st_mtime
        except FileNotFoundError:
            continue
        if age_s > min_age_s and os.path.realpath(path) not in used:
            stale.append(path)
    return stale


def remove_stale_files(directory: str = '/dev/shm', min_age_s: float = 10.0) -> list[Path]:
    """Remove stale_files(); returns what was removed."""
    removed = []
    for path in stale_files(directory, min_age_s):
        try:
            path.unlink()
        except FileNotFoundError:
            continue
        removed.append(path)
    return removed
