"""Referee core: a restarted simulator (ground truth numbered from 0 again) restarts play properly.

A simulator at 100 Hz numbers its frames 0, 1, 2, ...; restart_sim() starts a new one: the
numbering begins at 0 again and the world is back at its start. Hostile frames are slipped in
between the real ones with their own numbers.
"""
import numpy as np
import pytest

from roboroos_common import field
from roboroos_common.vocabulary import BallState, RobotPose, Side, Stage, Team
from roboroos_sim.referee import (
    FrameNumbering,
    Referee,
    RefereeConfig,
    WorldState,
    kickoff_formation,
)

DT_S = 0.01
HALF_L = field.FIELD_LENGTH_M / 2.0
RESTARTED = 'simulator restarted'


def make_config(**changes) -> RefereeConfig:
    values = dict(half_length_s=30.0, goal_pause_s=0.5, placement_s=0.5, half_time_s=1.0,
                  kickoff_timeout_s=3.0, stuck_timeout_s=5.0, drop_pause_s=0.3)
    values.update(changes)
    return RefereeConfig(**values)


class Sim:
    """A simulator publishing numbered ground truth every DT_S to a referee."""

    def __init__(self, config=None):
        self.referee = Referee(config or make_config())
        self.time_s = 0.0
        self.frame_number = 0
        self.ball = BallState(0.0, 0.0)
        self.robots: tuple[RobotPose, ...] = kickoff_formation(Side.OURS)
        self.outputs = []

    def feed(self, frame_number, ball=None):
        """One frame with frame_number at the current time (no time step)."""
        world = WorldState(self.time_s, self.robots, ball or self.ball, frame_number)
        output = self.referee.update(world)
        self.outputs.append(output)
        return output

    def step(self):
        self.time_s += DT_S
        output = self.feed(self.frame_number)
        self.frame_number += 1
        return output

    def run(self, duration_s):
        end = self.time_s + duration_s
        while self.time_s < end - 1e-9:
            self.step()
        return self.referee.state

    def run_until(self, stage, timeout_s):
        end = self.time_s + timeout_s
        while self.referee.state.stage != stage:
            assert self.time_s < end, f'no {stage.name} within {timeout_s} s: {self.referee.state}'
            self.step()
        return self.referee.state

    def restart_sim(self, ball=None):
        """A new simulator: numbering from 0, the world back at the kickoff formation (ball
        at the centre unless given)."""
        self.frame_number = 0
        self.ball = ball or BallState(0.0, 0.0)
        self.robots = kickoff_formation(Side.OURS)

    def kick_off(self):
        self.run_until(Stage.KICKOFF, 5.0)
        self.ball = BallState(0.1, 0.0, 0.5, 0.0)
        return self.run_until(Stage.PLAY, 1.0)

    def events(self):
        return [event for output in self.outputs for event in output.events]

    def placements(self):
        return [output.placement for output in self.outputs if output.placement is not None]


def playing_after_a_goal(config=None) -> Sim:
    """A match in PLAY, 1:0 after our goal and their kickoff, some of the half played."""
    sim = Sim(config)
    sim.referee.start()
    sim.kick_off()
    sim.ball = BallState(HALF_L + 0.1, 0.0)
    sim.run_until(Stage.HALT, 2.0)
    sim.ball = BallState(0.0, 0.0)
    sim.kick_off()
    sim.ball = BallState(0.4, 0.3, 0.3, 0.0)    # rolling: not stuck
    sim.run(1.0)
    assert sim.referee.state.stage == Stage.PLAY
    assert (sim.referee.state.score_ours, sim.referee.state.score_theirs) == (1, 0)
    return sim


