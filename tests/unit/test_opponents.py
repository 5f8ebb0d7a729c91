"""Opponent strategies and their controller, closed over a small kinematic model of the robots.

The model: each wheel's speed follows, with a 50 ms first-order lag, the speed the motor model
settles at for its PWM (top speed * (pwm - d) / (1 - d) above the drag deadband d, the inverse
of the controller's feed-forward); the body integrates unicycle kinematics; the ball is pushed
along by a robot whose front touches it. Enough to check decisions, not the physics.
"""
import math
from dataclasses import replace

import numpy as np
import pytest

from roboroos_common import field, robot_hardware
from roboroos_common.vocabulary import BallState, RobotPose, Side, Stage, Team
from roboroos_sim.opponents import (
    ChaserStrategy,
    ControllerConfig,
    DiffDriveController,
    OpponentTeam,
    StrategyConfig,
    Target,
    UnknownStrategyError,
    WanderStrategy,
    make_strategy,
    settled_response,
)
from roboroos_sim.referee import RefereeState, WorldState

DT_S = 0.01
LAG_S = 0.05
HALF_L = field.FIELD_LENGTH_M / 2.0
HALF_W = field.FIELD_WIDTH_M / 2.0


def make_pose(robot_id, x_m, y_m, heading_rad=math.pi, team=Team.THEIRS):
    return RobotPose(team, robot_id, x_m, y_m, heading_rad)


def settled_speed_mps(robot_id, pwm):
    return settled_response(robot_id).settled_speed_mps(pwm)


class KinematicField:
    """Their five robots (and optionally ours, static) under PWM, and a pushable ball."""

    def __init__(self, poses, ball=(0.0, 0.0), ours=()):
        self.poses = {p.robot_id: p for p in poses}
        self.wheels = {p.robot_id: (0.0, 0.0) for p in poses}   # (v, omega)
        self.ours = tuple(ours)
        self.ball = BallState(*ball)
        self.time_s = 0.0

    def world(self):
        return WorldState(self.time_s, tuple(self.poses.values()) + self.ours, self.ball)

    def apply(self, commands, dt_s=DT_S):
        gain = dt_s / (LAG_S + dt_s)
        for robot_id, pwm in commands.items():
            model = settled_response(robot_id)
            v_now, omega_now = self.wheels[robot_id]
            v_settled = model.settled_speed_mps((pwm.left + pwm.right) / 2.0)
            omega_settled = model.settled_turn_radps((pwm.right - pwm.left) / 2.0, v_now)
            v = v_now + gain * (v_settled - v_now)
            omega = omega_now + gain * (omega_settled - omega_now)
            self.wheels[robot_id] = (v, omega)
            pose = self.poses[robot_id]
            heading = field.wrap_angle(pose.heading_rad + omega * dt_s)
            self.poses[robot_id] = replace(
                pose, x_m=pose.x_m + v * math.cos(heading) * dt_s,
                y_m=pose.y_m + v * math.sin(heading) * dt_s, heading_rad=heading)
            self._push_ball(self.poses[robot_id], v)
        self.time_s += dt_s

    def _push_ball(self, pose, v_mps):
        # a robot driving forward carries the ball in front of it; otherwise the ball rests
        fx, fy = math.cos(pose.heading_rad), math.sin(pose.heading_rad)
        rx, ry = self.ball.x_m - pose.x_m, self.ball.y_m - pose.y_m
        along, lateral = rx * fx + ry * fy, -rx * fy + ry * fx
        reach = field.ROBOT_LENGTH_M / 2.0 + field.BALL_RADIUS_M
        if v_mps > 0.0 and 0.0 < along < reach and abs(lateral) < field.ROBOT_WIDTH_M / 2.0:
            self.ball = BallState(pose.x_m + fx * reach - fy * lateral,
                                  pose.y_m + fy * reach + fx * lateral, fx * v_mps, fy * v_mps)
        elif self.ball.vx_mps or self.ball.vy_mps:
            self.ball = BallState(self.ball.x_m, self.ball.y_m)

    def run(self, team, duration_s, referee=None, record=None):
        for _ in range(round(duration_s / DT_S)):
            commands = team.step(self.world(), referee, DT_S)
            if record is not None:
                record.append((self.world(), commands))
            self.apply(commands)


