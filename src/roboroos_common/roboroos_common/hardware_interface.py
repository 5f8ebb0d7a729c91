"""The robot hardware interface: encoder counts in, PWM per wheel out (no ROS in this module).

What a robot's on-board computer sees (paper 2.5): cumulative encoder counts of its two wheels with
the time they were sampled, and a PWM duty per wheel that it sets. The simulator serves it; the
robot node's 1 kHz servo loop reads and writes it every millisecond, the opponents node writes
their robots' PWM.

On one host the two sides share a small memory-mapped file in /dev/shm per robot (one page), so a
read or write costs a few microseconds instead of a DDS message. Each direction has its own
sequence lock: the writer makes the counter odd, writes, makes it even; a reader retries while
the counter is odd or changed under it. The writer can be descheduled mid-write for tens of
milliseconds on a loaded machine, so a reader never waits for it: after a short spin it returns
the last consistent record it read (a stale sample, whose time stamp says how old it is), and
raises only if it has never read one. ReattachingBlock is the robot side that attaches once the
simulator has made the block and again after the simulator restarted (new files). The other
backend (robot nodes on another host) carries the same data over ROS topics: see
roboroos_common.hardware_topics.

Layout (little-endian), offsets in bytes:
    0  u64 encoder sequence         48 u64 pwm sequence
    8  i64 left counts              56 f64 left pwm  (-1..1)
   16  i64 right counts             64 f64 right pwm (-1..1)
   24  i64 sample time (ns, wall)   72 i64 pwm write time (ns, wall)
   32  u64 counter id               80 u32 layout version
"""
import enum
import glob
import mmap
import os
import struct
from pathlib import Path
from typing import NamedTuple

LAYOUT_VERSION = 2                  # 2: the encoder record carries its counter id
_SIZE_BYTES = 4096
_ENCODER = struct.Struct('<QqqqQ')
_PWM = struct.Struct('<Qddq')
_VERSION = struct.Struct('<I')
_ENCODER_OFFSET = 0
_PWM_OFFSET = 48
_VERSION_OFFSET = 80
_SPIN_RETRIES = 200


# The backends of this interface, the values of every node's hw_backend parameter: shared memory
# (one host, this module) or topics (hardware_topics.py, robots on another host).
BACKENDS = ('shm', 'topic')


class HardwareInterfaceError(RuntimeError):
    """The shared block is missing, of another layout, or was never readable."""


class EncoderSample(NamedTuple):
    """Cumulative counts of both wheels and the wall-clock time they were sampled (a tuple:
    made every millisecond per robot, so as cheap to build as Python allows), and the id of the
    counter they come from: a simulator that starts again counts from 0 under a new id, so the
    robot sees the restart in the sample itself (servo.WheelOdometry carries on across it)."""

    left_counts: int
    right_counts: int
    sample_time_ns: int
    counter_id: int = 0


class PwmCommand(NamedTuple):
    """PWM duty per wheel in -1..1 and the wall-clock time it was written (0: never; a tuple,
    like EncoderSample)."""

    left_pwm: float
    right_pwm: float
    write_time_ns: int


def block_name(run_id: str, team: str, robot_id: int) -> str:
    """Name of one robot's block, unique per run (run_id: e.g. the ROS domain id)."""
    return f'roboroos_hw_{run_id}_{team}_{robot_id}'


def run_blocks(run_id: str, directory: str = '/dev/shm') -> list[Path]:
    """Every block of the run in directory (block_name() of any team and robot id).

    The simulator removes its blocks when it stops cleanly; one killed with SIGKILL leaves them,
    and whoever ran it removes these.
    """
    return sorted(Path(directory).glob(block_name(glob.escape(run_id), '*', '*')))


def _clamp_pwm(value: float) -> float:
    """value in -1..1 (NaN: 0); comparisons rather than min/max calls (every write, 1 kHz)."""
    if value != value:  # NaN: a broken controller must not drive the motors
        return 0.0
    value = float(value)
    value = value if value < 1.0 else 1.0
    return value if value > -1.0 else -1.0


