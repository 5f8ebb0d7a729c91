"""The only conversions between ROS time types and plain numbers (ns as int, s as float).

Cores take and return integer nanoseconds or float seconds; shells convert at the message
boundary with these (builtin_interfaces/Time and Duration, or anything with sec and nanosec).
They build messages but import no rclpy, so cores and unit tests may use them.
"""
from builtin_interfaces.msg import Duration, Time

NS_PER_S = 1_000_000_000


def to_ns(stamp) -> int:
    """Nanoseconds of a builtin_interfaces Time or Duration (sec, nanosec)."""
    return int(stamp.sec) * NS_PER_S + int(stamp.nanosec)


def to_s(stamp) -> float:
    """Seconds of a builtin_interfaces Time or Duration."""
    return stamp.sec + stamp.nanosec * 1e-9


def time_msg(time_ns: int) -> Time:
    """A Time for time_ns; a negative time (before the epoch) becomes 0, which Time can hold."""
    sec, nanosec = divmod(max(0, int(time_ns)), NS_PER_S)
    return Time(sec=sec, nanosec=nanosec)


def time_msg_s(time_s: float) -> Time:
    """A Time for time_s seconds."""
    return time_msg(round(time_s * NS_PER_S))


def duration_msg(duration_s: float) -> Duration:
    """A Duration for duration_s seconds, rounded to whole ns; negative becomes 0 (time left)."""
    sec, nanosec = divmod(max(0, round(duration_s * NS_PER_S)), NS_PER_S)
    return Duration(sec=sec, nanosec=nanosec)