def spread_poses():
    return [make_pose(0, HALF_L - 0.1, 0.0, math.pi / 2.0), make_pose(1, 0.3, 0.3),
            make_pose(2, 0.3, -0.3), make_pose(3, 0.8, 0.4), make_pose(4, 0.8, -0.4)]


def make_team(name, **changes):
    return OpponentTeam(make_strategy(name, StrategyConfig(**changes)), ControllerConfig())


# --- controller ---------------------------------------------------------------------------------

@pytest.mark.parametrize('goal', [(0.5, 0.3, 0.0), (-0.4, -0.2, math.pi / 2.0),
                                  (0.0, 0.0, -math.pi)])
def test_controller_reaches_pose_and_stops(goal):
    controller = DiffDriveController(ControllerConfig(), settled_response(1))
    sim = KinematicField([make_pose(1, 0.0, 0.0, 0.0)])
    sim.poses[1] = make_pose(1, 0.0, -0.3, 0.3)
    target = Target(*goal, speed_mps=1.0)
    for _ in range(600):
        sim.apply({1: controller.step(sim.poses[1], target, DT_S)})
    pose = sim.poses[1]
    assert math.hypot(pose.x_m - goal[0], pose.y_m - goal[1]) < 0.03
    assert abs(field.wrap_angle(pose.heading_rad - goal[2])) < 0.12
    assert max(abs(s) for s in sim.wheels[1]) < 0.02


def test_controller_feed_forward_pwm_matches_cruise_speed():
    controller = DiffDriveController(ControllerConfig(), settled_response(2))
    pose = make_pose(2, 0.0, 0.0, 0.0)
    target = Target(10.0, 0.0, None, 1.0)   # far ahead, straight
    for _ in range(200):
        pwm = controller.step(pose, target, DT_S)
    assert settled_speed_mps(2, pwm.left) == pytest.approx(1.0)
    deadband = settled_response(2).deadband_ratio
    assert pwm.left == pytest.approx(
        deadband + (1.0 - deadband) / robot_hardware.FIELD_TOP_SPEED_MPS)
    assert pwm.right == pytest.approx(pwm.left)


def test_controller_ramps_no_faster_than_accel_limit():
    config = ControllerConfig(accel_mps2=3.0)
    controller = DiffDriveController(config, settled_response(2))
    pose = make_pose(2, 0.0, 0.0, 0.0)
    speeds = []
    for _ in range(5):
        pwm = controller.step(pose, Target(10.0, 0.0, None, 3.0), 0.01)
        speeds.append(settled_speed_mps(2, pwm.left))
    assert speeds == pytest.approx([0.03, 0.06, 0.09, 0.12, 0.15])


def test_controller_drives_backwards_to_a_point_behind():
    controller = DiffDriveController(ControllerConfig(), settled_response(0))
    pose = make_pose(0, 1.2, 0.0, math.pi / 2.0)
    for _ in range(20):
        pwm = controller.step(pose, Target(1.2, -0.2, math.pi / 2.0, 1.0), DT_S)
    assert pwm.left < 0.0 and pwm.right < 0.0   # backs down the goal line, no turn round


# --- static -------------------------------------------------------------------------------------

def test_static_robots_drive_to_their_poses_and_hold():
    config = StrategyConfig()
    team = OpponentTeam(make_strategy('static', config), ControllerConfig())
    sim = KinematicField(spread_poses(), ball=(-0.8, 0.5))
    sim.run(team, 8.0)
    for i in range(field.TEAM_SIZE):
        x, y, heading = config.static_poses[3 * i:3 * i + 3]
        pose = sim.poses[i]
        assert math.hypot(pose.x_m - x, pose.y_m - y) < 0.05, (i, pose)
        assert abs(field.wrap_angle(pose.heading_rad - heading)) < 0.15, (i, pose)
    held = {i: sim.poses[i] for i in sim.poses}
    record = []
    sim.run(team, 2.0, record=record)
    assert all(pwm.left == 0.0 and pwm.right == 0.0 for pwm in record[-1][1].values())
    for i, pose in held.items():
        assert math.hypot(sim.poses[i].x_m - pose.x_m, sim.poses[i].y_m - pose.y_m) < 0.01