class SharedHardwareBlock:
    """One robot's block. The simulator creates it; the robot attaches to it.

    Both sides use the same class: the simulator calls write_encoders()/read_pwm(), the robot
    calls read_encoders()/write_pwm(). Creating over a file a killed simulator left re-uses it
    and clears it in place, never truncating it: a robot still mapping it would die of SIGBUS
    touching the pages of a file shorter than its map (robot_3 did, exit -7, in a run of
    tests/graph/test_faults.py on 2026-12-25, when the restarted simulator opened it O_TRUNC).
    """

    # no receive time: hardware_server.command_age_ns judges a command by its write time (a
    # class attribute, so that look-up finds it instead of raising AttributeError each time)
    last_receive_ns = None

    def __init__(self, name: str, create: bool, directory: str = '/dev/shm'):
        self.path = os.path.join(directory, name)
        self._owner = create
        flags = os.O_RDWR | (os.O_CREAT if create else 0)
        try:
            fd = os.open(self.path, flags, 0o600)
        except FileNotFoundError as error:
            raise HardwareInterfaceError(
                f'hardware block {self.path} does not exist: is the simulator running '
                f'with the same run id?') from error
        try:
            if create:
                if os.fstat(fd).st_size != _SIZE_BYTES:
                    os.ftruncate(fd, _SIZE_BYTES)
            elif os.fstat(fd).st_size < _SIZE_BYTES:
                raise HardwareInterfaceError(f'hardware block {self.path} is too small')
            self._map = mmap.mmap(fd, _SIZE_BYTES)
            self._inode = os.fstat(fd).st_ino
        finally:
            os.close(fd)
        self._last_good: dict[int, tuple] = {}
        if create:
            self._map[:] = bytes(_SIZE_BYTES)      # a fresh block: no counts, no command
            _VERSION.pack_into(self._map, _VERSION_OFFSET, LAYOUT_VERSION)
        else:
            (version,) = _VERSION.unpack_from(self._map, _VERSION_OFFSET)
            if version != LAYOUT_VERSION:
                raise HardwareInterfaceError(
                    f'hardware block {self.path} has layout {version}, expected {LAYOUT_VERSION}')

    def _write(self, layout: struct.Struct, offset: int, *values) -> None:
        (sequence,) = struct.unpack_from('<Q', self._map, offset)
        sequence += sequence % 2   # a writer killed mid-write left it odd: start from even
        struct.pack_into('<Q', self._map, offset, sequence + 1)
        layout.pack_into(self._map, offset, sequence + 1, *values)
        struct.pack_into('<Q', self._map, offset, sequence + 2)

    def _read(self, layout: struct.Struct, offset: int) -> tuple:
        for _ in range(_SPIN_RETRIES):
            before = struct.unpack_from('<Q', self._map, offset)[0]
            values = layout.unpack_from(self._map, offset)
            if before % 2 == 0 and values[0] == before:
                self._last_good[offset] = values[1:]
                return values[1:]
        if offset in self._last_good:   # writer descheduled mid-write: the previous record
            return self._last_good[offset]
        raise HardwareInterfaceError(f'hardware block {self.path}: no complete record yet')

    def write_encoders(self, sample: EncoderSample) -> None:
        self._write(_ENCODER, _ENCODER_OFFSET, sample.left_counts, sample.right_counts,
                    sample.sample_time_ns, sample.counter_id)

    def read_encoders(self) -> EncoderSample:
        return EncoderSample(*self._read(_ENCODER, _ENCODER_OFFSET))

    def write_pwm(self, left_pwm: float, right_pwm: float, write_time_ns: int) -> None:
        self._write(_PWM, _PWM_OFFSET, _clamp_pwm(left_pwm), _clamp_pwm(right_pwm),
                    write_time_ns)

    def read_pwm(self) -> PwmCommand:
        return PwmCommand(*self._read(_PWM, _PWM_OFFSET))

    def replaced(self) -> bool:
        """True when the file at path is gone or is another file (a restarted simulator's).

        The mapping keeps this block's file alive, so a new file cannot reuse its inode number.
        """
        try:
            return os.stat(self.path).st_ino != self._inode
        except FileNotFoundError:
            return True

    def close(self) -> None:
        """Unmap; the creating side also removes the file."""
        self._map.close()
        if self._owner:
            try:
                os.unlink(self.path)
            except FileNotFoundError:
                pass


