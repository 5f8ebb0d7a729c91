"""The robot core without ROS: packets accepted or refused (naming the field), the frame age at
use, NO_LINK on the core's own clock whatever the status rate, the kick timeout, one source of
defaults (config/robot_node.yaml equals the core configs)."""
import dataclasses
import math
from pathlib import Path

import pytest
import yaml
from test_robot_closed_loop import SimRobot

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Team
from roboroos_robot import cognition, goalkeeper, navigation, schemas, servo
from roboroos_robot.cognition import CognitionConfig
from roboroos_robot.packet_checks import BallReport, CommandReport, Packet, RobotReport
from roboroos_robot.robot_core import RobotCore, RobotCoreConfig
from roboroos_robot.schema_loop import SchemaLoop
from roboroos_robot.schemas import SchemaKind

ROBOT_ID = 2
T0_NS = 1_700_000_000_000_000_000          # a wall-clock-like epoch time (ns)
MS_NS = 1_000_000
YAML_PATH = Path(__file__).parents[2] / 'src/roboroos_robot/config/robot_node.yaml'


def make_core(**overrides) -> RobotCore:
    config = RobotCoreConfig(cognition=CognitionConfig(robot_id=ROBOT_ID))
    return RobotCore(dataclasses.replace(config, **overrides))


def make_packet(sequence=1, stamp_ns=T0_NS, frame_age_s=0.12, me=(-0.5, 0.0, 0.0),
                ball=(0.5, 0.3), command=None, others=()):
    robots = [RobotReport(Team.OURS, ROBOT_ID, *me, True)]
    robots += [RobotReport(team, index, x, y, 0.0, True) for team, index, x, y in others]
    if command is None:
        goal = field.world_to_cell(0.5, 0.0)
        command = CommandReport(ROBOT_ID, CommandKind.GOTO, goal.col, goal.row)
    return Packet(sequence, stamp_ns, frame_age_s, tuple(robots),
                  BallReport(ball[0], ball[1], True), (command,))


def kick_packet(sequence, stamp_ns):
    """Robot 2 behind the ball on the kick line, aimed: the kick (case 1) Traverse."""
    return make_packet(sequence, stamp_ns, me=(0.3 - 0.17, 0.0, 0.0), ball=(0.3, 0.0),
                       command=CommandReport(ROBOT_ID, CommandKind.KICK, 1.37, 0.0))


# --- packets accepted and refused --------------------------------------------------------------

def test_a_good_packet_is_accepted_and_decided_on():
    core = make_core()
    outcome = core.on_packet(make_packet(), T0_NS + 20 * MS_NS)
    assert outcome.accepted and outcome.problem == ''
    assert outcome.decision.mode == cognition.MODE_NAVIGATE
    assert outcome.schema is outcome.decision.schema and outcome.schema is not None
    status = core.status(T0_NS + 30 * MS_NS)
    assert (status.received, status.rejected, status.cognitive_rate_hz) == (1, 0, 1.0)
    assert status.decision is outcome.decision


@pytest.mark.parametrize('packet, field_named', [
    (make_packet(others=[(Team.THEIRS, 3, math.nan, 0.0)]), 'robots[1] (team 1 id 3)'),
    (make_packet(others=[(5, 3, 0.0, 0.0)]), 'robots[1] (team 5 id 3).team'),
    (make_packet(ball=(3.0, 0.0)), 'ball position'),
    (make_packet(command=CommandReport(ROBOT_ID, 9, 0.0, 0.0)), 'commands[0] (robot 2).command'),
    (make_packet(command=CommandReport(ROBOT_ID, CommandKind.GOTO, 40, 3)), 'GOTO cell'),
    (make_packet(frame_age_s=-0.1), 'frame_age'),
])
def test_a_bad_packet_is_refused_with_the_field_named_and_changes_nothing(packet, field_named):
    core = make_core()
    before = core.status(T0_NS).decision
    outcome = core.on_packet(packet, T0_NS)
    assert not outcome.accepted and outcome.decision is None and outcome.schema is None
    assert field_named in outcome.problem
    status = core.status(T0_NS)
    assert (status.received, status.rejected, status.cognitive_rate_hz) == (1, 1, 0.0)
    assert status.decision is before                   # kept going on what it had


