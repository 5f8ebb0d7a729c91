"""MAPS planner: kicker choice, GOTO constraints, one kicker, referee stages, keeper, kicks."""
import math

import numpy as np
import pytest

from roboroos_common import field
from roboroos_common.vocabulary import CommandKind, Side, Stage
from roboroos_maps import potential_field
from roboroos_maps.planner import (
    PASSES_ROBOT_M,
    Planner,
    PlannerConfig,
    RefereeView,
    keeper_point,
    time_to_kick_zone,
)
from roboroos_maps.world import TrackedRobot, WorldState, make_world

PLAY = RefereeView(Stage.PLAY)
HALF_L = field.FIELD_LENGTH_M / 2.0
HALF_W = field.FIELD_WIDTH_M / 2.0


def random_world(rng: np.random.Generator) -> WorldState:
    """Ten robots and a ball at seeded random places outside the defence areas, keeper in ours."""
    def robot_xy():
        while True:
            x = rng.uniform(-HALF_L + 0.08, HALF_L - 0.08)
            y = rng.uniform(-HALF_W + 0.08, HALF_W - 0.08)
            if not field.in_defence_area(x, y) and not field.in_defence_area(x, y, ours=False):
                return x, y

    ours = [(-HALF_L + 0.08, rng.uniform(-0.2, 0.2), 0.0)]
    ours += [(*robot_xy(), rng.uniform(-math.pi, math.pi)) for _ in range(4)]
    theirs = [(*robot_xy(), rng.uniform(-math.pi, math.pi)) for _ in range(5)]
    return make_world(ours=ours, theirs=theirs, ball=robot_xy())


def kinds(plan):
    return [c.kind for c in plan.commands]


def kickers(plan):
    return [c.robot_id for c in plan.commands if c.kind in (CommandKind.KICK, CommandKind.KICKOFF)]


def test_kicker_is_the_robot_behind_the_ball_not_the_nearest_one_in_front():
    # Ball at (0.3, 0); robot 1 is 0.15 m in front of it (wrong side), robot 2 0.25 m behind it
    # facing the goal. Robot 2 can be in the kick zone first.
    world = make_world(ours=[(-1.3, 0.0, 0.0), (0.45, 0.0, math.pi), (0.05, 0.0, 0.0),
                             (-0.8, 0.5, 0.0), (-0.8, -0.5, 0.0)], ball=(0.3, 0.0))
    plan = Planner().plan(world, PLAY)
    assert plan.kicker_id == 2
    assert kickers(plan) == [2]


def test_kicker_is_the_argmin_of_time_to_kick_zone_over_random_worlds():
    rng = np.random.default_rng(7)
    for _ in range(60):
        world = random_world(rng)
        plan = Planner().plan(world, PLAY)
        ball = (world.ball.x_m, world.ball.y_m)
        shot = Planner()._shot_target(ball, np.array([(r.x_m, r.y_m) for r in world.theirs]))[0]
        direction = math.atan2(shot[1] - ball[1], shot[0] - ball[0])
        times = {r.robot_id: time_to_kick_zone(r, ball, direction, PlannerConfig())
                 for r in world.ours[1:]}
        assert plan.kicker_id == min(times, key=lambda i: (times[i], i))


def test_facing_the_ball_beats_facing_away_at_equal_distance():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.4, 0.3, -0.5), (-0.4, -0.3, 2.6),
                             None, None], ball=(0.0, 0.0))
    assert Planner().plan(world, PLAY).kicker_id == 1


def test_exactly_one_kicker_when_two_robots_are_mirror_images():
    # Robots 1 and 2 mirrored about the ball-goal line: identical times; lowest id kicks.
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.3, 0.2, -0.3), (-0.3, -0.2, 0.3),
                             (-0.9, 0.5, 0.0), None], ball=(0.0, 0.0))
    config = PlannerConfig()
    ball = (0.0, 0.0)
    assert time_to_kick_zone(world.ours[1], ball, 0.0, config) == pytest.approx(
        time_to_kick_zone(world.ours[2], ball, 0.0, config))
    plan = Planner().plan(world, PLAY)
    assert kickers(plan) == [1]


