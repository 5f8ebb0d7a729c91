"""MCAP recording of ROS 2 topics, readable by Foxglove and the rosbag2 MCAP tooling, and beside
them the match's Foxglove scene channels (protobuf and JSON, live.py).

Messages are stored exactly as DDS carried them (CDR, from raw subscriptions), with the `ros2msg`
schema that rosbag2 writes: the type's .msg text followed by every nested type's definition, each
after a line of 80 '=' and `MSG: pkg/Type`. The .msg files come from share/<pkg>/msg/ of the
ament prefixes. Written with the maintained `mcap` library.
"""
import re
import threading
from pathlib import Path

from mcap.writer import CompressionType, Writer

from roboroos_common.launching import ament_prefixes

_PRIMITIVES = {'bool', 'byte', 'char', 'float32', 'float64', 'int8', 'uint8', 'int16', 'uint16',
               'int32', 'uint32', 'int64', 'uint64', 'string', 'wstring'}
_SEPARATOR = '=' * 80


def _msg_file(package: str, name: str) -> Path:
    for prefix in ament_prefixes():
        path = prefix / 'share' / package / 'msg' / f'{name}.msg'
        if path.is_file():
            return path
    raise FileNotFoundError(f'no share/{package}/msg/{name}.msg on AMENT_PREFIX_PATH')


def _field_types(text: str, package: str) -> list[tuple[str, str]]:
    """(package, Type) of every non-primitive field in a .msg text."""
    found = []
    for raw_line in text.splitlines():
        line = raw_line.split('#', 1)[0].strip()
        if not line or '=' in line.split()[1 if len(line.split()) > 1 else 0]:
            continue
        type_token = re.sub(r'\[.*?\]', '', line.split()[0])
        type_token = re.sub(r'<=\d+$', '', type_token)
        if type_token in _PRIMITIVES or type_token.startswith(('string<', 'wstring<')):
            continue
        if '/' in type_token:
            parts = type_token.split('/')
            found.append((parts[0], parts[-1]))
        else:
            found.append((package, type_token))
    return found


def message_type_name(msg_class: type) -> str:
    """'pkg/msg/Type' of a generated message class."""
    package, interface_kind = msg_class.__module__.split('.')[:2]
    return f'{package}/{interface_kind}/{msg_class.__name__}'


def ros2msg_schema(type_name: str) -> str:
    """The rosbag2-style concatenated definition of 'pkg/msg/Type'."""
    package, _, name = type_name.split('/')
    main_text = _msg_file(package, name).read_text()
    parts = [main_text.rstrip('\n')]
    seen = {(package, name)}
    pending = _field_types(main_text, package)
    while pending:
        dep = pending.pop(0)
        if dep in seen:
            continue
        seen.add(dep)
        text = _msg_file(*dep).read_text()
        parts.append(f'{_SEPARATOR}\nMSG: {dep[0]}/{dep[1]}\n{text.rstrip(chr(10))}')
        pending.extend(_field_types(text, dep[0]))
    return '\n'.join(parts) + '\n'


class McapRecorder:
    """Thread-safe writer: register topics, then add raw CDR messages as they arrive."""

    def __init__(self, path: Path):
        self.path = path
        self._stream = open(path, 'wb')
        self._writer = Writer(self._stream, compression=CompressionType.ZSTD)
        self._writer.start(profile='ros2', library='roboroos')
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._sequence = 0
        self._lock = threading.Lock()
        self.message_count = 0

    def add_topic(self, topic: str, type_name: str) -> None:
        with self._lock:
            if type_name not in self._schemas:
                self._schemas[type_name] = self._writer.register_schema(
                    name=type_name, encoding='ros2msg',
                    data=ros2msg_schema(type_name).encode())
            self._channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding='cdr', schema_id=self._schemas[type_name])

    def add_channel(self, topic: str, schema_name: str, schema_encoding: str, schema_data: bytes,
                    message_encoding: str) -> None:
        """A channel of another encoding beside the ROS topics (the Foxglove scene: protobuf
        and JSON, live.ScenePublisher); write() takes its encoded messages."""
        with self._lock:
            schema_id = self._writer.register_schema(name=schema_name, encoding=schema_encoding,
                                                     data=schema_data)
            self._channels[topic] = self._writer.register_channel(
                topic=topic, message_encoding=message_encoding, schema_id=schema_id)

    def write(self, topic: str, data: bytes, log_time_ns: int, publish_time_ns: int) -> None:
        with self._lock:
            if self._stream.closed:
                return
            self._sequence += 1
            self._writer.add_message(channel_id=self._channels[topic], log_time=log_time_ns,
                                     data=data, publish_time=publish_time_ns,
                                     sequence=self._sequence)
            self.message_count += 1

    def close(self) -> None:
        with self._lock:
            if not self._stream.closed:
                self._writer.finish()
                self._stream.close()