class Attachment(enum.Enum):
    """What ReattachingBlock.refresh() changed."""

    ATTACHED = 'attached'
    DETACHED = 'detached'


class ReattachingBlock:
    """The robot side of one robot's block, attached when it exists and again after a restart.

    A simulator that restarts removes its blocks and creates new files of the same names; a robot
    still mapping the old file would read counts that never change and write PWM nobody reads.
    refresh(now_ns), called from the robot's loop on its monotonic clock, looks at most once per
    check_s: it detaches from a file that was removed or recreated (SharedHardwareBlock.replaced)
    and attaches when detached (the next call after a detach tries at once). While detached,
    read_encoders() raises HardwareInterfaceError and write_pwm() does nothing (no simulator
    reads it). So a robot may start before the simulator and outlive restarts of it.

    Args:
        name: the block's name (block_name()).
        check_s: time between looks at the file (s).
        directory: where the simulator creates its blocks.
    """

    def __init__(self, name: str, check_s: float = 1.0, directory: str = '/dev/shm'):
        if not check_s > 0.0:
            raise ValueError(f'check_s {check_s} s must be > 0')
        self.name = name
        self._directory = directory
        self._check_ns = int(check_s * 1e9)
        self._next_check_ns: int | None = None
        self._block: SharedHardwareBlock | None = None

    @property
    def attached(self) -> bool:
        return self._block is not None

    def refresh(self, now_ns: int) -> Attachment | None:
        """Detach from a replaced file or attach to the block, when a look is due.

        Args:
            now_ns: the caller's monotonic clock (ns).

        Returns:
            What changed, or None (nothing did, or no look was due).

        Raises:
            HardwareInterfaceError: the block could not be attached (no simulator with this run
                id yet, or another layout); the next look is check_s later.
        """
        if self._next_check_ns is not None and now_ns < self._next_check_ns:
            return None
        self._next_check_ns = now_ns + self._check_ns
        if self._block is not None:
            if not self._block.replaced():
                return None
            self._block.close()
            self._block = None
            self._next_check_ns = now_ns          # attach to the new file on the next call
            return Attachment.DETACHED
        self._block = SharedHardwareBlock(self.name, create=False, directory=self._directory)
        return Attachment.ATTACHED

    def read_encoders(self) -> EncoderSample:
        if self._block is None:
            raise HardwareInterfaceError(f'hardware block {self.name} is not attached')
        return self._block.read_encoders()

    def write_pwm(self, left_pwm: float, right_pwm: float, write_time_ns: int) -> None:
        if self._block is not None:
            self._block.write_pwm(left_pwm, right_pwm, write_time_ns)

    def close(self) -> None:
        """Detach (the simulator owns the file)."""
        if self._block is not None:
            self._block.close()
            self._block = None


class InProcessBlock:
    """One robot's hardware when the simulator and the robot share one process (the arena).

    The same four calls as SharedHardwareBlock, on plain attributes: one thread calls both sides
    in turn, so no lock and no copy. PWM is clamped to -1..1 (NaN: 0) as the shared block does.
    """

    last_receive_ns = None      # as SharedHardwareBlock's

    def __init__(self):
        self._encoders = EncoderSample(0, 0, 0)
        self._pwm = PwmCommand(0.0, 0.0, 0)

    def write_encoders(self, sample: EncoderSample) -> None:
        self._encoders = sample

    def read_encoders(self) -> EncoderSample:
        return self._encoders

    def write_pwm(self, left_pwm: float, right_pwm: float, write_time_ns: int) -> None:
        # PwmCommand(...) without the NamedTuple's Python-level __new__; a float in -1..1 is
        # its own clamp
        self._pwm = tuple.__new__(PwmCommand, (
            left_pwm if type(left_pwm) is float and -1.0 <= left_pwm <= 1.0
            else _clamp_pwm(left_pwm),
            right_pwm if type(right_pwm) is float and -1.0 <= right_pwm <= 1.0
            else _clamp_pwm(right_pwm), write_time_ns))

    def read_pwm(self) -> PwmCommand:
        return self._pwm