def test_restart_in_play_halts_then_drop_ball_then_play_keeping_score_and_clock():
    config = make_config()
    sim = playing_after_a_goal(config)
    sim.restart_sim(ball=BallState(0.03, 0.0))    # the new world: ball near the centre
    restarted_s = sim.time_s
    state = sim.run_until(Stage.HALT, 1.0)
    # confirmed once the new numbering counted up for restart_confirm_s
    assert sim.time_s - restarted_s == pytest.approx(config.restart_confirm_s, abs=2 * DT_S)
    assert state.last_event == RESTARTED and state.kickoff_side == Side.NONE
    assert (state.score_ours, state.score_theirs) == (1, 0)
    clock_s = state.time_left_s
    halted_s = sim.time_s
    state = sim.run_until(Stage.PLACEMENT, 1.0)
    assert sim.time_s - halted_s == pytest.approx(config.drop_pause_s, abs=2 * DT_S)
    placement = sim.placements()[-1]
    assert placement.ball_xy_m == (0.0, 0.0)     # the neutral spot nearest the new ball
    moved = {(pose.team, pose.robot_id): pose for pose in placement.robots}
    assert (Team.OURS, 1) in moved               # our kicker stood at the ball: moved clear
    for pose in sim.robots:
        final = moved.get((pose.team, pose.robot_id), pose)
        assert np.hypot(final.x_m, final.y_m) >= config.drop_clearance_m - 1e-9
    state = sim.run_until(Stage.PLAY, 1.0)
    assert state.kickoff_side == Side.NONE
    assert (state.score_ours, state.score_theirs) == (1, 0)
    assert state.time_left_s == pytest.approx(clock_s, abs=2 * DT_S)   # stopped meanwhile
    assert sim.events().count(RESTARTED) == 1


def test_restart_in_kickoff_repeats_the_kickoff_for_the_same_side():
    sim = Sim(make_config(kickoff_first=Side.THEIRS))
    sim.referee.start()
    sim.run_until(Stage.KICKOFF, 2.0)
    sim.run(0.5)
    sim.restart_sim()
    state = sim.run_until(Stage.HALT, 1.0)
    assert state.last_event == RESTARTED and state.kickoff_side == Side.THEIRS
    placements_before = len(sim.placements())
    state = sim.run_until(Stage.PLACEMENT, 1.0)
    assert state.kickoff_side == Side.THEIRS
    assert sim.placements()[placements_before:] == [sim.placements()[0]]  # the same formation
    state = sim.run_until(Stage.KICKOFF, 1.0)
    assert state.kickoff_side == Side.THEIRS


def test_restart_in_placement_requests_the_placement_again_and_gives_it_time():
    config = make_config(placement_s=0.5)
    sim = Sim(config)
    sim.run(1.0)
    sim.referee.start()
    sim.step()
    first = sim.placements()
    assert len(first) == 1
    sim.run(0.2)
    announced = sim.referee.state
    sim.restart_sim()
    sim.run(config.restart_confirm_s + 2 * DT_S)
    assert sim.referee.state == announced            # nothing changes in the announcement
    assert sim.placements() == first * 2              # asked again, the same formation
    assert sim.events().count(RESTARTED) == 1
    asked_again_s = sim.time_s
    sim.run_until(Stage.KICKOFF, 1.0)
    assert sim.time_s - asked_again_s == pytest.approx(config.placement_s, abs=3 * DT_S)


def test_restart_during_a_drop_ball_placement_keeps_the_spot_and_clears_the_new_world():
    config = make_config(stuck_timeout_s=1.0)
    sim = Sim(config)
    sim.referee.start()
    sim.kick_off()
    sim.ball = BallState(0.6, 0.3)                   # stuck near the (+x, +y) quarter point
    sim.run_until(Stage.PLACEMENT, 3.0)
    spot = sim.placements()[-1].ball_xy_m
    assert spot == pytest.approx((HALF_L / 2.0, field.FIELD_WIDTH_M / 4.0))
    sim.restart_sim()
    robot = RobotPose(Team.THEIRS, 2, spot[0] + 0.05, spot[1], 0.0)   # in the new world
    sim.robots = (robot,)
    count = len(sim.placements())
    sim.run(config.restart_confirm_s + 2 * DT_S)
    assert sim.referee.state.stage == Stage.PLACEMENT
    again = sim.placements()[count:]
    assert len(again) == 1 and again[0].ball_xy_m == spot
    (moved,) = again[0].robots
    assert np.hypot(moved.x_m - spot[0], moved.y_m - spot[1]) == pytest.approx(
        config.drop_clearance_m)
    assert sim.run_until(Stage.PLAY, 1.0).kickoff_side == Side.NONE


@pytest.mark.parametrize('stage', [Stage.PRE_GAME, Stage.HALT, Stage.HALF_TIME,
                                   Stage.FULL_TIME])