def test_exactly_one_kicker_when_two_robots_share_a_pose():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.3, 0.1, 0.0), (-0.3, 0.1, 0.0),
                             (-0.9, 0.5, 0.0), (0.5, -0.4, 1.0)], ball=(0.0, 0.1))
    plan = Planner().plan(world, PLAY)
    assert kickers(plan) == [1]


def test_never_more_than_one_kicker_and_always_one_in_play_over_random_worlds():
    rng = np.random.default_rng(11)
    planner = Planner()
    for _ in range(200):
        plan = planner.plan(random_world(rng), PLAY)
        assert len(kickers(plan)) == 1
        assert plan.kicker_id in (1, 2, 3, 4)


def test_goto_targets_inside_field_outside_defence_area_and_unoccupied():
    rng = np.random.default_rng(3)
    planner = Planner()
    for referee in (PLAY, RefereeView(Stage.KICKOFF, Side.OURS),
                    RefereeView(Stage.KICKOFF, Side.THEIRS)):
        for _ in range(80):
            world = random_world(rng)
            plan = planner.plan(world, referee)
            targets = []
            for command in plan.commands[1:]:
                if command.kind != CommandKind.GOTO:
                    continue
                col, row = int(command.x), int(command.y)
                assert 0 <= col < field.GRID_COLS and 0 <= row < field.GRID_ROWS
                x, y = field.cell_centre(field.Cell(col, row))
                assert not field.in_defence_area(x, y, ours=True)
                for other in world.ours + world.theirs:
                    if other.team == 0 and other.robot_id == command.robot_id:
                        continue
                    other_cell = field.world_to_cell(other.x_m, other.y_m)
                    assert (other_cell.col, other_cell.row) != (col, row)
                targets.append((col, row))
            assert len(targets) == len(set(targets)), 'two robots sent to one cell'


def test_ball_in_our_defence_area_keeper_kicks_field_robots_stay_out():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-1.0, 0.05, math.pi), (-0.5, 0.3, 0.0),
                             (0.0, -0.3, 0.0), (0.4, 0.2, 0.0)], ball=(-1.25, 0.05))
    plan = Planner().plan(world, PLAY)
    assert plan.kicker_id == 0
    assert plan.commands[0].kind == CommandKind.KICK
    for command in plan.commands[1:]:
        assert command.kind == CommandKind.GOTO
        assert not field.in_defence_area(*field.cell_centre(field.Cell(int(command.x),
                                                                       int(command.y))))


@pytest.mark.parametrize('ball', [(0.0, 0.0), (-0.5, 0.6), (-1.0, -0.7), (1.2, 0.3)])
def test_keeper_goto_cell_holds_a_point_on_the_goal_ball_segment(ball):
    world = make_world(ours=[(-1.3, 0.0, 0.0), (0.6, 0.5, 0.0), None, None, None], ball=ball)
    command = Planner().plan(world, PLAY).commands[0]
    assert command.kind == CommandKind.GOTO
    x, y = keeper_point(ball, PlannerConfig())
    cell = field.world_to_cell(x, y)
    assert (int(command.x), int(command.y)) == (cell.col, cell.row)
    assert abs(y) <= field.GOAL_WIDTH_M / 2.0
    goal_x = -HALF_L
    if abs(y) < field.GOAL_WIDTH_M / 2.0:   # not clamped: exactly on the goal-ball segment
        cross = (x - goal_x) * ball[1] - y * (ball[0] - goal_x)
        assert abs(cross) < 1e-9
    assert math.hypot(x - goal_x, y) <= PlannerConfig().keeper_standoff_m + 1e-9