def test_static_robot_pushed_away_returns():
    config = StrategyConfig()
    team = OpponentTeam(make_strategy('static', config), ControllerConfig())
    sim = KinematicField(spread_poses())
    sim.run(team, 8.0)
    sim.poses[3] = replace(sim.poses[3], x_m=sim.poses[3].x_m + 0.2)
    sim.run(team, 4.0)
    assert math.hypot(sim.poses[3].x_m - config.static_poses[9],
                      sim.poses[3].y_m - config.static_poses[10]) < 0.06


# --- wander -------------------------------------------------------------------------------------

def wander_trajectory(seed, duration_s=40.0):
    team = make_team('wander', seed=seed)
    sim = KinematicField(spread_poses())
    track = []
    for _ in range(round(duration_s / DT_S)):
        sim.apply(team.step(sim.world(), None, DT_S))
        track.append(np.array([[p.x_m, p.y_m] for p in sim.poses.values()]))
    return np.array(track)


def test_wander_is_deterministic_for_a_seed_and_differs_between_seeds():
    first, again, other = wander_trajectory(7), wander_trajectory(7), wander_trajectory(8)
    assert np.array_equal(first, again)
    assert np.max(np.abs(first - other)) > 0.3


def test_wander_stays_on_the_field_and_keeps_moving():
    track = wander_trajectory(11, duration_s=60.0)
    half_robot = field.ROBOT_LENGTH_M / 2.0
    assert np.all(np.abs(track[:, :, 0]) < HALF_L - half_robot)
    assert np.all(np.abs(track[:, :, 1]) < HALF_W - half_robot)
    travelled = np.sum(np.linalg.norm(np.diff(track, axis=0), axis=2), axis=0)
    assert np.all(travelled[1:] > 10.0), travelled     # ~0.5 m/s for 60 s, minus turns
    speeds = np.linalg.norm(np.diff(track, axis=0), axis=2) / DT_S
    assert np.max(speeds[:, 1:]) < 0.6
    keeper_x = track[:, 0, 0]   # the keeper wanders in front of its goal (detours aside)
    assert np.all(keeper_x > HALF_L - 2.0 * field.DEFENCE_AREA_DEPTH_M)
    assert np.mean(keeper_x > HALF_L - field.DEFENCE_AREA_DEPTH_M) > 0.8


def test_wander_waypoints_avoid_walls_and_defence_areas():
    strategy = WanderStrategy(StrategyConfig(seed=3, wall_margin_m=0.15))
    world = KinematicField(spread_poses()).world()
    for k in range(300):
        strategy._waypoints.clear()   # force fresh draws
        targets = strategy.decide(replace(world, time_s=float(k)))
        for robot_id, target in targets.items():
            assert field.in_field(target.x_m, target.y_m, margin_m=0.15)
            if robot_id != field.GOALKEEPER_ID:
                assert not field.in_defence_area(target.x_m, target.y_m, ours=True)
                assert not field.in_defence_area(target.x_m, target.y_m, ours=False)


# --- chaser -------------------------------------------------------------------------------------

