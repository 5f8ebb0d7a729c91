"""The simulated world: robot performance limits, slip, encoders, the ball, walls and goals."""
import math

import pytest

from roboroos_common import field, robot_hardware
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim import drive_model, world

DT_S = 0.001


def open_world() -> world.World:
    """A world without walls with every robot parked far apart."""
    w = world.World(field_walls=False)
    for key in w.robot_keys():
        w.place_far(*key)
    return w


def drive_from_rest(w, team, robot_id, left_pwm, right_pwm, duration_s):
    """Speeds (m/s) and angular speeds (rad/s) every step while driving with fixed PWM."""
    w.place_robot(team, robot_id, 0.0, 0.0, 0.0)
    w.set_pwm(team, robot_id, left_pwm, right_pwm)
    speeds, omegas = [], []
    for _ in range(round(duration_s / DT_S)):
        w.step(DT_S)
        state = w.robot_state(team, robot_id)
        speeds.append(math.hypot(state.vx_mps, state.vy_mps))
        omegas.append(abs(state.omega_radps))
    return speeds, omegas


def peak_rate(samples, window_steps=20):
    return max(abs(samples[i + window_steps] - samples[i]) / (window_steps * DT_S)
               for i in range(len(samples) - window_steps))


@pytest.mark.parametrize('robot_id, accel_mps2, top_mps', [
    (1, robot_hardware.FIELD_MAX_ACCEL_MPS2, robot_hardware.FIELD_TOP_SPEED_MPS),
    (0, robot_hardware.GOALKEEPER_MAX_ACCEL_MPS2, robot_hardware.GOALKEEPER_TOP_SPEED_MPS),
])
def test_full_pwm_from_rest_meets_the_limits(robot_id, accel_mps2, top_mps):
    speeds, _ = drive_from_rest(open_world(), Team.OURS, robot_id, 1.0, 1.0, 4.0)
    assert peak_rate(speeds) == pytest.approx(accel_mps2, rel=0.05)
    assert max(speeds) <= top_mps * 1.05
    assert speeds[-1] == pytest.approx(top_mps, rel=0.05)
    # settled: the last half second changes by under 1 %
    assert abs(speeds[-1] - speeds[-500]) < 0.01 * top_mps


def test_theirs_are_the_same_machines():
    speeds, _ = drive_from_rest(open_world(), Team.THEIRS, 3, 1.0, 1.0, 1.0)
    assert peak_rate(speeds) == pytest.approx(robot_hardware.FIELD_MAX_ACCEL_MPS2, rel=0.05)


def test_goalkeeper_turns_weaker_than_field_robot():
    w = open_world()
    _, keeper = drive_from_rest(w, Team.OURS, 0, 1.0, -1.0, 1.0)
    _, fielder = drive_from_rest(w, Team.OURS, 2, 1.0, -1.0, 1.0)
    assert peak_rate(keeper) < 0.7 * peak_rate(fielder)
    assert keeper[-1] < 0.7 * fielder[-1]


def test_reverse_pwm_drives_backwards_and_encoders_count_back():
    w = open_world()
    drive_from_rest(w, Team.OURS, 1, -0.5, -0.5, 0.5)
    state = w.robot_state(Team.OURS, 1)
    assert state.x_m < -0.2
    assert state.left_counts < 0 and state.right_counts < 0


def test_encoders_count_wheel_turns_when_rolling():
    w = open_world()
    drive_from_rest(w, Team.OURS, 2, 0.3, 0.3, 1.0)   # gentle: the tyres do not slip
    state = w.robot_state(Team.OURS, 2)
    rolled_counts = state.x_m / robot_hardware.METRES_PER_COUNT
    assert state.left_counts == pytest.approx(rolled_counts, rel=0.01)
    assert state.right_counts == pytest.approx(rolled_counts, rel=0.01)
    assert isinstance(state.left_counts, int)


def test_wheels_slip_when_pushing_a_wall():
    w = world.World()
    w.place_ball(0.0, -0.5)
    wall_y = field.FIELD_WIDTH_M / 2.0
    w.place_robot(Team.OURS, 2, 0.0, wall_y - 0.1, math.pi / 2.0)
    w.set_pwm(Team.OURS, 2, 1.0, 1.0)
    for _ in range(500):
        w.step(DT_S)
    before = w.robot_state(Team.OURS, 2)
    for _ in range(1000):
        w.step(DT_S)
    after = w.robot_state(Team.OURS, 2)
    assert after.y_m == pytest.approx(wall_y - field.ROBOT_LENGTH_M / 2.0, abs=0.005)
    assert abs(after.y_m - before.y_m) < 0.002                 # the body does not move
    turned_m = (after.left_counts - before.left_counts) * robot_hardware.METRES_PER_COUNT
    assert turned_m > 0.5                                      # the wheels spin on
    assert after.right_counts - before.right_counts > 0


