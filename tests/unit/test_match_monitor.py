"""Hostile values in what the match monitor draws, records and plots (no DDS: MatchRecording,
video, plots and match._play driven directly).

A /maps/commands KICK target or a /vision/frame pose of inf used to raise OverflowError in the
GIF overlay and kill the monitor thread: recording stopped, the clock froze, the MCAP was cut
short and match.py still exited 0.
"""
import math
from types import SimpleNamespace

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import Image

from roboroos_bringup import hang_watch, match, monitor, plots, video
from roboroos_bringup.recorder import McapRecorder, message_type_name
from roboroos_bringup.recording import read_recording
from roboroos_bringup.report import write_report
from roboroos_common import topics
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import CommandKind, RobotPose, Team
from roboroos_msgs.msg import (
    CommandList,
    PlannerCommand,
    RefereeState,
    RobotObservation,
    VisionFrame,
)

HOSTILE = (math.inf, -math.inf, math.nan, 1e308, -1e308)
CAMERA = CameraModel()


def blank_frame():
    return np.zeros((CAMERA.height_px, CAMERA.width_px, 3), np.uint8)


@pytest.mark.parametrize('value', HOSTILE)
def test_overlay_pixel_skips_non_finite_and_absurd_points(value):
    assert video.overlay_pixel(CAMERA, value, 0.0, 2) is None
    assert video.overlay_pixel(CAMERA, 0.0, value, 2) is None


def test_overlay_pixel_of_the_table_is_in_the_scaled_image():
    u, v = video.overlay_pixel(CAMERA, 0.0, 0.0, 2)
    assert 0 <= u < 2 * CAMERA.width_px and 0 <= v < 2 * CAMERA.height_px


@pytest.mark.parametrize('value', HOSTILE)
def test_draw_overlay_survives_hostile_poses_and_targets(value):
    robots = [RobotPose(Team.OURS, 1, value, 0.0, 0.0), RobotPose(Team.OURS, 2, 0.3, 0.2, value),
              RobotPose(Team.THEIRS, 3, 0.0, value, 0.0), RobotPose(Team.OURS, 4, 0.5, 0.0, 0.0)]
    commands = [video.OverlayCommand(4, CommandKind.KICK, value, 0.0),
                video.OverlayCommand(2, CommandKind.KICK, 0.0, value),
                video.OverlayCommand(4, CommandKind.GOTO, value, 3.0),
                video.OverlayCommand(2, CommandKind.GOTO, 5.0, value),
                video.OverlayCommand(1, CommandKind.KICK, 1.0, 0.0)]
    frame = video.draw_overlay(blank_frame(), CAMERA, robots, (value, value), commands, 'x')
    assert frame.shape == (2 * CAMERA.height_px, 2 * CAMERA.width_px, 3)
    assert frame.any()          # the good robots and the text are still drawn


def test_goto_outside_the_grid_has_no_target():
    for col, row in ((1e308, 2.0), (math.nan, 2.0), (30.0, 2.0), (-1.0, 2.0)):
        assert video.command_target_m(video.OverlayCommand(1, CommandKind.GOTO, col, row)) is None
    assert video.command_target_m(video.OverlayCommand(1, CommandKind.GOTO, 3.0, 2.0))


def test_overlay_inputs_from_hostile_messages():
    vision = VisionFrame()
    vision.robots = [RobotObservation(team=0, id=1, x=math.inf, y=math.nan, heading=1e308,
                                      valid=True),
                     RobotObservation(team=7, id=9, x=0.1, y=0.1, valid=True),
                     RobotObservation(team=0, id=2, x=0.1, y=0.1, valid=False)]
    vision.ball.x, vision.ball.y, vision.ball.valid = math.inf, 0.0, True
    commands = CommandList()
    commands.commands = [PlannerCommand(robot_id=1, command=PlannerCommand.KICK, x=math.inf),
                         PlannerCommand(robot_id=1, command=200, x=0.0)]
    view = monitor.MatchView(vision=vision, commands=commands)
    robots, ball, drawn, text = monitor.overlay_inputs(view)
    assert [(r.team, r.robot_id) for r in robots] == [(Team.OURS, 1), (Team.THEIRS, 9)]
    assert len(drawn) == 1 and drawn[0].kind == CommandKind.KICK and text is None
    video.draw_overlay(blank_frame(), CAMERA, robots, ball, drawn, text)


