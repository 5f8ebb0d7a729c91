"""MCAP recording round trip: what we write, the maintained mcap_ros2 reader decodes."""
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from rclpy.serialization import serialize_message
from sensor_msgs.msg import Image

from roboroos_bringup.recorder import McapRecorder, ros2msg_schema
from roboroos_msgs.msg import PlannerCommand, RfPacket, RobotObservation


def test_schema_lists_every_nested_type_once():
    schema = ros2msg_schema('roboroos_msgs/msg/RfPacket')
    headers = [line for line in schema.splitlines() if line.startswith('MSG: ')]
    assert sorted(headers) == sorted(set(headers))
    for nested in ('std_msgs/Header', 'builtin_interfaces/Time', 'builtin_interfaces/Duration',
                   'roboroos_msgs/RobotObservation', 'roboroos_msgs/PlannerCommand'):
        assert f'MSG: {nested}' in headers


def test_recorded_messages_read_back_with_mcap_ros2(tmp_path):
    path = tmp_path / 'match.mcap'
    recorder = McapRecorder(path)
    recorder.add_topic('/robot_1/rf/packet', 'roboroos_msgs/msg/RfPacket')
    recorder.add_topic('/camera/image_raw', 'sensor_msgs/msg/Image')
    for sequence in range(3):
        packet = RfPacket(sequence=sequence)
        packet.frame_age.nanosec = 120_000_000
        packet.robots = [RobotObservation(id=2, x=0.25 * sequence, y=-0.5, valid=True)]
        packet.commands = [PlannerCommand(robot_id=2, command=PlannerCommand.GOTO, x=3.0, y=4.0)]
        recorder.write('/robot_1/rf/packet', serialize_message(packet), 1000 + sequence,
                       900 + sequence)
    recorder.write('/camera/image_raw',
                   serialize_message(Image(height=1, width=2, encoding='rgb8', step=6,
                                           data=bytes(range(6)))), 2000, 2000)
    recorder.close()
    assert recorder.message_count == 4

    with open(path, 'rb') as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        decoded = [(channel.topic, msg) for _, channel, _, msg in reader.iter_decoded_messages()]
    packets = [msg for topic, msg in decoded if topic == '/robot_1/rf/packet']
    assert [p.sequence for p in packets] == [0, 1, 2]
    assert packets[2].robots[0].x == 0.5 and packets[2].robots[0].valid
    assert packets[1].commands[0].command == PlannerCommand.GOTO
    assert packets[0].frame_age.nanosec == 120_000_000
    image = next(msg for topic, msg in decoded if topic == '/camera/image_raw')
    assert bytes(image.data) == bytes(range(6))
