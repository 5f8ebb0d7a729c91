"""FrameMatcher: each command list goes out with the world of the frame it was planned from."""
from dataclasses import fields
from pathlib import Path

import numpy as np
import pytest
import yaml

from roboroos_common.vocabulary import CommandKind
from roboroos_maps.frame_matcher import EMPTY_WORLD, CommandListIn, FrameMatcher, MatcherConfig
from roboroos_maps.planner import Command, PlannerConfig
from roboroos_maps.potential_field import FieldConfig
from roboroos_maps.rf_link import ChannelConfig, FrameAgeConfig
from roboroos_maps.world import TrackerConfig, make_world

CONFIG_DIR = Path(__file__).resolve().parents[2] / 'src' / 'roboroos_maps' / 'config'


def make_world_at(frame_number: int):
    """A world whose ball x (mm) names its frame, so a match shows which frame it used."""
    return make_world(ours=[(-1.0, 0.0, 0.0)], ball=(frame_number / 1000.0, 0.0),
                      stamp_s=frame_number * 0.04, frame_number=frame_number)


def make_commands(frame_number: int, received_s: float = 0.0) -> CommandListIn:
    return CommandListIn(frame_number, frame_number * 0.04,
                         (Command(1, CommandKind.GOTO, 3.0, 4.0),), received_s)


def frames_of(matches) -> list[tuple[int, int | None]]:
    return [(m.command_list.frame_number, m.world_frame_number) for m in matches]


def test_a_list_after_its_frame_goes_out_at_once_with_that_frame():
    matcher = FrameMatcher()
    for n in range(5):
        assert matcher.add_world(make_world_at(n)) == ()
    (match,) = matcher.add_commands(make_commands(3, received_s=12.5))
    assert match.exact and match.world_frame_number == 3
    assert match.world.ball.x_m == pytest.approx(0.003)
    assert match.command_list.received_s == 12.5   # the arrival time travels with it


def test_a_list_that_overtook_its_frame_waits_for_it():
    matcher = FrameMatcher()
    matcher.add_world(make_world_at(10))
    assert matcher.add_commands(make_commands(11)) == ()
    assert matcher.add_commands(make_commands(12)) == ()
    assert matcher.waiting == 2
    # frame 11 releases list 11 only; frame 12 then releases list 12, each with its own frame
    assert frames_of(matcher.add_world(make_world_at(11))) == [(11, 11)]
    (match,) = matcher.add_world(make_world_at(12))
    assert match.exact and match.world.ball.x_m == pytest.approx(0.012)
    assert matcher.waiting == 0


def test_a_later_frame_releases_waiting_lists_with_the_newest_frame_before_theirs():
    matcher = FrameMatcher()
    matcher.add_world(make_world_at(10))
    matcher.add_commands(make_commands(11))
    matcher.add_commands(make_commands(13))
    # frame 11 never comes (vision dropped it); 14 releases both, oldest first
    assert frames_of(matcher.add_world(make_world_at(14))) == [(11, 10), (13, 10)]


def test_a_gone_frame_uses_the_newest_earlier_one_else_the_newest():
    matcher = FrameMatcher(frame_buffer=3)
    for n in (2, 4, 6, 8):   # 2 is pushed out by the buffer of 3
        matcher.add_world(make_world_at(n))
    (match,) = matcher.add_commands(make_commands(7))
    assert (match.world_frame_number, match.exact) == (6, False)
    (match,) = matcher.add_commands(make_commands(2))   # older than all kept: the newest
    assert match.world_frame_number == 8


def test_before_any_frame_the_world_is_empty():
    (match,) = FrameMatcher().add_commands(make_commands(5))
    assert match.world is EMPTY_WORLD and match.world_frame_number is None
    assert not match.exact
    assert all(robot is None for robot in match.world.ours + match.world.theirs)


def test_too_many_waiting_lists_send_the_oldest_with_what_is_there():
    matcher = FrameMatcher(frame_buffer=2)
    matcher.add_world(make_world_at(0))
    assert matcher.add_commands(make_commands(1)) == ()
    assert matcher.add_commands(make_commands(2)) == ()
    assert frames_of(matcher.add_commands(make_commands(3))) == [(1, 0)]
    assert matcher.waiting == 2


def test_every_list_goes_out_exactly_once_whatever_the_interleaving():
    # Seeded random interleavings of frames 0..199 and their lists, each list at most 3 frames
    # ahead of or behind its frame (two DDS paths); some frames never arrive.
    rng = np.random.default_rng(5)
    for _ in range(20):
        events = []
        for n in range(200):
            if rng.random() > 0.1:
                events.append((n + rng.uniform(0.0, 3.0), 'frame', n))
            events.append((n + rng.uniform(0.0, 3.0), 'list', n))
        matcher = FrameMatcher()
        sent = []
        arrived = set()
        for _, kind, n in sorted(events):
            if kind == 'frame':
                arrived.add(n)
                out = matcher.add_world(make_world_at(n))
            else:
                out = matcher.add_commands(make_commands(n))
            for match in out:
                sent.append(match)
                planned_from = match.command_list.frame_number
                if planned_from in arrived:     # its frame came first: that frame
                    assert match.exact
                elif any(a < planned_from for a in arrived):   # else never a later frame
                    assert match.world_frame_number < planned_from
        # the lists still waiting at the end are those newer than the last frame
        assert len(sent) + matcher.waiting == 200
        numbers = [m.command_list.frame_number for m in sent]
        assert len(numbers) == len(set(numbers))


def test_frame_buffer_must_be_positive():
    assert MatcherConfig(0).validate() == ['frame_buffer=0 must be >= 1']
    with pytest.raises(ValueError, match='frame_buffer=0'):
        FrameMatcher(frame_buffer=0)


def test_config_files_equal_the_core_defaults():
    def defaults(*core_types):
        return {f.name: getattr(core(), f.name) for core in core_types for f in fields(core)}

    rf = yaml.safe_load((CONFIG_DIR / 'rf_node.yaml').read_text())['rf_node']['ros__parameters']
    channel = defaults(ChannelConfig, FrameAgeConfig, TrackerConfig, MatcherConfig)
    channel.pop('receivers')   # the team size, not a parameter
    assert {name: rf[name] for name in channel} == channel
    maps = yaml.safe_load((CONFIG_DIR / 'maps_node.yaml').read_text())
    maps = maps['maps_node']['ros__parameters']
    core = defaults(PlannerConfig, FieldConfig, TrackerConfig)
    assert {name: maps[name] for name in core} == core