# --- the monitor's per-message work --------------------------------------------------------

def camera_image():
    image = Image(height=CAMERA.height_px, width=CAMERA.width_px, encoding='rgb8',
                  step=3 * CAMERA.width_px)
    image.data = bytes(CAMERA.height_px * CAMERA.width_px * 3)
    return image


def hostile_vision():
    frame = VisionFrame()
    frame.robots = [RobotObservation(team=0, id=1, x=math.inf, y=0.0, heading=math.nan,
                                     valid=True)]
    frame.ball.x, frame.ball.y, frame.ball.valid = 1e308, -1e308, True
    return frame


def hostile_kick():
    commands = CommandList()
    commands.commands = [PlannerCommand(robot_id=1, command=PlannerCommand.KICK, x=math.inf,
                                        y=math.nan)]
    return commands


def make_recording(tmp_path, recorder=None):
    recorder = recorder or McapRecorder(tmp_path / 'monitor.mcap')
    table = {topics.VISION_FRAME: VisionFrame, topics.MAPS_COMMANDS: CommandList,
             topics.REFEREE_STATE: RefereeState}
    for topic, msg_class in table.items():
        recorder.add_topic(topic, message_type_name(msg_class))
    errors = []
    writer = video.Mp4Writer(tmp_path / 'camera.mp4', 100.0)
    return monitor.MatchRecording(recorder, writer, errors.append), recorder, errors


def test_hostile_messages_are_recorded_drawn_and_the_recording_goes_on(tmp_path):
    recording, recorder, errors = make_recording(tmp_path)
    now_s = 10.0
    for step in range(3):
        now_s += 0.1
        recording.on_message(topics.VISION_FRAME, VisionFrame,
                             serialize_message(hostile_vision()), step, now_s)
        recording.on_message(topics.MAPS_COMMANDS, CommandList,
                             serialize_message(hostile_kick()), step, now_s)
        recording.on_image(camera_image, step, now_s)
    referee = RefereeState(score_ours=2)
    recording.on_message(topics.REFEREE_STATE, RefereeState, serialize_message(referee), 9,
                         now_s)
    assert errors == [] and recording.failure is None
    assert recording.video.frame_count == 3
    assert recording.snapshot().referee.score_ours == 2      # the view kept up after them
    recorder.close()
    read_back = read_recording(recorder.path)
    assert len(read_back[topics.VISION_FRAME]) == 3 and len(read_back[topics.MAPS_COMMANDS]) == 3


def test_a_message_that_cannot_be_handled_is_dropped_with_its_topic(tmp_path):
    recording, recorder, errors = make_recording(tmp_path)
    recording.on_message(topics.VISION_FRAME, VisionFrame, b'\x00\x01 not a VisionFrame', 1,
                         1.0)
    recording.on_image(lambda: deserialize_message(b'\x00 not an image', Image), 1, 1.0)
    assert recording.dropped_messages == 2 and recording.failure is None
    assert errors[0].startswith(topics.VISION_FRAME) and errors[1].startswith(topics.CAMERA_IMAGE)
    recording.on_message(topics.REFEREE_STATE, RefereeState,
                         serialize_message(RefereeState(half=2)), 2, 1.1)
    assert recording.snapshot().referee.half == 2
    recorder.close()
    read_back = read_recording(recorder.path)      # as the report reads it: the bad one left out
    assert len(read_back[topics.REFEREE_STATE]) == 1 and not read_back[topics.VISION_FRAME]


def test_a_message_the_caller_has_updates_the_view_without_being_decoded(tmp_path):
    recording, recorder, errors = make_recording(tmp_path)
    data = serialize_message(RefereeState(half=1))
    recording.on_message(topics.REFEREE_STATE, RefereeState, data, 1, 1.0,
                         RefereeState(half=2))
    assert errors == [] and recording.snapshot().referee.half == 2
    recorder.close()
    assert read_recording(recorder.path)[topics.REFEREE_STATE][0][1].half == 1   # data recorded


