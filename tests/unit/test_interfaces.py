"""The interfaces import in Python and carry the constants the paper's commands need."""
import importlib

import pytest

MESSAGES = ['RobotObservation', 'BallObservation', 'TrackEvent', 'VisionFrame', 'PlannerCommand',
            'CommandList', 'RfPacket', 'RefereeState', 'RobotStatus', 'WheelCommand',
            'EncoderState']


@pytest.mark.parametrize('name', MESSAGES)
def test_message_imports_and_round_trips(name):
    from rclpy.serialization import deserialize_message, serialize_message
    msg_class = getattr(importlib.import_module('roboroos_msgs.msg'), name)
    message = msg_class()
    assert deserialize_message(serialize_message(message), msg_class) == message


def test_planner_commands_are_the_papers_four():
    from roboroos_msgs.msg import PlannerCommand
    assert {PlannerCommand.HALT, PlannerCommand.KICK, PlannerCommand.GOTO,
            PlannerCommand.KICKOFF} == {0, 1, 2, 3}


def test_vision_frame_is_stamped_and_lists_observations():
    from roboroos_msgs.msg import VisionFrame
    fields = VisionFrame.get_fields_and_field_types()
    assert fields['header'] == 'std_msgs/Header'
    assert fields['robots'] == 'sequence<roboroos_msgs/RobotObservation>'
    assert fields['processing_time'] == 'builtin_interfaces/Duration'


def test_place_objects_service():
    from roboroos_msgs.srv import PlaceObjects
    request = PlaceObjects.Request(place_ball=True)
    assert request.place_ball and PlaceObjects.Response().success is False