def test_a_stale_or_duplicate_sequence_is_refused():
    core = make_core()
    assert core.on_packet(make_packet(sequence=5), T0_NS).accepted
    duplicate = core.on_packet(make_packet(sequence=5), T0_NS + 40 * MS_NS)
    stale = core.on_packet(make_packet(sequence=4), T0_NS + 80 * MS_NS)
    assert 'sequence 5 is a duplicate (last accepted 5)' == duplicate.problem
    assert 'sequence 4 is stale' in stale.problem
    assert core.on_packet(make_packet(sequence=6), T0_NS + 120 * MS_NS).accepted


def test_two_packets_numbered_2_to_the_32_minus_1_do_not_take_over_the_gate():
    core = make_core()
    for sequence in range(10, 15):
        assert core.on_packet(make_packet(sequence=sequence),
                              T0_NS + sequence * 40 * MS_NS).accepted
    for index in range(2):
        hostile = core.on_packet(make_packet(sequence=2**32 - 1), T0_NS + (15 + index) * MS_NS)
        assert not hostile.accepted and 'sequence 4294967295' in hostile.problem
    genuine = core.on_packet(make_packet(sequence=15), T0_NS + 15 * 40 * MS_NS)
    assert genuine.accepted and genuine.decision.mode == cognition.MODE_NAVIGATE


def test_the_sequence_wraps_around_2_to_the_32():
    core = make_core()
    for index, sequence in enumerate((2**32 - 2, 2**32 - 1, 0, 1)):
        assert core.on_packet(make_packet(sequence=sequence), T0_NS + index * 40 * MS_NS).accepted


def test_an_invalid_ball_at_inf_is_accepted_and_played_as_unseen():
    core, reference = make_core(), make_core()
    kick = CommandReport(ROBOT_ID, CommandKind.KICK, 1.37, 0.0)
    good = make_packet(sequence=1, ball=(0.5, 0.3), command=kick)
    for robot in (core, reference):
        robot.on_packet(good, T0_NS)
    unseen = dataclasses.replace(make_packet(sequence=2, stamp_ns=T0_NS + 40 * MS_NS,
                                             command=kick), ball=BallReport(0.5, 0.3, False))
    hostile = dataclasses.replace(unseen, ball=BallReport(math.inf, 123456.0, False))
    expected = reference.on_packet(unseen, T0_NS + 40 * MS_NS)
    outcome = core.on_packet(hostile, T0_NS + 40 * MS_NS)
    assert outcome.accepted and outcome.decision.mode == cognition.MODE_KICK
    assert outcome.schema == expected.schema
    assert outcome.decision.goal_cell == expected.decision.goal_cell
    assert outcome.decision.kick_case == expected.decision.kick_case
    refused = core.on_packet(dataclasses.replace(hostile, sequence=3,
                                                 ball=BallReport(math.inf, 123456.0, True)),
                             T0_NS + 80 * MS_NS)
    assert not refused.accepted and 'ball position (inf, 123456.0)' in refused.problem


def test_a_malformed_packet_is_counted_as_received_and_rejected():
    core = make_core()
    outcome = core.on_malformed('malformed packet: bad value')
    assert not outcome.accepted and outcome.problem == 'malformed packet: bad value'
    status = core.status(T0_NS)
    assert (status.received, status.rejected) == (1, 1)


# --- the frame age at use ----------------------------------------------------------------------

def test_age_at_use_counts_from_the_packets_stamp_and_frame_age():
    core = make_core()
    now_ns = T0_NS + 30 * MS_NS                     # 30 ms after transmission
    outcome = core.on_packet(make_packet(stamp_ns=T0_NS, frame_age_s=0.12), now_ns)
    assert outcome.capture_ns == T0_NS - 120 * MS_NS
    assert outcome.age_at_use_s == pytest.approx(0.15)
    assert outcome.frame_age_s == pytest.approx(0.12)
    status = core.status(now_ns)
    assert status.frame_age_s == pytest.approx(0.12)       # the age applied
    assert status.packet_frame_age_s == pytest.approx(0.12)
    assert status.pose_time_ns == now_ns


