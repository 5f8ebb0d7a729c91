"""Referee core: goals counted once, restart sequence, half time, full time, drop ball."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_common.vocabulary import BallState, RobotPose, Side, Stage, Team
from roboroos_sim.referee import (
    Referee,
    RefereeConfig,
    WorldState,
    drop_ball_placement,
    goal_side,
    kickoff_formation,
    nearest_neutral_spot,
)

DT_S = 0.01
HALF_L = field.FIELD_LENGTH_M / 2.0


def make_config(**changes) -> RefereeConfig:
    values = dict(half_length_s=30.0, goal_pause_s=0.5, placement_s=0.5, half_time_s=1.0,
                  kickoff_timeout_s=3.0, stuck_timeout_s=5.0, drop_pause_s=0.3)
    values.update(changes)
    return RefereeConfig(**values)


def make_world(time_s, x_m=0.0, y_m=0.0, vx_mps=0.0, vy_mps=0.0, robots=()) -> WorldState:
    return WorldState(time_s, tuple(robots), BallState(x_m, y_m, vx_mps, vy_mps))


class Match:
    """Drives a referee with a synthetic ball trajectory and records what it said."""

    def __init__(self, config=None):
        self.referee = Referee(config or make_config())
        self.time_s = 0.0
        self.outputs = []
        self.ball = BallState(0.0, 0.0, 0.0, 0.0)

    def step(self, ball=None):
        if ball is not None:
            self.ball = ball
        self.time_s += DT_S
        output = self.referee.update(WorldState(self.time_s, (), self.ball))
        self.outputs.append(output)
        return output

    def run(self, duration_s, ball_at=None):
        """Step for duration_s; ball_at(t) gives the ball (None keeps it)."""
        end = self.time_s + duration_s
        while self.time_s < end - 1e-9:
            self.step(ball_at(self.time_s) if ball_at else None)
        return self.referee.state

    def run_until(self, stage, timeout_s, ball_at=None):
        end = self.time_s + timeout_s
        while self.referee.state.stage != stage:
            assert self.time_s < end, f'no {stage.name} within {timeout_s} s: {self.referee.state}'
            self.step(ball_at(self.time_s) if ball_at else None)
        return self.referee.state

    def kick_off(self):
        """Start the match (or continue) to PLAY by nudging the ball off the centre."""
        self.run_until(Stage.KICKOFF, 5.0)
        return self.run_until(Stage.PLAY, 1.0, lambda t: BallState(0.1, 0.0, 0.5, 0.0))

    def events(self):
        return [event for output in self.outputs for event in output.events]

    def placements(self):
        return [output.placement for output in self.outputs if output.placement is not None]


def rolling_into_goal(start_s, x0_m, y_m, vx_mps, stop_x_m):
    """A ball rolling along x from x0 at vx, coming to rest at stop_x (inside the goal)."""
    def ball_at(t_s):
        x = x0_m + vx_mps * (t_s - start_s)
        if (vx_mps > 0 and x >= stop_x_m) or (vx_mps < 0 and x <= stop_x_m):
            return BallState(stop_x_m, y_m, 0.0, 0.0)
        return BallState(x, y_m, vx_mps, 0.0)
    return ball_at


def started_match(config=None) -> Match:
    match = Match(config)
    match.referee.start()
    match.kick_off()
    return match


def test_pre_game_until_started():
    match = Match()
    state = match.run(2.0)
    assert state.stage == Stage.PRE_GAME
    assert match.placements() == []
    match.referee.start()
    assert match.step().state.stage == Stage.PLACEMENT


def test_match_start_places_kickoff_formation_and_ball_at_centre():
    match = Match(make_config(kickoff_first=Side.THEIRS))
    match.referee.start()
    output = match.step()
    assert output.state.stage == Stage.PLACEMENT
    assert output.state.kickoff_side == Side.THEIRS
    assert output.placement.ball_xy_m == (0.0, 0.0)
    assert len(output.placement.robots) == 10
    state = match.run_until(Stage.KICKOFF, 1.0)
    assert state.kickoff_side == Side.THEIRS and state.half == 1


def test_goal_counted_once_while_ball_rests_in_goal():
    match = started_match()
    start = match.time_s
    # rolls in at +x (our goal) and rests inside the goal box for 10 s
    match.run(10.0, rolling_into_goal(start, 0.5, 0.05, 1.0, HALF_L + 0.1))
    assert match.referee.state.score_ours == 1
    assert match.referee.state.score_theirs == 0
    assert sum(event.startswith('goal') for event in match.events()) == 1


def test_ball_on_the_line_is_no_goal():
    match = started_match()
    on_line_x = HALF_L + field.BALL_RADIUS_M * 0.5   # centre past the line, ball not fully
    match.run(3.0, lambda t: BallState(on_line_x, 0.0, 0.0, 0.0))
    assert match.referee.state.score_ours == 0
    assert match.referee.state.stage == Stage.PLAY


def test_ball_past_line_outside_posts_is_no_goal():
    assert goal_side(BallState(HALF_L + 0.05, field.GOAL_WIDTH_M / 2.0 + 0.01)) == Side.NONE
    assert goal_side(BallState(HALF_L + 0.05, field.GOAL_WIDTH_M / 2.0 - 0.01)) == Side.OURS
    assert goal_side(BallState(-HALF_L - 0.05, 0.0)) == Side.THEIRS


def test_one_frame_glitch_into_goal_is_debounced():
    match = started_match(make_config(goal_debounce_s=0.05))
    match.step(BallState(HALF_L + 0.1, 0.0))     # one 10 ms sample in the goal
    match.run(1.0, lambda t: BallState(0.5, 0.0, 0.3, 0.0))
    assert match.referee.state.score_ours == 0


def test_restart_sequence_after_goal_kickoff_to_side_that_conceded():
    config = make_config()
    match = started_match(config)
    start = match.time_s
    match.run_until(Stage.HALT, 5.0, rolling_into_goal(start, -0.5, 0.0, -1.0, -HALF_L - 0.1))
    halted = match.referee.state
    assert halted.score_theirs == 1 and halted.last_event.startswith('goal theirs')
    t_halt = match.time_s
    state = match.run_until(Stage.PLACEMENT, 2.0)
    assert match.time_s - t_halt == pytest.approx(config.goal_pause_s, abs=2 * DT_S)
    assert state.kickoff_side == Side.OURS   # we conceded, we kick off
    placement = match.placements()[-1]
    assert placement.ball_xy_m == (0.0, 0.0)
    ours = {p.robot_id: p for p in placement.robots if p.team == Team.OURS}
    assert ours[1].x_m < 0.0 and abs(ours[1].x_m) < 0.15 and abs(ours[1].y_m) < 0.01
    # the sim puts the ball back at the centre; the ball leaving the goal re-arms the detector
    match.ball = BallState(0.0, 0.0)
    state = match.run_until(Stage.KICKOFF, 2.0)
    assert state.kickoff_side == Side.OURS
    state = match.run(1.0)
    assert state.stage == Stage.KICKOFF       # nobody kicked yet
    state = match.run_until(Stage.PLAY, 1.0, lambda t: BallState(0.08, 0.0, 0.4, 0.0))
    assert state.last_event == 'kickoff taken' and state.kickoff_side == Side.NONE


def test_failed_placement_ball_left_in_goal_never_counts_twice():
    match = started_match()
    start = match.time_s
    match.run(15.0, rolling_into_goal(start, 0.5, 0.0, 1.0, HALF_L + 0.1))
    # the ball was never moved: the kickoff times out into PLAY with the ball still in the goal
    assert match.referee.state.score_ours == 1


def test_kickoff_timeout_starts_play():
    config = make_config(kickoff_timeout_s=2.0)
    match = Match(config)
    match.referee.start()
    match.run_until(Stage.KICKOFF, 2.0)
    t0 = match.time_s
    state = match.run_until(Stage.PLAY, 5.0)
    assert match.time_s - t0 == pytest.approx(2.0, abs=2 * DT_S)
    assert state.last_event == 'kickoff timeout'


def test_clock_runs_only_in_play():
    match = Match(make_config(half_length_s=30.0))
    match.referee.start()
    match.run_until(Stage.KICKOFF, 2.0)
    assert match.referee.state.time_left_s == 30.0
    match.kick_off()
    state = match.run(4.0, lambda t: BallState(0.2, 0.1 * math.sin(t), 0.0, 0.1 * math.cos(t)))
    assert state.time_left_s == pytest.approx(26.0, abs=2 * DT_S)


def test_half_time_then_second_half_kickoff_by_other_side_then_full_time():
    config = make_config(half_length_s=5.0, kickoff_first=Side.OURS)
    match = started_match(config)
    moving = lambda t: BallState(0.3 * math.cos(t), 0.3 * math.sin(t), 0.3, 0.3)  # noqa: E731
    state = match.run_until(Stage.HALF_TIME, 6.0, moving)
    assert state.half == 1 and state.time_left_s == 0.0
    state = match.run_until(Stage.PLACEMENT, 2.0)
    assert state.half == 2 and state.kickoff_side == Side.THEIRS
    assert state.time_left_s == 5.0
    match.ball = BallState(0.0, 0.0)
    match.kick_off()
    state = match.run_until(Stage.FULL_TIME, 6.0, moving)
    assert state.half == 2
    state = match.run(5.0, rolling_into_goal(match.time_s, 0.5, 0.0, 1.0, HALF_L + 0.1))
    assert state.stage == Stage.FULL_TIME and state.score_ours == 0   # no goals after the end


def test_single_half_match_ends_without_half_time():
    match = started_match(make_config(half_length_s=2.0, halves=1))
    match.run_until(Stage.FULL_TIME, 3.0, lambda t: BallState(0.0, 0.0, 0.5, 0.0))
    assert Stage.HALF_TIME not in {output.state.stage for output in match.outputs}


def test_drop_ball_when_stuck_at_nearest_neutral_spot_then_play():
    config = make_config(stuck_timeout_s=5.0)
    match = started_match(config)
    stuck = BallState(1.2, -0.7, 0.0, 0.0)   # in a corner at +x, -y
    t0 = match.time_s
    match.run_until(Stage.HALT, 10.0, lambda t: stuck)
    assert match.time_s - t0 == pytest.approx(5.0, abs=3 * DT_S)
    assert match.referee.state.last_event == 'ball stuck'
    state = match.run_until(Stage.PLACEMENT, 2.0)
    placement = match.placements()[-1]
    assert placement.ball_xy_m == pytest.approx((HALF_L / 2.0, -field.FIELD_WIDTH_M / 4.0))
    assert state.kickoff_side == Side.NONE
    match.ball = BallState(*placement.ball_xy_m)
    state = match.run_until(Stage.PLAY, 2.0)
    assert state.score_ours == state.score_theirs == 0


def test_slowly_moving_ball_is_not_stuck():
    match = started_match(make_config(stuck_timeout_s=2.0))
    state = match.run(10.0, lambda t: BallState(0.1 * t % 1.0, 0.0, 0.1, 0.0))
    assert state.stage == Stage.PLAY
    assert 'ball stuck' not in match.events()


def test_kickoff_formation_own_half_keepers_in_goal_and_clear_of_ball():
    for kicking in (Side.OURS, Side.THEIRS):
        poses = kickoff_formation(kicking)
        assert len({(p.team, p.robot_id) for p in poses}) == 10
        for pose in poses:
            assert field.in_field(pose.x_m, pose.y_m, margin_m=0.05)
            own_half = pose.x_m < 0.0 if pose.team == Team.OURS else pose.x_m > 0.0
            assert own_half, pose
            if pose.robot_id == field.GOALKEEPER_ID:
                assert field.in_defence_area(pose.x_m, pose.y_m, ours=pose.team == Team.OURS)
                assert field.in_goal_mouth_y(pose.y_m)
            distance = math.hypot(pose.x_m, pose.y_m)
            kicker = (pose.team == Team.OURS) == (kicking == Side.OURS) and pose.robot_id == 1
            if not kicker:
                assert distance >= 0.25, pose
            assert distance > field.BALL_RADIUS_M + field.ROBOT_LENGTH_M / 2.0


def test_robots_placed_apart():
    poses = kickoff_formation(Side.OURS)
    for i, a in enumerate(poses):
        for b in poses[i + 1:]:
            assert math.hypot(a.x_m - b.x_m, a.y_m - b.y_m) > field.ROBOT_LENGTH_M


def test_drop_ball_placement_clears_robots():
    rng = np.random.default_rng(3)
    for _ in range(50):
        ball = BallState(rng.uniform(-1.3, 1.3), rng.uniform(-0.7, 0.7))
        robots = tuple(RobotPose(team, i, float(ball.x_m + rng.normal(0, 0.1)),
                                 float(ball.y_m + rng.normal(0, 0.1)), 0.0)
                       for team in (Team.OURS, Team.THEIRS) for i in range(5))
        placement = drop_ball_placement(make_world(0.0, ball.x_m, ball.y_m, robots=robots), 0.2)
        spot = nearest_neutral_spot(ball.x_m, ball.y_m)
        assert placement.ball_xy_m == spot
        moved = {(p.team, p.robot_id): p for p in placement.robots}
        for robot in robots:
            final = moved.get((robot.team, robot.robot_id), robot)
            assert math.hypot(final.x_m - spot[0], final.y_m - spot[1]) >= 0.2 - 1e-9


def test_invalid_config_rejected():
    assert RefereeConfig(half_length_s=0.0).validate()
    assert RefereeConfig(halves=0).validate()
    assert RefereeConfig(stuck_timeout_s=float('nan')).validate()
    assert RefereeConfig().validate() == []
    with pytest.raises(ValueError, match='half_length_s'):
        Referee(RefereeConfig(half_length_s=-1.0))
