"""The evaluation's seeded scenario suites (roboroos_eval.scenarios)."""
import math

import pytest

from roboroos_common import field
from roboroos_common.vocabulary import Team
from roboroos_eval import scenarios


@pytest.mark.parametrize('make', [
    lambda seed: scenarios.navigation_suite(seed, 5, moving=False),
    lambda seed: scenarios.navigation_suite(seed, 5, moving=True),
    lambda seed: scenarios.beside_suite(seed, 5),
    lambda seed: scenarios.kicking_suite(seed, 2),
    lambda seed: scenarios.latency_suite(seed, 4),
])
def test_a_suite_is_a_function_of_its_seed(make):
    assert make(3) == make(3)
    assert make(3) != make(4)


@pytest.mark.parametrize('trial', scenarios.navigation_suite(1, 10, moving=False)
                         + scenarios.beside_suite(1, 10) + scenarios.kicking_suite(1, 2)
                         + scenarios.latency_suite(1, 4),
                         ids=lambda trial: trial.name)
def test_a_placement_starts_with_the_robot_under_test_and_places_each_robot_once(trial):
    placement = trial.placement()
    assert (placement[0].team, placement[0].robot_id) == (Team.OURS, scenarios.EVAL_ROBOT_ID)
    keys = [(pose.team, pose.robot_id) for pose in placement]
    assert len(set(keys)) == len(keys) == 2 * field.TEAM_SIZE
    assert all(field.in_field(pose.x_m, pose.y_m) for pose in placement)


def test_navigation_obstacles_keep_clear_of_start_and_goal():
    for trial in scenarios.navigation_suite(1, 10, moving=True):
        goal_xy = field.cell_centre(trial.goal)
        for obstacle in trial.obstacles:
            assert obstacle.team == Team.THEIRS
            for x_m, y_m in (trial.start[:2], goal_xy):
                # the clearance is kept from the sampled goal point, within half a cell of the
                # goal cell's centre
                assert math.hypot(obstacle.x_m - x_m, obstacle.y_m - y_m) > \
                    scenarios.ENDPOINT_CLEARANCE_M - field.CELL_LENGTH_M


def test_beside_trials_park_one_of_theirs_beside_ours_and_put_the_goal_behind():
    for trial in scenarios.beside_suite(1, 20):
        x_m, y_m, heading_rad = trial.start
        parked = trial.obstacles[0]
        dx, dy = parked.x_m - x_m, parked.y_m - y_m
        along = dx * math.cos(heading_rad) + dy * math.sin(heading_rad)
        across = -dx * math.sin(heading_rad) + dy * math.cos(heading_rad)
        assert abs(along) <= scenarios.BESIDE_ALONG_M
        low, high = scenarios.BESIDE_DISTANCE_M
        assert low <= abs(across) <= high
        assert -math.pi <= parked.heading_rad <= math.pi
        assert not trial.moving
        goal_x, goal_y = field.cell_centre(trial.goal)
        bearing = math.atan2(goal_y - y_m, goal_x - x_m) - heading_rad
        # the sampled goal lies 100 deg or more off our heading; its cell's centre is within
        # half a cell's diagonal of it, at least 0.6 m away
        assert abs(math.remainder(bearing, 2 * math.pi)) > math.radians(90.0)