def test_an_unset_stamp_counts_the_age_from_the_arrival():
    core = make_core()
    outcome = core.on_packet(make_packet(stamp_ns=0, frame_age_s=0.08), T0_NS)
    assert outcome.capture_ns == T0_NS - 80 * MS_NS
    assert outcome.age_at_use_s == pytest.approx(0.08)


def test_path_integration_adds_only_the_motion_since_the_capture():
    core = make_core()
    capture_ns = T0_NS - 120 * MS_NS
    core.integrator.record(capture_ns - 50 * MS_NS, 0.0, 0.0)
    core.integrator.record(capture_ns - 1 * MS_NS, 0.05, 0.0)      # before capture: not added
    core.integrator.record(T0_NS + 30 * MS_NS, 0.15, 0.0)          # after it: added
    outcome = core.on_packet(make_packet(me=(-0.5, 0.0, 0.0)), T0_NS + 30 * MS_NS)
    assert outcome.decision.pose.x_m == pytest.approx(-0.5 + 0.10)
    assert outcome.decision.pose.y_m == pytest.approx(0.0)


# --- NO_LINK on the core's clock ---------------------------------------------------------------

def test_no_link_halts_at_the_first_tick_after_the_timeout_without_any_status():
    core = make_core(packet_timeout_s=0.5)
    assert core.on_tick(T0_NS) is None                  # no packet yet: already NO_LINK, quiet
    assert core.on_packet(make_packet(), T0_NS).accepted
    halts = [(tick, core.on_tick(T0_NS + tick * MS_NS)) for tick in range(1, 1000)]
    fired = [(tick, schema) for tick, schema in halts if schema is not None]
    assert len(fired) == 1                               # once, on the change to NO_LINK
    tick, schema = fired[0]
    assert tick == 501                                   # first 1 ms tick past 0.5 s
    assert schema.kind == SchemaKind.HALT and schema.tag == 'no-link'
    decision = core.status(T0_NS + tick * MS_NS).decision
    assert decision.mode == cognition.MODE_NO_LINK and decision.schema is schema
    assert core.on_packet(make_packet(sequence=2), T0_NS + 1000 * MS_NS).accepted
    assert core.status(T0_NS + 1000 * MS_NS).decision.mode == cognition.MODE_NAVIGATE


def test_refused_packets_do_not_keep_the_link_alive():
    core = make_core(packet_timeout_s=0.2)
    assert core.on_packet(make_packet(), T0_NS).accepted
    for tick in range(1, 10):
        bad = make_packet(sequence=1 + tick, ball=(math.nan, 0.0))
        assert not core.on_packet(bad, T0_NS + tick * 20 * MS_NS).accepted
    assert core.on_tick(T0_NS + 201 * MS_NS) is not None


def test_a_runtime_packet_timeout_applies_to_the_next_tick():
    core = make_core(packet_timeout_s=0.5)
    assert core.on_packet(make_packet(), T0_NS).accepted
    assert core.on_tick(T0_NS + 300 * MS_NS) is None
    core.configure(dataclasses.replace(core.config, packet_timeout_s=0.25))
    assert core.on_tick(T0_NS + 300 * MS_NS) is not None


