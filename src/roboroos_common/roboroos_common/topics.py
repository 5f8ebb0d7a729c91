"""Topic and service names of the graph, in one place (docs/architecture.md lists them all).

Per-robot names are relative: a robot node runs in namespace /robot_<id> (ours) so its `status`
resolves to /robot_2/status. Graph-wide names are absolute.
"""
CAMERA_IMAGE = '/camera/image_raw'          # sensor_msgs/Image, header.stamp = capture time
VISION_FRAME = '/vision/frame'              # roboroos_msgs/VisionFrame
MAPS_COMMANDS = '/maps/commands'            # roboroos_msgs/CommandList
MAPS_FIELD = '/maps/potential_field'        # nav_msgs/OccupancyGrid
REFEREE_STATE = '/referee/state'            # roboroos_msgs/RefereeState
GROUND_TRUTH = '/sim/ground_truth'          # roboroos_msgs/VisionFrame: referee/opponents/eval only
PLACE_OBJECTS = '/sim/place_objects'        # roboroos_msgs/srv/PlaceObjects
DIAGNOSTICS = '/diagnostics'                # diagnostic_msgs/DiagnosticArray (sim real-time factor)

# relative to /robot_<id> (ours) or /opponent_<id> (theirs)
RF_PACKET = 'rf/packet'                     # roboroos_msgs/RfPacket, as this receiver got it
ROBOT_STATUS = 'status'                     # roboroos_msgs/RobotStatus
ROBOT_GRID = 'grid'                         # nav_msgs/OccupancyGrid with flood-fill values
JOINT_STATES = 'joint_states'               # sensor_msgs/JointState at ~50 Hz
HW_WHEEL_CMD = 'hw/wheel_cmd'               # roboroos_msgs/WheelCommand (topic backend)
HW_ENCODERS = 'hw/encoders'                 # roboroos_msgs/EncoderState (topic backend)


def robot_namespace(robot_id: int, ours: bool = True) -> str:
    """Namespace of one robot's nodes and topics."""
    return f'/robot_{robot_id}' if ours else f'/opponent_{robot_id}'
