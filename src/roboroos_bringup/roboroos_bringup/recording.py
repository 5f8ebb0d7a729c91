"""Reading a match recording back: the MCAP file's messages, decoded with mcap_ros2.

Decoded messages are plain objects with the fields of their type but without its constants, so
code reading them compares fields with roboroos_common.vocabulary (values equal the constants).
The monitor records raw CDR as it arrives, and anyone can publish on the graph: a message that
does not decode as its topic's type is left out instead of ending the read, and with it the
match report.
"""
import gc
from collections import defaultdict
from contextlib import contextmanager
from pathlib import Path

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory


@contextmanager
def collector_paused():
    """The cyclic garbage collector off inside (as it was after). A decoded recording is
    hundreds of thousands of small objects that all stay alive, and each full pass of the
    collector, set off by allocating more, walks them all again: in a 2x60 s match's report
    1.3 s of the 3.0 s read, and 0.65 s of the 0.7 s spent making the contacts' samples."""
    collecting = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if collecting:
            gc.enable()


def read_recording(path: Path) -> dict[str, list[tuple[int, object]]]:
    """topic -> [(log time ns, decoded message)] in recording order (collector_paused)."""
    with collector_paused():
        return _read(path)


def message_counts(path: Path) -> dict[str, int]:
    """topic -> messages of the CDR channels, from the file's summary section (its index):
    nothing is decoded."""
    with open(path, 'rb') as stream:
        summary = make_reader(stream).get_summary()
    if summary is None or summary.statistics is None:
        raise ValueError(f'{path}: no summary section (the recording was not closed)')
    channels = summary.channels
    counts: dict[str, int] = {}
    for channel_id, count in summary.statistics.channel_message_counts.items():
        channel = channels[channel_id]
        if channel.message_encoding == 'cdr' and count:
            counts[channel.topic] = counts.get(channel.topic, 0) + count
    return counts


def verified(path: Path, messages: dict) -> dict:
    """messages ({topic: [(log time ns, message)]}, what the writer kept) once the file's index
    counts the same messages per topic (message_counts).

    Raises:
        ValueError: a topic's count differs (kept, recorded named).
    """
    counts = message_counts(path)
    kept = {topic: len(listed) for topic, listed in messages.items()}
    wrong = {topic: (kept.get(topic, 0), counts.get(topic, 0))
             for topic in set(kept) | set(counts) if kept.get(topic, 0) != counts.get(topic, 0)}
    if wrong:
        raise ValueError(f'{path}: messages kept vs recorded per topic differ: '
                         f'{dict(sorted(wrong.items()))}')
    return messages


def _read(path: Path) -> dict[str, list[tuple[int, object]]]:
    by_topic = defaultdict(list)
    factory = DecoderFactory()
    with open(path, 'rb') as stream:
        reader = make_reader(stream)
        for schema, channel, message in reader.iter_messages():
            if channel.message_encoding != 'cdr':
                continue                     # the Foxglove scene channels (live.py)
            decoder = factory.decoder_for(channel.message_encoding, schema)
            try:
                decoded = decoder(message.data)
            except Exception:  # noqa: BLE001 - struct.error, IndexError, UnicodeDecodeError...
                continue
            by_topic[channel.topic].append((message.log_time, decoded))
    return by_topic