def test_the_schema_loop_halts_on_the_cores_watchdog():
    """Driven as robot_node drives it: the watchdog first in every 1 kHz tick."""
    robot = SimRobot(-0.5, 0.0, 0.0)
    core = make_core(packet_timeout_s=0.3)
    clock = [T0_NS]

    def watchdog(clock_now_ns):
        halt = core.on_tick(clock_now_ns)
        if halt is not None:
            loop.slot.put(halt)

    loop = SchemaLoop(lambda: robot, schemas.SchemaRunner(schemas.RunnerLimits(3.0, 40.0)),
                      servo.ServoConfig(), core.integrator, on_tick=watchdog,
                      clock_ns=lambda: clock[0])
    for tick in range(600):
        clock[0] = T0_NS + tick * MS_NS
        if tick == 0:
            loop.slot.put(core.on_packet(make_packet(), clock[0]).schema)
        loop.tick(clock[0])
        robot.step(0.001)
        if tick == 250:
            assert loop.state.schema.kind == SchemaKind.TRAVERSE
    assert loop.state.schema.tag == 'no-link'


# --- the kick timeout --------------------------------------------------------------------------

def test_a_running_kick_is_left_alone_until_the_kick_timeout():
    core = make_core(kick_timeout_s=1.5)
    first = core.on_packet(kick_packet(1, T0_NS), T0_NS)
    assert first.schema.tag == 'kick'
    running = core.on_packet(kick_packet(2, T0_NS + 1000 * MS_NS), T0_NS + 1000 * MS_NS,
                             kick_unfinished=True)
    assert running.schema is None and running.decision.kick_case == 1     # left alone
    timed_out = core.on_packet(kick_packet(3, T0_NS + 1600 * MS_NS), T0_NS + 1600 * MS_NS,
                               kick_unfinished=True)
    assert timed_out.schema is not None and timed_out.schema.tag == 'kick'  # decided afresh


def test_a_finished_kick_is_decided_afresh():
    core = make_core()
    assert core.on_packet(kick_packet(1, T0_NS), T0_NS).schema.tag == 'kick'
    again = core.on_packet(kick_packet(2, T0_NS + 40 * MS_NS), T0_NS + 40 * MS_NS,
                           kick_unfinished=False)
    assert again.schema is not None


# --- configuration -----------------------------------------------------------------------------

@pytest.mark.parametrize('config, name', [
    (RobotCoreConfig(packet_timeout_s=0.0), 'packet_timeout_s'),
    (RobotCoreConfig(kick_timeout_s=math.nan), 'kick_timeout_s'),
    (RobotCoreConfig(frame_age_mode='guess'), 'frame_age_mode'),
    (RobotCoreConfig(cognition=CognitionConfig(robot_id=5)), 'robot_id'),
    (RobotCoreConfig(cognition=CognitionConfig(
        nav=navigation.NavConfig(look_ahead_cells=11))), 'look_ahead_cells'),
])
def test_a_bad_configuration_names_the_field(config, name):
    errors = config.validate()
    assert len(errors) == 1 and errors[0].startswith(name)
    with pytest.raises(ValueError, match=name):
        RobotCore(config)


def _core_defaults() -> dict:
    """The leaf fields of the configs robot_node builds from its parameters, by name."""
    core = RobotCoreConfig()
    cognition_config = core.cognition
    defaults = {}
    for config in (core, core.checks, cognition_config, cognition_config.grid,
                   cognition_config.nav, cognition_config.kick, cognition_config.progress,
                   servo.ServoConfig()):
        for item in dataclasses.fields(config):
            value = getattr(config, item.name)
            if not dataclasses.is_dataclass(value):
                assert item.name not in defaults, f'{item.name} in two configs'
                defaults[item.name] = value
    # the keeper's own options (its align limits are the navigation's, named once above)
    defaults.update({name: getattr(cognition_config.keeper, name) for name in goalkeeper.OPTIONS})
    return defaults


def test_robot_node_yaml_equals_the_core_defaults():
    parameters = yaml.safe_load(YAML_PATH.read_text())['robot_node']['ros__parameters']
    shell_only = {'hw_backend', 'hw_run_id', 'schema_rate_hz', 'status_rate_hz', 'grid_rate_hz'}
    defaults = _core_defaults()
    assert set(parameters) - shell_only <= set(defaults)
    for name in set(parameters) - shell_only:
        default = defaults[name]
        expected = pytest.approx(default) if isinstance(default, float) else default
        assert parameters[name] == expected, name
