"""A minimal Foxglove WebSocket client for tests (subprotocol foxglove.sdk.v1, the one foxglove-sdk
serves): subscribe to topics by name and decode what arrives with the schema the server
advertised (protobuf through mcap_protobuf's decoder, or JSON)."""
import asyncio
import base64
import json
import struct

import websockets
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory

SUBPROTOCOL = 'foxglove.sdk.v1'
MESSAGE_DATA = 0x01      # binary opcode: subscription id (u32), log time (u64), payload


async def collect(url: str, topics: list[str], accept, timeout_s: float) -> dict:
    """{topic: the first decoded message accept(topic, message) took} for each topic, or fewer
    at timeout_s (s). Connects, subscribes to each advertised topic, decodes message data."""
    found, decoders, by_subscription = {}, {}, {}
    async with websockets.connect(url, subprotocols=[SUBPROTOCOL], max_size=None,
                                  open_timeout=timeout_s) as socket:
        assert socket.subprotocol == SUBPROTOCOL

        async def read():
            while len(found) < len(topics):
                frame = await socket.recv()
                if isinstance(frame, str):
                    message = json.loads(frame)
                    if message['op'] != 'advertise':
                        continue
                    subscriptions = []
                    for channel in message['channels']:
                        if channel['topic'] in topics and channel['topic'] not in decoders:
                            decoders[channel['topic']] = _decoder(channel)
                            by_subscription[len(by_subscription) + 1] = channel['topic']
                            subscriptions.append({'id': len(by_subscription),
                                                  'channelId': channel['id']})
                    if subscriptions:
                        await socket.send(json.dumps({'op': 'subscribe',
                                                      'subscriptions': subscriptions}))
                elif frame[0] == MESSAGE_DATA:
                    subscription, _ = struct.unpack_from('<IQ', frame, 1)
                    topic = by_subscription[subscription]
                    decoded = decoders[topic](frame[13:])
                    if topic not in found and accept(topic, decoded):
                        found[topic] = decoded

        try:
            await asyncio.wait_for(read(), timeout_s)
        except TimeoutError:
            pass
    return found


def _decoder(channel: dict):
    if channel['encoding'] == 'json':
        return lambda data: json.loads(data)
    schema = Schema(id=1, name=channel['schemaName'], encoding=channel['schemaEncoding'],
                    data=base64.b64decode(channel['schema']))
    return DecoderFactory().decoder_for('protobuf', schema)


def collect_sync(url: str, topics: list[str], accept=lambda topic, message: True,
                 timeout_s: float = 10.0) -> dict:
    return asyncio.run(collect(url, topics, accept, timeout_s))


def full_scene(update) -> bool:
    """A SceneUpdate with all ten robots and the ball in it."""
    robots = [e for e in update.entities if e.id.startswith('robot ')]
    balls = [e for e in update.entities if e.id == 'ball' and e.spheres]
    return len(robots) == 10 and len(balls) == 1
