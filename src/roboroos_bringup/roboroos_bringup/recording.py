"""Reading a match recording back: the MCAP file's messages, decoded with mcap_ros2.

Decoded messages are plain objects with the fields of their type but without its constants, so
code reading them compares fields with roboroos_common.vocabulary (values equal the constants).
"""
from collections import defaultdict
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


def read_recording(path: Path) -> dict[str, list[tuple[int, object]]]:
    """topic -> [(log time ns, decoded message)] in recording order."""
    by_topic = defaultdict(list)
    with open(path, 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        for _, channel, message, decoded in reader.iter_decoded_messages():
            by_topic[channel.topic].append((message.log_time, decoded))
    return by_topic