def test_chaser_nearest_field_robot_attacks_and_goes_behind_the_ball():
    strategy = ChaserStrategy(StrategyConfig())
    ball = BallState(0.0, 0.2)
    world = WorldState(0.0, tuple(spread_poses()), ball)
    targets = strategy.decide(world)
    assert strategy.attacker_id == 1            # (0.3, 0.3) is nearest to (0, 0.2)
    target = targets[1]
    # behind: on the far side of the ball from our goal, on the goal-ball line, facing our goal
    to_goal = np.array([-HALF_L - ball.x_m, -ball.y_m])
    to_goal /= np.linalg.norm(to_goal)
    offset = np.array([target.x_m - ball.x_m, target.y_m - ball.y_m])
    assert offset @ to_goal < -0.1
    assert abs(offset[0] * to_goal[1] - offset[1] * to_goal[0]) < 1e-9
    assert abs(field.wrap_angle(target.heading_rad - math.atan2(to_goal[1], to_goal[0]))) < 1e-9


def test_chaser_goes_round_a_ball_it_is_in_front_of():
    strategy = ChaserStrategy(StrategyConfig())
    pose = make_pose(1, -0.3, 0.0, 0.0)      # between the ball and our goal
    target = strategy.attack_target(pose, (0.0, 0.0))
    assert abs(target.y_m) > 0.1             # a detour beside the ball, not through it


def test_chaser_pushes_along_the_side_wall_when_it_cannot_get_behind():
    strategy = ChaserStrategy(StrategyConfig())
    ball_xy = (-0.5, HALF_W - 0.04)          # against the +y wall
    target = strategy.attack_target(make_pose(1, 0.0, 0.3, math.pi), ball_xy)
    assert field.in_field(target.x_m, target.y_m, margin_m=field.ROBOT_WIDTH_M / 2.0)
    assert target.x_m > ball_xy[0] + 0.1 and abs(target.y_m - ball_xy[1]) < 0.06
    assert target.heading_rad == pytest.approx(math.pi)


def test_chaser_turns_the_push_when_a_robot_blocks_the_line():
    strategy = ChaserStrategy(StrategyConfig())
    ball_xy = (0.0, 0.0)
    blocker = (-0.2, 0.0)                    # one of ours right in the push line to our goal
    target = strategy.attack_target(make_pose(1, 0.5, 0.0, math.pi), ball_xy, (blocker,))
    push = np.array([ball_xy[0] - target.x_m, ball_xy[1] - target.y_m])
    push /= np.linalg.norm(push)
    assert push[0] < 0.0                     # still toward our half
    assert abs(push[1]) > 0.4                # but round the blocker
    free = strategy.attack_target(make_pose(1, 0.5, 0.0, math.pi), ball_xy, ())
    assert free.y_m == pytest.approx(0.0)


def test_chaser_attacker_switch_has_hysteresis():
    strategy = ChaserStrategy(StrategyConfig(switch_margin_m=0.1))
    poses = [make_pose(0, HALF_L - 0.1, 0.0), make_pose(1, 0.20, 0.0), make_pose(2, -0.25, 0.0),
             make_pose(3, 0.9, 0.5), make_pose(4, 0.9, -0.5)]
    strategy.decide(WorldState(0.0, tuple(poses), BallState(0.0, 0.0)))
    assert strategy.attacker_id == 1
    strategy.decide(WorldState(0.1, tuple(poses), BallState(-0.03, 0.0)))
    assert strategy.attacker_id == 1          # 2 is nearer by 0.06 m only
    strategy.decide(WorldState(0.2, tuple(poses), BallState(-0.15, 0.0)))
    assert strategy.attacker_id == 2


def test_chaser_keeper_tracks_ball_on_goal_line_within_posts():
    strategy = ChaserStrategy(StrategyConfig())
    for ball_y in (-0.6, -0.1, 0.0, 0.15, 0.6):
        target = strategy.keeper_target(WorldState(0.0, (), BallState(0.5, ball_y)))
        assert target.x_m > HALF_L - field.ROBOT_LENGTH_M
        assert abs(target.y_m) < field.GOAL_WIDTH_M / 2.0
        if abs(ball_y) < 0.2:
            assert target.y_m == pytest.approx(ball_y)
        else:
            assert np.sign(target.y_m) == np.sign(ball_y) and abs(target.y_m) > 0.15


