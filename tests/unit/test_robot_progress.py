"""The no-progress check and its backup (progress.py) and their use by cognition
(progress_time_s; 0, the default, is off: the paper)."""
import math

import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind
from roboroos_robot.cognition import Cognition, CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.path_integration import PathIntegrator, Pose
from roboroos_robot.progress import (
    ProgressChecker,
    ProgressConfig,
    backup_duration_s,
    backup_sign,
)
from roboroos_robot.schemas import SchemaKind

ROBOT_ID = 2
PACKET_NS = 40_000_000
ON = ProgressConfig(progress_time_s=1.0)


def packets_ns(duration_s: float):
    """Packet times (ns) every 40 ms from 1 s to 1 s + duration_s."""
    return [1_000_000_000 + k * PACKET_NS for k in range(int(duration_s * 25) + 1)]


def test_standing_still_while_driving_backs_off_after_the_time_and_not_before():
    checker = ProgressChecker(ON)
    still = Pose(0.1, 0.27, 1.29)
    times = packets_ns(1.2)
    results = [checker.observe(still, t, ()) for t in times]
    first = next(k for k, r in enumerate(results) if r is not None)
    assert (times[first] - times[0]) * 1e-9 == pytest.approx(1.0)
    backup = results[first]
    assert (backup.kind, backup.tag) == (SchemaKind.TRAVERSE, 'backup')
    assert backup.length == pytest.approx(-ON.backup_distance_m)     # nothing near: backwards
    assert backup.max_speed == ON.backup_speed_mps
    # the backup keeps its time, then the check starts afresh
    duration_ns = int(backup_duration_s(ON.backup_distance_m, ON.backup_speed_mps,
                                        ON.backup_accel_mps2) * 1e9)
    assert checker.backing_up(times[first] + duration_ns - 1)
    assert not checker.backing_up(times[first] + duration_ns)
    assert checker.observe(still, times[first] + duration_ns, ()) is None


def test_moving_or_turning_is_progress_and_vision_noise_is_not():
    for step in (Pose(0.03, 0.0, 0.0), Pose(0.0, 0.0, 0.2)):      # 3 cm, or 0.2 rad
        checker = ProgressChecker(ON)
        times = packets_ns(3.0)
        poses = [Pose(step.x_m * k, step.y_m * k, field.wrap_angle(step.heading_rad * k))
                 for k in range(len(times))]
        assert all(checker.observe(p, t, ()) is None for p, t in zip(poses, times, strict=True))
    noisy = ProgressChecker(ON)
    jitter = [Pose(0.005 * (-1) ** k, 0.0, 0.05 * (-1) ** k) for k in range(26)]
    assert any(noisy.observe(p, t, ()) is not None
               for p, t in zip(jitter, packets_ns(1.0), strict=True))


def test_not_seen_is_neither_progress_nor_a_reason_to_back_off():
    checker = ProgressChecker(ON)
    times = packets_ns(3.0)
    assert checker.observe(Pose(0.0, 0.0, 0.0), times[0], ()) is None
    assert all(checker.observe(None, t, ()) is None for t in times[1:])


def test_the_backup_goes_toward_the_end_with_more_room():
    facing_east = Pose(0.0, 0.0, 0.0)
    assert backup_sign(facing_east, ((0.15, 0.0),)) == -1.0       # a robot in front: back up
    assert backup_sign(facing_east, ((-0.15, 0.0),)) == 1.0       # behind: drive forward
    assert backup_sign(Pose(-1.30, 0.0, 0.0), ()) == 1.0          # our end wall behind
    assert backup_sign(Pose(-1.30, 0.0, math.pi), ()) == -1.0     # facing it


def test_backup_duration_is_a_trapezoid_or_a_triangle():
    assert backup_duration_s(1.0, 0.5, 2.0) == pytest.approx(1.0 / 0.5 + 0.5 / 2.0)
    assert backup_duration_s(0.06, 0.5, 2.0) == pytest.approx(2.0 * math.sqrt(0.06 / 2.0))


def test_bad_progress_values_are_refused_naming_the_field():
    errors = CognitionConfig(progress=ProgressConfig(progress_time_s=-1.0, progress_radius_m=0.0,
                                                     backup_speed_mps=math.nan)).validate()
    for name in ('progress_time_s', 'progress_radius_m', 'backup_speed_mps'):
        assert any(name in e for e in errors), (name, errors)


def _packet(stamp_ns, me, others, goal):
    robots = (RobotReport(0, ROBOT_ID, *me, True),
              *(RobotReport(1, i, x, y, 0.0, True) for i, (x, y) in enumerate(others)))
    return Packet(1 + stamp_ns // PACKET_NS, stamp_ns, 0.05, robots, BallReport(1.2, 0.6, True),
                  (CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row),))


def _drive_pinned(progress: ProgressConfig, duration_s: float = 1.6, updated_to=None):
    """Us pinned at (-0.5, 0) facing +x, told to go 1 m east, a robot of theirs 0.3 m
    beside: the decisions of every packet (vision sees us at the same place throughout);
    with updated_to, the config is replaced by that one before the first packet (a runtime
    parameter update)."""
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, progress=progress), PathIntegrator())
    if updated_to is not None:
        brain.config = CognitionConfig(robot_id=ROBOT_ID, progress=updated_to)
    goal = field.world_to_cell(0.5, 0.0)
    return [brain.step(_packet(t, (-0.5, 0.0, 0.0), [(-0.5, 0.3)], goal), t, False)
            for t in packets_ns(duration_s)]


def test_cognition_backs_off_a_pinned_robot_once_and_lets_the_backup_run():
    decisions = _drive_pinned(ON)
    kinds = [(d.schema.kind, d.schema.tag) if d.schema is not None else None
             for d in decisions]
    backups = [k for k, kind in enumerate(kinds) if kind == (SchemaKind.TRAVERSE, 'backup')]
    assert len(backups) == 1, kinds
    assert decisions[backups[0]].recovery.startswith('no progress for 1.0 s')
    assert all(kind not in (None, (SchemaKind.TRAVERSE, 'backup'))
               for kind in kinds[:backups[0]])
    assert kinds[backups[0] + 1] is None            # the backup is left running
    off = _drive_pinned(ProgressConfig())
    assert all(d.schema is not None and d.schema.tag != 'backup' and not d.recovery
               for d in off)
    # set at runtime (ros2 param set), in either direction
    switched_on = _drive_pinned(ProgressConfig(), updated_to=ON)
    assert [d.recovery != '' for d in switched_on] == [d.recovery != '' for d in decisions]
    switched_off = _drive_pinned(ON, updated_to=ProgressConfig())
    assert not any(d.recovery for d in switched_off)


def test_a_halted_robot_is_never_backed_off():
    brain = Cognition(CognitionConfig(robot_id=ROBOT_ID, progress=ON), PathIntegrator())
    for t in packets_ns(3.0):
        packet = _packet(t, (-0.5, 0.0, 0.0), [], field.world_to_cell(0.5, 0.0))
        halted = Packet(packet.sequence, packet.stamp_ns, packet.frame_age_s, packet.robots,
                        packet.ball, (CommandReport(ROBOT_ID, CommandKind.HALT, 0.0, 0.0),))
        assert brain.step(halted, t, False).schema.kind == SchemaKind.HALT