def test_referee_sequence_halt_kickoff_play():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.3, 0.05, 0.0), (-0.6, 0.4, 0.0),
                             (-0.6, -0.4, 0.0), (-0.9, 0.0, 0.0)],
                       theirs=[(0.4, 0.0, math.pi), (0.6, 0.3, math.pi), (0.6, -0.3, math.pi),
                               (1.0, 0.0, math.pi), (1.3, 0.0, math.pi)], ball=(0.0, 0.0))
    config = PlannerConfig(kickoff_angle_rad=0.3)
    planner = Planner(config)
    for stage in (Stage.PRE_GAME, Stage.HALT, Stage.PLACEMENT):
        plan = planner.plan(world, RefereeView(stage, Side.OURS))
        assert kinds(plan) == [CommandKind.HALT] * 5
        assert plan.kicker_id is None
    plan = planner.plan(world, RefereeView(Stage.KICKOFF, Side.OURS))
    assert kickers(plan) == [1]
    assert plan.commands[1].x == pytest.approx(0.3)
    for command in plan.commands[2:]:
        assert command.kind == CommandKind.GOTO
        x, y = field.cell_centre(field.Cell(int(command.x), int(command.y)))
        assert x < 0.0 and math.hypot(x, y) > config.centre_circle_radius_m
    plan = planner.plan(world, PLAY)
    assert len(kickers(plan)) == 1
    assert plan.commands[plan.kicker_id].kind == CommandKind.KICK
    assert sum(k == CommandKind.GOTO for k in kinds(plan)) == 4
    for stage in (Stage.HALF_TIME, Stage.FULL_TIME):
        assert kinds(planner.plan(world, RefereeView(stage))) == [CommandKind.HALT] * 5


def test_their_kickoff_everyone_in_our_half_outside_the_circle_nobody_kicks():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (0.2, 0.1, 0.0), (0.5, 0.4, 0.0),
                             (-0.1, -0.1, 0.0), (0.8, -0.5, 0.0)], ball=(0.0, 0.0))
    config = PlannerConfig()
    plan = Planner(config).plan(world, RefereeView(Stage.KICKOFF, Side.THEIRS))
    assert kickers(plan) == []
    for command in plan.commands[1:]:
        assert command.kind == CommandKind.GOTO
        x, y = field.cell_centre(field.Cell(int(command.x), int(command.y)))
        assert x < 0.0 and math.hypot(x, y) > config.centre_circle_radius_m


def test_robots_without_a_valid_pose_halt():
    config = PlannerConfig(stale_timeout_s=0.5)
    world = make_world(ours=[(-1.3, 0.0, 0.0), None, (-0.3, 0.2, 0.0), (0.2, -0.4, 0.0),
                             (0.5, 0.5, 0.0)], ball=(0.0, 0.0))
    stale = world.ours[3]
    ours = list(world.ours)
    ours[3] = TrackedRobot(stale.team, 3, stale.x_m, stale.y_m, stale.heading_rad, age_s=0.8)
    world = WorldState(world.stamp_s, world.frame_number, tuple(ours), world.theirs, world.ball)
    plan = Planner(config).plan(world, PLAY)
    assert plan.commands[1].kind == CommandKind.HALT
    assert plan.commands[3].kind == CommandKind.HALT
    assert plan.kicker_id in (2, 4)


def test_no_ball_field_robots_halt_keeper_guards_the_goal():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.3, 0.2, 0.0), None, None, None])
    plan = Planner().plan(world, PLAY)
    assert plan.commands[0].kind == CommandKind.GOTO
    assert plan.commands[1].kind == CommandKind.HALT
    assert plan.kicker_id is None


def test_shot_aims_at_the_open_part_of_the_goal():
    planner = Planner()
    open_goal = make_world(ours=[(-1.3, 0.0, 0.0), (0.5, 0.0, 0.0), None, None, None],
                           ball=(0.6, 0.0))
    target = planner.plan(open_goal, PLAY).kick_target_xy
    assert target[0] == pytest.approx(HALF_L)
    assert abs(target[1]) < field.GOAL_WIDTH_M / 2.0
    # A defender in front of the upper half of the goal: the shot goes to the lower half.
    blocked = make_world(ours=[(-1.3, 0.0, 0.0), (0.5, 0.0, 0.0), None, None, None],
                         theirs=[(1.2, 0.1, math.pi)], ball=(0.6, 0.0))
    target = Planner().plan(blocked, PLAY).kick_target_xy
    assert target[0] == pytest.approx(HALF_L)
    assert -field.GOAL_WIDTH_M / 2.0 < target[1] < -0.05