def test_chaser_pushes_the_ball_toward_our_goal():
    team = make_team('chaser')
    sim = KinematicField(spread_poses(), ball=(0.2, -0.1))
    sim.run(team, 6.0)
    assert sim.ball.x_m < -0.6, sim.ball      # from +0.2 toward our goal at -1.37


def test_chaser_others_hold_distinct_positions():
    team = make_team('chaser')
    sim = KinematicField(spread_poses(), ball=(-0.5, 0.3))
    sim.run(team, 5.0)
    targets = team.last_targets
    assert set(targets) == set(range(field.TEAM_SIZE))
    points = [(t.x_m, t.y_m) for t in targets.values()]
    for i, a in enumerate(points):
        for b in points[i + 1:]:
            assert math.hypot(a[0] - b[0], a[1] - b[1]) > field.ROBOT_LENGTH_M


# --- referee ------------------------------------------------------------------------------------

@pytest.mark.parametrize('stage', [Stage.HALT, Stage.PLACEMENT, Stage.HALF_TIME,
                                   Stage.FULL_TIME])
def test_team_stops_when_the_referee_says_so(stage):
    team = make_team('chaser')
    sim = KinematicField(spread_poses(), ball=(-0.5, 0.0))
    sim.run(team, 1.0)
    commands = team.step(sim.world(), RefereeState(stage=stage), DT_S)
    assert all(pwm.left == 0.0 and pwm.right == 0.0 for pwm in commands.values())


def test_our_kickoff_their_robots_stay_still():
    team = make_team('chaser')
    sim = KinematicField(spread_poses(), ball=(0.0, 0.0))
    start = dict(sim.poses)
    sim.run(team, 2.0, referee=RefereeState(stage=Stage.KICKOFF, kickoff_side=Side.OURS))
    for i, pose in start.items():
        assert math.hypot(sim.poses[i].x_m - pose.x_m, sim.poses[i].y_m - pose.y_m) < 1e-9
    assert sim.ball.x_m == 0.0


def test_their_kickoff_only_the_kicker_moves():
    team = make_team('chaser')
    poses = spread_poses()
    poses[1] = make_pose(1, 0.13, 0.0, math.pi)   # their kickoff formation: kicker behind ball
    sim = KinematicField(poses, ball=(0.0, 0.0))
    start = dict(sim.poses)
    sim.run(team, 1.5, referee=RefereeState(stage=Stage.KICKOFF, kickoff_side=Side.THEIRS))
    moved = {i for i, pose in start.items()
             if math.hypot(sim.poses[i].x_m - pose.x_m, sim.poses[i].y_m - pose.y_m) > 0.01}
    assert moved == {1}
    assert sim.ball.x_m < -0.05                    # the kick went toward our goal


def test_no_referee_plays():
    team = make_team('wander', seed=1)
    sim = KinematicField(spread_poses())
    commands = team.step(sim.world(), None, DT_S)
    assert any(pwm.left != 0.0 for pwm in commands.values())


def test_our_robots_are_ignored_and_missing_robots_stop():
    team = make_team('chaser')
    ours = tuple(make_pose(i, -0.5, 0.1 * i, 0.0, team=Team.OURS) for i in range(5))
    poses = [p for p in spread_poses() if p.robot_id != 3]
    world = WorldState(0.0, tuple(poses) + ours, BallState(0.0, 0.0))
    commands = team.step(world, None, DT_S)
    assert commands[3].left == 0.0 and commands[3].right == 0.0
    assert len(commands) == field.TEAM_SIZE


def test_bad_strategy_and_config_rejected():
    with pytest.raises(UnknownStrategyError, match='bogus'):
        make_strategy('bogus', StrategyConfig())
    assert StrategyConfig(static_poses=(0.0, 0.0)).validate()
    assert StrategyConfig(static_poses=(5.0, 0.0, 0.0) * 5).validate()
    assert StrategyConfig(wander_speed_mps=-1.0).validate()
    assert StrategyConfig().validate() == []
    assert ControllerConfig(resume_tolerance_m=0.001).validate()
    assert ControllerConfig().validate() == []