def test_robot_curves_with_unequal_pwm_without_side_slip():
    w = open_world()
    drive_from_rest(w, Team.OURS, 3, 0.15, 0.25, 1.5)   # centripetal 2.7 m/s^2: within traction
    state = w.robot_state(Team.OURS, 3)
    assert state.omega_radps > 1.0                       # right wheel faster: turns left
    heading = state.heading_rad
    lateral = -math.sin(heading) * state.vx_mps + math.cos(heading) * state.vy_mps
    assert abs(lateral) < 0.01


def test_ball_decelerates_at_the_rolling_rate():
    w = world.World()
    for key in w.robot_keys():
        w.place_robot(*key, -1.0 + 0.2 * key[1], -0.6 if key[0] == Team.OURS else 0.6, 0.0)
    w.place_ball(-1.0, 0.3, 1.0, 0.0)
    speeds = []
    for _ in range(1000):
        w.step(DT_S)
        speeds.append(w.ball_state().vx_mps)
    measured = (speeds[100] - speeds[900]) / 0.8
    assert measured == pytest.approx(world.BALL_ROLLING_DECEL_MPS2, rel=0.05)
    for _ in range(6000):
        w.step(DT_S)
    assert abs(w.ball_state().vx_mps) < 1e-3                  # comes to rest


def test_ball_bounces_off_a_wall_with_restitution():
    w = world.World()
    w.place_ball(1.0, 0.5, 0.0, 1.0)
    before = after = None
    previous = 1.0
    for _ in range(1000):
        w.step(DT_S)
        vy = w.ball_state().vy_mps
        if before is None and vy < 0.0:
            before, after = previous, vy
        previous = vy
    assert before is not None, 'the ball never came back from the wall'
    assert -after / before == pytest.approx(BALL_WALL_RESTITUTION, abs=0.03)
    assert w.ball_state().y_m < field.FIELD_WIDTH_M / 2.0


BALL_WALL_RESTITUTION = world.BALL_ELASTICITY * world.WALL_ELASTICITY


def test_ball_enters_the_goal_and_stays_in_the_box():
    w = world.World()
    for key in w.robot_keys():
        w.place_robot(*key, -1.0 + 0.2 * key[1], -0.6 if key[0] == Team.OURS else 0.6, 0.0)
    w.place_ball(1.0, 0.0, 2.0, 0.3)
    deepest_x_m, back_speed_mps = 0.0, 0.0
    for _ in range(1500):
        w.step(DT_S)
        ball = w.ball_state()
        deepest_x_m = max(deepest_x_m, ball.x_m)
        back_speed_mps = max(back_speed_mps, -ball.vx_mps)
        assert abs(ball.y_m) < field.FIELD_WIDTH_M / 2.0
    assert deepest_x_m > field.FIELD_LENGTH_M / 2.0 + 2 * field.BALL_RADIUS_M   # wholly in
    assert deepest_x_m < field.FIELD_LENGTH_M / 2.0 + field.GOAL_DEPTH_M
    assert back_speed_mps < 0.35 * 2.0            # the goal's back wall is dead


def test_ball_beside_the_goal_bounces_off_the_end_wall():
    w = world.World()
    w.place_ball(1.0, 0.5, 1.5, 0.0)
    for _ in range(1500):
        w.step(DT_S)
    assert w.ball_state().x_m < field.FIELD_LENGTH_M / 2.0


def test_robot_pushes_the_ball():
    w = world.World()
    w.place_ball(0.2, -0.5)
    w.place_robot(Team.OURS, 2, 0.0, -0.5, 0.0)
    w.set_pwm(Team.OURS, 2, 0.6, 0.6)
    for _ in range(1000):
        w.step(DT_S)
    assert w.ball_state().x_m > 0.5