def test_blocked_shot_becomes_a_pass_to_an_open_forward_teammate():
    # Their goal mouth is walled off by three defenders; robot 3 is open up the left wing.
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.1, 0.0, 0.0), (-0.6, -0.4, 0.0),
                             (0.7, 0.55, 0.0), None],
                       theirs=[(1.25, -0.15, math.pi), (1.25, 0.0, math.pi),
                               (1.25, 0.15, math.pi)], ball=(0.0, 0.0))
    plan = Planner().plan(world, PLAY)
    assert plan.kicker_id == 1
    assert plan.kick_target_xy == pytest.approx((0.7, 0.55))


def test_kicker_hysteresis_keeps_the_role_until_another_is_clearly_faster():
    config = PlannerConfig(kicker_hysteresis_s=0.15)
    planner = Planner(config)
    first = make_world(ours=[(-1.3, 0.0, 0.0), (-0.3, 0.0, 0.0), (-0.35, 0.3, 0.0), None, None],
                       ball=(0.0, 0.0))
    assert planner.plan(first, PLAY).kicker_id == 1
    # Robot 2 now slightly faster than robot 1: robot 1 keeps the ball.
    close = make_world(ours=[(-1.3, 0.0, 0.0), (-0.36, 0.05, 0.0), (-0.3, 0.05, 0.0), None, None],
                       ball=(0.0, 0.0))
    assert planner.plan(close, PLAY).kicker_id == 1
    # Robot 1 far away: robot 2 takes over.
    far = make_world(ours=[(-1.3, 0.0, 0.0), (-1.0, 0.6, math.pi), (-0.3, 0.05, 0.0), None, None],
                     ball=(0.0, 0.0))
    assert planner.plan(far, PLAY).kicker_id == 2


def test_planner_is_deterministic():
    rng = np.random.default_rng(5)
    worlds = [random_world(rng) for _ in range(20)]
    first = [Planner().plan(w, PLAY) for w in worlds]
    second = [Planner().plan(w, PLAY) for w in worlds]
    assert first == second


def test_teammate_spacing_spreads_the_support_players():
    # Four field robots bunched together: their targets end up apart from each other.
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.2, 0.0, 0.0), (-0.25, 0.1, 0.0),
                             (-0.25, -0.1, 0.0), (-0.3, 0.0, 0.0)], ball=(0.1, 0.0))
    plan = Planner().plan(world, PLAY)
    centres = [field.cell_centre(field.Cell(int(c.x), int(c.y))) for c in plan.commands[1:]
               if c.kind == CommandKind.GOTO]
    assert len(centres) == 3
    gaps = [math.dist(a, b) for i, a in enumerate(centres) for b in centres[i + 1:]]
    assert min(gaps) > 0.15


def test_occupancy_scaling_range_and_forbidden():
    values = np.array([[1.0, 2.0], [3.0, np.inf]])
    forbidden = np.array([[False, True], [False, False]])
    scaled = potential_field.scale_to_occupancy(values, forbidden)
    assert scaled.tolist() == [[0, 100], [100, 100]]
    assert potential_field.scale_to_occupancy(np.array([[1.0, 3.0, 2.0]])).tolist() == [[0, 100,
                                                                                         50]]


def test_open_for_pass_term_penalises_points_behind_an_opponent():
    config = potential_field.FieldConfig()
    ball = (0.0, 0.0)
    opponent = [(0.3, 0.0)]
    behind = potential_field.evaluate(np.array([[0.6, 0.0]]), ball, opponent, [], config)
    beside = potential_field.evaluate(np.array([[0.6, 0.3]]), ball, opponent, [], config)
    no_opponent = potential_field.evaluate(np.array([[0.6, 0.0], [0.6, 0.3]]), ball, [], [],
                                           config)
    # Relative to the same two points without the opponent, the blocked one got worse.
    assert behind[0] - no_opponent[0] > beside[0] - no_opponent[1] + 0.1


