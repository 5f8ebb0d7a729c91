"""sim_node and camera_node as processes: ground truth, joint states, placing, both backends."""
import math
import time

import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import Image, JointState

from roboroos_common import hardware_interface, hardware_topics, robot_hardware, topics
from roboroos_msgs.msg import RobotObservation, VisionFrame
from roboroos_msgs.srv import PlaceObjects

pytestmark = pytest.mark.graph
RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


def call_place(graph, request, timeout_s=15.0):
    client = graph.node.create_client(PlaceObjects, topics.PLACE_OBJECTS)
    try:
        assert client.wait_for_service(timeout_sec=timeout_s), 'no /sim/place_objects service'
        future = client.call_async(request)
        deadline = time.monotonic() + timeout_s
        while not future.done():
            assert time.monotonic() < deadline, 'place_objects did not answer'
            time.sleep(0.05)
        return future.result()
    finally:
        graph.node.destroy_client(client)


def robot(frame, team, robot_id):
    return next(r for r in frame.robots if r.team == team and r.id == robot_id)


def test_ground_truth_joint_states_place_objects_and_camera(graph):
    graph.start('roboroos_sim', 'sim_node',
                params={'hw_run_id': f'graphtest{graph.domain_id}', 'scenario': 'kickoff'})
    graph.start('roboroos_sim', 'camera_node', params={'seed': 3})
    frames = graph.collect(topics.GROUND_TRUTH, VisionFrame, count=5, qos=RELIABLE)
    assert len(frames[-1].robots) == 10 and frames[-1].ball.valid
    assert frames[-1].header.frame_id == 'field'
    stamp_s = frames[-1].header.stamp.sec + frames[-1].header.stamp.nanosec * 1e-9
    assert abs(stamp_s - time.time()) < 2.0
    joints = graph.collect('/opponent_3/joint_states', JointState, count=2, qos=RELIABLE)
    assert list(joints[-1].name) == ['left_wheel', 'right_wheel']
    graph.collect('/robot_0/joint_states', JointState, count=1, qos=RELIABLE)

    request = PlaceObjects.Request()
    request.robots = [RobotObservation(team=RobotObservation.TEAM_THEIRS, id=2, x=0.4, y=-0.3,
                                       heading=1.0)]
    request.place_ball = True
    request.ball.x, request.ball.y = -0.5, 0.25
    response = call_place(graph, request)
    assert response.success, response.message
    placed = graph.collect(
        topics.GROUND_TRUTH, VisionFrame, qos=RELIABLE,
        until=lambda f: abs(robot(f, RobotObservation.TEAM_THEIRS, 2).x - 0.4) < 1e-3)[-1]
    assert robot(placed, RobotObservation.TEAM_THEIRS, 2).y == pytest.approx(-0.3, abs=1e-3)
    assert (placed.ball.x, placed.ball.y) == pytest.approx((-0.5, 0.25), abs=1e-3)

    bad = PlaceObjects.Request()
    bad.robots = [RobotObservation(team=RobotObservation.TEAM_OURS, id=1, x=5.0, y=0.0)]
    response = call_place(graph, bad)
    assert not response.success and 'robots[0]' in response.message

    image = graph.collect(topics.CAMERA_IMAGE, Image, count=1, qos=RELIABLE)[0]
    assert (image.height, image.width, image.encoding) == (217, 376, 'rgb8')
    assert image.header.frame_id == 'camera'
    assert len(image.data) == 217 * 376 * 3


def test_topic_backend_carries_pwm_and_counts(graph):
    graph.start('roboroos_sim', 'sim_node',
                params={'hw_backend': 'topic', 'hw_topic_rate_hz': 100.0})
    # on a node no executor spins, as robot_node's: read_encoders() takes the messages itself
    hardware = hardware_topics.hardware_node(graph.node, 'test_hardware')
    robot_side = hardware_topics.TopicRobotSide(hardware, topics.robot_namespace(2),
                                                max_rate_hz=100.0)
    deadline = time.monotonic() + 15.0
    while robot_side.read_encoders().sample_time_ns == 0:
        graph.check_alive()
        assert time.monotonic() < deadline, 'no encoder message on /robot_2/hw/encoders'
        time.sleep(0.05)
    start = robot_side.read_encoders()

    def turned_m() -> float:
        return ((robot_side.read_encoders().left_counts - start.left_counts)
                * robot_hardware.METRES_PER_COUNT)
    # ~1 m/s at PWM 0.3: 0.3 m in ~0.4 s when the machine keeps up; a loaded machine delays the
    # commands past the sim's PWM timeout now and then, so drive until then (5 s at most)
    end_time = time.monotonic() + 5.0
    while turned_m() < 0.3 and time.monotonic() < end_time:
        robot_side.write_pwm(0.3, 0.3, time.time_ns())
        time.sleep(0.002)
    robot_side.write_pwm(0.0, 0.0, time.time_ns())
    moved = robot_side.read_encoders()
    assert moved.sample_time_ns > start.sample_time_ns
    assert turned_m() > 0.3
    assert moved.right_counts - start.right_counts > 0
    joints = graph.collect('/robot_2/joint_states', JointState, count=1, qos=RELIABLE)
    assert all(math.isfinite(v) for v in joints[0].position)
    # no command any more: the sim times the last one out and the wheels stop
    time.sleep(1.0)
    a = robot_side.read_encoders()
    time.sleep(0.3)
    b = robot_side.read_encoders()
    hardware.destroy_node()
    assert abs(b.left_counts - a.left_counts) < 50


def test_shm_backend_serves_pwm_and_counts_and_times_out(graph):
    run_id = f'graphshm{graph.domain_id}'
    graph.start('roboroos_sim', 'sim_node', params={'hw_run_id': run_id})
    graph.collect(topics.GROUND_TRUTH, VisionFrame, count=1, qos=RELIABLE)
    block = hardware_interface.SharedHardwareBlock(
        hardware_interface.block_name(run_id, 'ours', 1), create=False)
    try:
        start = block.read_encoders()
        assert abs(start.sample_time_ns - time.time_ns()) < 1e9   # fresh: the sim is stepping
        end_time = time.monotonic() + 0.8
        while time.monotonic() < end_time:
            block.write_pwm(0.4, 0.2, time.time_ns())
            time.sleep(0.001)
        driving = block.read_encoders()
        joints = graph.collect('/robot_1/joint_states', JointState, count=1, qos=RELIABLE)[0]
        left_m = (driving.left_counts - start.left_counts) * robot_hardware.METRES_PER_COUNT
        right_m = (driving.right_counts - start.right_counts) * robot_hardware.METRES_PER_COUNT
        assert left_m > 0.3 and right_m > 0.1 and left_m > right_m
        # the robot node "dies": its last command ages out and the wheels stop
        time.sleep(1.0)
        a = block.read_encoders()
        time.sleep(0.3)
        b = block.read_encoders()
        assert b.sample_time_ns > a.sample_time_ns
        assert abs(b.left_counts - a.left_counts) < 50
        assert list(joints.effort) in ([pytest.approx(0.4), pytest.approx(0.2)], [0.0, 0.0])
    finally:
        block.close()