def test_place_zeroes_velocities_and_snapshot_is_plain_data():
    w = world.World()
    w.set_pwm(Team.THEIRS, 2, 1.0, 1.0)
    for _ in range(200):
        w.step(DT_S)
    assert w.robot_state(Team.THEIRS, 2).left_wheel_radps > 1.0
    w.place_robot(Team.THEIRS, 2, 0.5, 0.5, 1.0)
    state = w.robot_state(Team.THEIRS, 2)
    assert (state.x_m, state.y_m, state.heading_rad) == pytest.approx((0.5, 0.5, 1.0))
    assert state.vx_mps == state.vy_mps == state.omega_radps == 0.0
    assert state.left_wheel_radps == state.right_wheel_radps == 0.0
    snap = w.snapshot()
    assert len(snap.robots) == 10
    assert [(r.team, r.robot_id) for r in snap.robots][:2] == [(Team.OURS, 0), (Team.OURS, 1)]
    assert snap.time_s == pytest.approx(0.2)
    with pytest.raises(world.WorldError):
        w.place_robot(Team.OURS, 7, 0.0, 0.0, 0.0)
    with pytest.raises(world.WorldError):
        w.place_ball(float('nan'), 0.0)
    with pytest.raises(world.WorldError):
        w.step(0.0)


def test_place_moves_several_robots_and_the_ball():
    w = world.World()
    w.place([RobotPose(Team.OURS, 4, 0.2, 0.3, 0.5),
             RobotPose(Team.THEIRS, 0, 1.2, 0.0, 3.0)], (-0.3, -0.1))
    assert (w.robot_state(Team.OURS, 4).x_m, w.robot_state(Team.THEIRS, 0).x_m) == (0.2, 1.2)
    assert (w.ball_state().x_m, w.ball_state().y_m) == (-0.3, -0.1)
    w.place(ball_xy_m=(0.0, 0.0), ball_velocity_mps=(-0.8, 0.2))   # rolling, as asked
    assert (w.ball_state().vx_mps, w.ball_state().vy_mps) == (-0.8, 0.2)
    for _ in range(100):
        w.step(0.001)
    assert w.ball_state().x_m < -0.07


def test_goalkeepers_are_id_zero_of_each_team():
    w = world.World()
    kinds = {key: w.robot_spec(*key).kind for key in w.robot_keys()}
    assert kinds[(Team.OURS, 0)] == kinds[(Team.THEIRS, 0)] == 'goalkeeper'
    assert {kinds[key] for key in kinds if key[1] != 0} == {'field'}


def test_nan_pwm_stops_the_motor():
    w = open_world()
    w.place_robot(Team.OURS, 1, 0.0, 0.0, 0.0)
    w.set_pwm(Team.OURS, 1, float('nan'), float('nan'))
    for _ in range(100):
        w.step(DT_S)
    assert w.robot_state(Team.OURS, 1).left_counts == 0


def test_same_inputs_same_trajectory():
    runs = []
    for _ in range(2):
        w = world.World()
        w.set_pwm(Team.OURS, 3, 1.0, 0.8)
        w.set_pwm(Team.THEIRS, 1, 0.9, 1.0)
        w.place_ball(0.1, 0.05, 0.5, 0.2)
        for _ in range(1500):
            w.step(DT_S)
        runs.append(w.snapshot())
    assert runs[0] == runs[1]


@pytest.mark.parametrize('pending_s, count, remainder_s, dropped_s', [
    (0.0, 0, 0.0, 0.0), (0.0004, 0, 0.0004, 0.0), (0.001, 1, 0.0, 0.0),
    (0.0025, 2, 0.0005, 0.0), (0.5, 100, 0.0, 0.4),
])
def test_plan_substeps(pending_s, count, remainder_s, dropped_s):
    planned = world.plan_substeps(pending_s, 0.001, 100)
    assert planned[0] == count
    assert planned[1:] == pytest.approx((remainder_s, dropped_s), abs=1e-12)


def test_substeps_keep_simulated_time_with_the_clock():
    pending_s, simulated_s = 0.0, 0.0
    for elapsed_s in [0.0011, 0.0009, 0.0013, 0.0050, 0.0007] * 20:
        count, pending_s, _ = world.plan_substeps(pending_s + elapsed_s, 0.001, 100)
        simulated_s += count * 0.001
    assert simulated_s + pending_s == pytest.approx(0.009 * 20)
    assert pending_s < 0.001


def test_design_meets_its_own_targets():
    spec = drive_model.FIELD_ROBOT
    net_n = 2 * spec.traction_limit_n - 2 * spec.skid_friction_ratio * spec.skid_normal_n
    assert net_n / spec.mass_kg == pytest.approx(robot_hardware.FIELD_MAX_ACCEL_MPS2)
    assert spec.stall_force_n > spec.traction_limit_n          # so a pushing robot slips
    keeper = drive_model.GOALKEEPER
    assert keeper.motors_per_wheel * 2 == 4
    assert keeper.free_rim_speed_mps == pytest.approx(robot_hardware.GOALKEEPER_TOP_SPEED_MPS)