def test_a_defender_emerges_between_ball_and_goal_when_the_ball_is_in_our_half():
    theirs = [(-0.4, 0.1, 3.0), (-0.7, -0.3, 3.0), (0.3, 0.5, 3.0), (0.9, 0.0, 3.0),
              (1.3, 0.0, 3.0)]
    world = make_world(ours=[(-1.3, 0.0, 0.0), (-0.2, 0.3, 0.0), (0.3, -0.3, 0.0),
                             (0.6, 0.4, 0.0), (-0.6, 0.0, 0.0)], theirs=theirs,
                       ball=(-0.6, 0.35))
    plan = Planner().plan(world, PLAY)
    ball = np.array([-0.6, 0.35])
    goal = np.array(potential_field.OUR_GOAL_XY)
    gaps = []
    for command in plan.commands[1:]:
        if command.kind == CommandKind.GOTO:
            centre = np.array(field.cell_centre(field.Cell(int(command.x), int(command.y))))
            if centre[0] < ball[0]:
                gaps.append(float(potential_field.segment_distance(centre, goal, ball)))
    assert gaps and min(gaps) < 0.15, 'no field robot covers the ball-goal line'


TURNING = PlannerConfig(kick_turn_max_rad=math.pi / 2.0)


def _line_clearance(ball_xy, target_xy, opponent_xy, length_m):
    angle = math.atan2(target_xy[1] - ball_xy[1], target_xy[0] - ball_xy[0])
    end = np.array([[ball_xy[0] + length_m * math.cos(angle),
                     ball_xy[1] + length_m * math.sin(angle)]])
    return float(potential_field.segment_distance(np.array(opponent_xy), np.array(ball_xy),
                                                  end)[0])


def test_a_ball_pinned_by_a_defender_is_kicked_past_it_not_into_it():
    # Their defender stands on the ball's goal line just in front of it; nobody to pass to.
    ours = [(-1.3, 0.0, 0.0), (0.88, 0.15, 0.0), None, None, None]
    theirs = [(1.28, 0.1, math.pi / 2.0), (1.12, 0.13, math.pi)]
    ball = (1.0, 0.15)
    paper = Planner().plan(make_world(ours=ours, theirs=theirs, ball=ball), PLAY)
    assert paper.kick_target_xy[0] == pytest.approx(HALF_L)       # 1998: shoots anyway
    plan = Planner(TURNING).plan(make_world(ours=ours, theirs=theirs, ball=ball), PLAY)
    assert plan.kicker_id == 1
    target = plan.kick_target_xy
    for opponent in theirs:
        assert _line_clearance(ball, target, opponent[:2], TURNING.dribble_length_m) \
            >= PASSES_ROBOT_M
    turn = math.atan2(target[1] - ball[1], target[0] - ball[0]) \
        - math.atan2(paper.kick_target_xy[1] - ball[1], paper.kick_target_xy[0] - ball[0])
    assert abs(field.wrap_angle(turn)) <= TURNING.kick_turn_max_rad + 1e-9
    assert field.in_field(*target)


def test_a_ball_on_the_end_wall_beside_their_goal_is_kicked_where_a_robot_fits_behind_it():
    ours = [(-1.3, 0.0, 0.0), (1.28, 0.5, -math.pi / 2.0), None, None, None]
    ball = (1.34, 0.32)
    plan = Planner(TURNING).plan(make_world(ours=ours, theirs=[(1.28, 0.0, math.pi / 2.0)],
                                            ball=ball), PLAY)
    target = plan.kick_target_xy
    angle = math.atan2(target[1] - ball[1], target[0] - ball[0])
    for back_m in (TURNING.kick_run_up_m, field.ROBOT_LENGTH_M / 2.0 + field.BALL_RADIUS_M):
        assert field.in_field(ball[0] - back_m * math.cos(angle),
                              ball[1] - back_m * math.sin(angle), field.ROBOT_WIDTH_M / 2.0)


def test_an_open_playable_shot_is_not_turned():
    world = make_world(ours=[(-1.3, 0.0, 0.0), (0.5, 0.0, 0.0), None, None, None],
                       ball=(0.6, 0.0))
    assert Planner(TURNING).plan(world, PLAY).kick_target_xy == \
        Planner().plan(world, PLAY).kick_target_xy


@pytest.mark.parametrize('name, value', [('kick_turn_max_rad', -0.1), ('kick_turn_max_rad', 4.0),
                                         ('kick_turn_step_rad', 0.0), ('kick_run_up_m', -0.1),
                                         ('dribble_length_m', 0.0)])
def test_turned_kick_settings_are_checked_naming_the_field(name, value):
    errors = PlannerConfig(**{name: value}).validate()
    assert errors and all(name in error for error in errors)