def test_a_failing_recorder_is_the_recordings_failure(tmp_path):
    class BrokenRecorder(McapRecorder):
        def write(self, topic, data, log_time_ns, publish_time_ns):
            raise OSError('No space left on device')

    recording, recorder, errors = make_recording(
        tmp_path, BrokenRecorder(tmp_path / 'broken.mcap'))
    recording.on_message(topics.REFEREE_STATE, RefereeState,
                         serialize_message(RefereeState()), 1, 1.0)
    assert 'No space left' in recording.failure and topics.REFEREE_STATE in recording.failure
    assert errors == [recording.failure]
    recorder.close()


# --- match.py ends a match whose recording stopped, and says why ----------------------------

class FakeMonitor:
    def __init__(self, fail_after_polls):
        self.polls = 0
        self.fail_after_polls = fail_after_polls
        self.node = SimpleNamespace(snapshot=lambda: monitor.MatchView())

    @property
    def failure(self):
        self.polls += 1
        return 'monitor thread died: OverflowError' if self.polls > self.fail_after_polls \
            else None


def test_play_ends_when_the_recording_stops(monkeypatch):
    monkeypatch.setattr(match.time, 'sleep', lambda s: None)
    supervisor = SimpleNamespace(poll=lambda: None, failure=None, started_at=lambda key: None)
    reason = match._play(FakeMonitor(fail_after_polls=3), supervisor, wall_limit_s=60.0,
                         stop=SimpleNamespace(requested=False),
                         watched=hang_watch.pipeline(5))
    assert reason == 'recording stopped: monitor thread died: OverflowError'


def test_a_failed_match_says_why_in_its_summary(tmp_path):
    recorder = McapRecorder(tmp_path / 'match.mcap')
    recorder.add_topic(topics.REFEREE_STATE, message_type_name(RefereeState))
    recorder.write(topics.REFEREE_STATE, serialize_message(RefereeState()), 1, 1)
    recorder.close()
    write_report(tmp_path, recorder.path, 5, {}, {}, [], None, None, 0, 'test match',
                 'recording stopped: monitor thread died: OverflowError')
    text = (tmp_path / 'summary.md').read_text()
    assert '**Match failed:** recording stopped: monitor thread died' in text


def test_messages_in_hand_must_be_the_ones_the_file_counts(tmp_path):
    recorder = McapRecorder(tmp_path / 'match.mcap')
    recorder.add_topic(topics.REFEREE_STATE, message_type_name(RefereeState))
    recorder.write(topics.REFEREE_STATE, serialize_message(RefereeState()), 1, 1)
    recorder.close()
    one = {topics.REFEREE_STATE: [(1, RefereeState(score_ours=3))]}
    assert write_report(tmp_path, recorder.path, 5, {}, {}, [], None, None, 0, 'kept',
                        messages=one).score_ours == 3          # what was kept, not re-read
    two = {topics.REFEREE_STATE: one[topics.REFEREE_STATE] * 2}
    with pytest.raises(ValueError, match=r"/referee/state': \(2, 1\)"):
        write_report(tmp_path, recorder.path, 5, {}, {}, [], None, None, 0, 'kept', messages=two)


# --- the plots -----------------------------------------------------------------------------

def test_trails_leave_out_non_finite_and_absurd_points(tmp_path):
    frames = []
    for i, value in enumerate((0.0, 0.1) + HOSTILE + (0.2, 0.3)):
        robot = SimpleNamespace(team=Team.OURS, id=1, x=value, y=0.0)
        frames.append((i, SimpleNamespace(robots=[robot], ball=SimpleNamespace(x=value, y=value))))
    plots.plot_trails({topics.GROUND_TRUTH: frames}, tmp_path / 'trails.png', 'hostile')
    assert (tmp_path / 'trails.png').stat().st_size > 0


def test_a_grid_whose_data_does_not_fill_it_is_not_plotted(tmp_path):
    grid = SimpleNamespace(info=SimpleNamespace(width=30, height=15), data=[0] * 7)
    recording = {f'{topics.robot_namespace(1)}/{topics.ROBOT_GRID}': [(0, grid)]}
    assert not plots.plot_flood_fill(recording, tmp_path / 'grid.png', robot_id=1)
