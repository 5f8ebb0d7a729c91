"""An opponent's hardware block whose PWM write is one memory copy, never a half-written record.

roboroos_common.hardware_interface writes a seqlock record in three steps (sequence odd, values,
sequence even). If the writing process is descheduled between them (a loaded 2-core machine
does that several times a second), the record stays odd for milliseconds and the simulator's
reader gives up after its spin retries (HardwareInterfaceError: "writer never finished"); we saw
sim_node's physics thread die of it within 2-25 s of opponents_node starting.

This subclass writes the same record (next even sequence, left, right, write time) with a single
slice assignment, so a reader never sees an odd sequence. The price: a reader racing the copy
could take some fields old and some new; every field is an aligned 8-byte value, so what it reads
is still a valid command of this or the previous period. Drop this module once the shared reader
tolerates a descheduled writer.
"""
import struct

from roboroos_common import hardware_interface
from roboroos_common.hardware_interface import SharedHardwareBlock

_PWM = hardware_interface._PWM            # '<Qddq': sequence, left, right, write time (ns)
_PWM_OFFSET = hardware_interface._PWM_OFFSET
_SEQUENCE = struct.Struct('<Q')


class SingleCopyPwmBlock(SharedHardwareBlock):
    """A robot-side block (create=False) whose write_pwm() is a single copy."""

    def write_pwm(self, left_pwm: float, right_pwm: float, write_time_ns: int) -> None:
        (sequence,) = _SEQUENCE.unpack_from(self._map, _PWM_OFFSET)
        sequence += 2 if sequence % 2 == 0 else 1
        record = _PWM.pack(sequence, hardware_interface._clamp_pwm(left_pwm),
                           hardware_interface._clamp_pwm(right_pwm), int(write_time_ns))
        self._map[_PWM_OFFSET:_PWM_OFFSET + _PWM.size] = record