def test_restart_in_other_stages_changes_nothing(stage):
    config = make_config(half_length_s=2.0, halves=2, goal_pause_s=3.0, half_time_s=3.0)
    sim = Sim(config)
    sim.run(0.5)
    if stage != Stage.PRE_GAME:
        sim.referee.start()
        sim.kick_off()
        if stage == Stage.HALT:
            sim.ball = BallState(-HALF_L - 0.1, 0.0)
            sim.run_until(Stage.HALT, 1.0)
        else:
            sim.ball = BallState(0.4, 0.3, 0.3, 0.0)
            sim.run_until(Stage.HALF_TIME, 3.0)
            if stage == Stage.FULL_TIME:
                sim.ball = BallState(0.0, 0.0)
                sim.kick_off()
                sim.ball = BallState(0.4, 0.3, 0.3, 0.0)
                sim.run_until(Stage.FULL_TIME, 3.0)
    announced = sim.referee.state
    placements = len(sim.placements())
    sim.restart_sim()
    sim.run(config.restart_confirm_s + 2 * DT_S)
    assert sim.referee.state == announced
    assert len(sim.placements()) == placements
    assert sim.events().count(RESTARTED) == 1


def test_two_restarts_each_restart_play():
    sim = playing_after_a_goal()
    for _ in range(2):
        sim.restart_sim(ball=BallState(0.4, 0.3, 0.3, 0.0))
        sim.run_until(Stage.HALT, 1.0)
        sim.run_until(Stage.PLAY, 2.0)
        sim.run(1.0)
    assert sim.events().count(RESTARTED) == 2
    assert (sim.referee.state.score_ours, sim.referee.state.score_theirs) == (1, 0)


def test_hostile_frames_between_the_real_ones_never_halt_the_match():
    """Small numbers, a counting sequence, a burst and a huge number from a second publisher."""
    rng = np.random.default_rng(19)
    sim = playing_after_a_goal()
    hostile_count = 0
    for k in range(600):                     # 6 s of real frames
        sim.step()
        if k % 20 == 0:                      # a lone small number
            sim.feed(int(rng.integers(0, 5)))
        elif k % 20 == 5:                    # a hostile numbering counting up at the same rate
            sim.feed(hostile_count)
            hostile_count += 1
        elif k % 100 == 50:                  # a burst counting up from 0 within 1 ms
            for number in range(60):
                sim.time_s += 1e-5
                sim.feed(number)
        elif k % 100 == 90:                  # a huge number, then the real ones look far behind
            sim.feed(4_000_000_000)
    assert RESTARTED not in sim.events()
    assert sim.referee.state.stage == Stage.PLAY


def test_late_and_lost_frames_are_no_restart_and_a_later_restart_is_still_seen():
    sim = playing_after_a_goal()
    sim.frame_number -= sim.referee.config.restart_backstep_frames   # a few back: reordered
    sim.run(0.5)
    sim.frame_number += 500                                           # 5 s of frames lost
    sim.run(1.0)
    assert RESTARTED not in sim.events()
    assert sim.referee.state.stage == Stage.PLAY
    sim.restart_sim(ball=BallState(0.4, 0.3, 0.3, 0.0))
    sim.run_until(Stage.HALT, 1.0)
    assert sim.referee.state.last_event == RESTARTED


def test_frame_numbering_needs_the_new_numbering_to_count_up_for_confirm_s():
    numbering = FrameNumbering(backstep_frames=10, confirm_s=0.2)
    for k in range(100):
        assert not numbering.observe(1000 + k, 0.01 * k)
    # the same small number over and over (a latched hostile frame): never counts up
    assert not any(numbering.observe(3, 1.0 + 0.01 * k) for k in range(100))
    # a frame of the numbering followed cancels that candidate
    assert not numbering.observe(1100, 2.0)
    # a real restart: 0, 1, 2, ... confirmed at the first frame at least 0.2 s after the first
    seen = [numbering.observe(k, 3.0 + 0.01 * k) for k in range(40)]
    assert seen.index(True) == 20 and seen.count(True) == 1


def test_restart_settings_validated():
    assert RefereeConfig(restart_backstep_frames=0).validate()
    assert RefereeConfig(restart_confirm_s=0.0).validate()
    assert RefereeConfig(restart_confirm_s=float('nan')).validate()
