"""Tracking across frames: identities through close passes, lost robots, swap guard, bad input."""
import math

import numpy as np
import pytest

from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim.camera_render import LIGHTING_PROFILES, Lighting, render_frame
from roboroos_vision.tracker import (
    LOST_TRACK,
    NEW_TRACK,
    SUSPECTED_SWAP,
    SWAP_RECOVERED,
    BadImage,
    Odometry,
    Tracker,
    TrackerConfig,
    _best_assignment,
    camera_frame_index,
)

CAMERA = CameraModel()
QUIET = Lighting(noise_std=1.0)
DT_S = 0.04


def render(robots, ball=None, lighting=QUIET, rng=None):
    rng = rng if rng is not None else np.random.default_rng(0)
    return render_frame(robots, ball, lighting, rng, CAMERA)


def ours(robot_id, x_m, y_m, heading_rad):
    return RobotPose(Team.OURS, robot_id, x_m, y_m, heading_rad)


def estimate(result, robot_id, team=Team.OURS):
    return next(r for r in result.robots if r.team == team and r.robot_id == robot_id)


def run_close_pass(lighting, speed_mps=1.0, lane_m=0.0625, seed=3):
    """Robots 0 and 1 pass each other in opposite lanes 2*lane_m apart; 2 and 3 stand by."""
    rng = np.random.default_rng(seed)
    tracker = Tracker(TrackerConfig(team_size=4, track_opponents=False))
    frames = int(1.2 / (speed_mps * DT_S))
    events, errors = [], []
    # ids are given in order of x at start-up: truth robot 3 (x=-0.9) gets track 0, and so on
    track_of = {3: 0, 0: 1, 1: 2, 2: 3}
    for k in range(frames):
        travelled = -0.6 + speed_mps * DT_S * k
        truth = {0: (travelled, lane_m, 0.0), 1: (-travelled, -lane_m, math.pi),
                 2: (0.9, 0.4, 1.0), 3: (-0.9, -0.4, -2.0)}
        result = tracker.process(render([ours(i, *p) for i, p in truth.items()],
                                        lighting=lighting, rng=rng), k * DT_S)
        events.extend(result.events)
        for robot_id, (x_m, y_m, _) in truth.items():
            est = estimate(result, track_of[robot_id])
            assert est.valid, f'frame {k}: robot {robot_id} not detected'
            errors.append(math.hypot(est.x_m - x_m, est.y_m - y_m))
    return events, errors, truth


@pytest.mark.parametrize('profile', ['nominal', 'low_noisy', 'flicker'])
def test_close_pass_keeps_identities(profile):
    events, errors, _ = run_close_pass(LIGHTING_PROFILES[profile])
    assert max(errors) < 0.005, 'a track jumped to the other robot'
    kinds = [e.kind for e in events]
    assert SUSPECTED_SWAP in kinds and SWAP_RECOVERED in kinds
    resolution = next(e for e in events if e.kind == SWAP_RECOVERED)
    assert 'confirmed' in resolution.detail


def test_start_up_ids_follow_x_and_close_pass_keeps_them():
    rng = np.random.default_rng(1)
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False))
    positions = {}
    for k in range(40):
        s = -0.6 + 1.2 * k / 39
        truth = [ours(0, s, 0.0625, 0.0), ours(1, -s, -0.0625, math.pi)]
        result = tracker.process(render(truth, rng=rng), k * DT_S)
        positions[k] = (estimate(result, 0).x_m, estimate(result, 1).x_m)
    # track 0 started on the robot at x = -0.6 and must end on it (now at x = +0.6)
    assert positions[0][0] == pytest.approx(-0.6, abs=0.002)
    assert positions[39][0] == pytest.approx(0.6, abs=0.002)
    assert positions[39][1] == pytest.approx(-0.6, abs=0.002)


def test_lost_robot_is_reported_and_reacquired():
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False,
                                    lost_after_frames=3))
    rng = np.random.default_rng(2)
    seen = []
    for k in range(20):
        robots = [ours(0, -0.5, 0.0, 0.0)]
        if not 5 <= k < 12:            # robot 1 leaves the image for 7 frames...
            robots.append(ours(1, 0.5 if k < 5 else 0.8, 0.3, 1.0))   # ... and comes back
        result = tracker.process(render(robots, rng=rng), k * DT_S)
        seen.append((k, result))
    events = [(k, e) for k, r in seen for e in r.events]
    lost = [k for k, e in events if e.kind == LOST_TRACK]
    found = [k for k, e in events if e.kind == NEW_TRACK and 're-acquired' in e.detail]
    assert lost == [7], 'lost after 3 missed frames'
    assert found == [12]
    final = estimate(seen[-1][1], 1)
    assert final.valid and math.hypot(final.x_m - 0.8, final.y_m - 0.3) < 0.002
    assert not estimate(seen[8][1], 1).valid
    assert estimate(seen[8][1], 0).valid


def pass_with_odometry(inject_swap: bool, seed: int = 4):
    """Robots 0 and 1 pass 0.14 m apart at 1 m/s, wheel odometry supplied for both.

    With inject_swap, the tracker's two tracks are exchanged while the robots are side by side:
    the fatal error of the 1998 system, made to happen on purpose.
    """
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False))
    rng = np.random.default_rng(seed)
    events, injected = [], False
    for k in range(30):
        s = -0.6 + 1.0 * DT_S * k
        robots = [ours(0, s, 0.07, 0.0), ours(1, -s, -0.07, math.pi)]
        odometry = {0: Odometry(1.0, 0.0), 1: Odometry(1.0, 0.0)}
        result = tracker.process(render(robots, rng=rng), k * DT_S, odometry)
        events.extend(result.events)
        if inject_swap and not injected and abs(s) < 0.03:
            tracker._exchange(tracker._ours[0], tracker._ours[1])
            injected = True
    return events, result


def test_odometry_recovers_a_swap_made_during_a_close_pass():
    events, result = pass_with_odometry(inject_swap=True)
    kinds = [e.kind for e in events]
    assert kinds.count(SUSPECTED_SWAP) == 1
    recovered = [e for e in events if e.kind == SWAP_RECOVERED]
    assert len(recovered) == 1 and 're-assigned' in recovered[0].detail
    # robot 0 drove towards +x and is at x = +0.56 at the end; robot 1 at -0.56
    assert estimate(result, 0).x_m == pytest.approx(0.56, abs=0.003)
    assert estimate(result, 1).x_m == pytest.approx(-0.56, abs=0.003)


def test_odometry_that_agrees_confirms_identities():
    events, result = pass_with_odometry(inject_swap=False)
    recovered = [e for e in events if e.kind == SWAP_RECOVERED]
    assert len(recovered) == 1 and 'confirmed by odometry' in recovered[0].detail
    assert estimate(result, 0).x_m == pytest.approx(0.56, abs=0.003)


def test_without_odometry_a_swap_made_during_a_pass_is_only_confirmed():
    """Documents the limit: identical robots, symmetric motion, no odometry: nothing to go on."""
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False))
    rng = np.random.default_rng(4)
    events = []
    for k in range(30):
        s = -0.6 + 1.0 * DT_S * k
        robots = [ours(0, s, 0.07, 0.0), ours(1, -s, -0.07, math.pi)]
        result = tracker.process(render(robots, rng=rng), k * DT_S)
        events.extend(result.events)
        if k == 15:
            tracker._exchange(tracker._ours[0], tracker._ours[1])
    recovered = [e for e in events if e.kind == SWAP_RECOVERED]
    assert recovered and 'motion continuity' in recovered[0].detail
    assert estimate(result, 0).x_m == pytest.approx(-0.56, abs=0.003)


def test_opponents_and_ball_are_tracked():
    tracker = Tracker(TrackerConfig())
    rng = np.random.default_rng(6)
    for k in range(10):
        x = -0.5 + 0.04 * k
        robots = [ours(0, 0.0, -0.4, 0.0), RobotPose(Team.THEIRS, 0, x, 0.3, 0.3)]
        result = tracker.process(render(robots, ball=(0.5, 0.1 - 0.02 * k), rng=rng), k * DT_S)
    theirs = estimate(result, 0, Team.THEIRS)
    assert theirs.valid and math.hypot(theirs.x_m - x, theirs.y_m - 0.3) < 0.002
    assert abs(math.remainder(theirs.heading_rad - 0.3, 2 * math.pi)) < math.radians(3.0)
    assert result.ball.valid
    assert math.hypot(result.ball.x_m - 0.5, result.ball.y_m - (0.1 - 0.18)) < 0.002
    assert result.ball.vy_mps == pytest.approx(-0.5, abs=0.1)
    assert len(result.robots) == 10
    assert sum(r.valid for r in result.robots) == 2


@pytest.mark.parametrize('image, reason', [
    (np.zeros((217, 376, 3), dtype=np.float32), 'dtype'),
    (np.zeros((100, 376, 3), dtype=np.uint8), 'shape'),
    (np.zeros((217, 376), dtype=np.uint8), 'shape'),
    (np.zeros((0,), dtype=np.uint8), 'empty'),
])
def test_bad_images_are_rejected(image, reason):
    tracker = Tracker()
    with pytest.raises(BadImage, match=reason):
        tracker.process(image, 0.0)
    good = tracker.process(render([ours(0, 0.0, 0.0, 0.0)]), 0.04)
    assert estimate(good, 0).valid, 'the tracker keeps working after a bad image'


def test_assignment_is_optimal_where_greedy_is_not():
    # greedy would give row 0 column 0 (cost 1) and row 1 a miss; optimal pairs 0-1 and 1-0
    costs = [[1.0, 2.0], [1.5, math.inf]]
    assert _best_assignment(costs, miss_cost=10.0) == [1, 0]
    assert _best_assignment([[math.inf], [math.inf]], miss_cost=10.0) == [-1, -1]


def test_invalid_configuration_is_refused():
    with pytest.raises(ValueError, match='release_distance_m'):
        Tracker(TrackerConfig(ambiguity_distance_m=0.3, release_distance_m=0.2))


def formation_of(robots):
    return {(r.team, r.robot_id): (r.x_m, r.y_m) for r in robots}


def test_formation_names_robots_where_order_of_x_would_not():
    # a kickoff-like layout: robot 1 is the one nearest the centre, 4 sits behind 2 and 3
    robots = [ours(0, -1.27, 0.0, 1.57), ours(1, -0.12, 0.0, 0.0), ours(2, -0.45, 0.4, 0.0),
              ours(3, -0.45, -0.4, 0.0), ours(4, -0.85, 0.0, 0.0)]
    tracker = Tracker(TrackerConfig(track_opponents=False))
    tracker.set_formation({key: (x + 0.03, y - 0.02) for key, (x, y) in
                           formation_of(robots).items()})   # placed by hand: a little off
    result = tracker.process(render(robots), 0.0)
    for robot in robots:
        est = estimate(result, robot.robot_id)
        assert est.valid and math.hypot(est.x_m - robot.x_m, est.y_m - robot.y_m) < 0.002
    plain = Tracker(TrackerConfig(track_opponents=False)).process(render(robots), 0.0)
    assert estimate(plain, 1).x_m == pytest.approx(-0.85, abs=0.002), 'x order differs'


def test_placement_restarts_every_track_from_the_formation():
    before = [ours(0, -0.5, 0.2, 0.0), ours(1, 0.5, -0.2, 0.0)]
    after = [ours(0, 0.6, 0.3, 3.0), ours(1, -0.6, -0.3, 0.0)]    # moved by hand, far
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False))
    tracker.process(render(before), 0.0)
    tracker.place(formation_of(after))
    result = tracker.process(render(after), 0.04)
    assert estimate(result, 0).x_m == pytest.approx(0.6, abs=0.002)
    assert estimate(result, 1).x_m == pytest.approx(-0.6, abs=0.002)
    assert sum(e.kind == NEW_TRACK for e in result.events) == 2


def test_camera_frame_index_counts_camera_periods_from_stamps():
    assert camera_frame_index(7, 10.0, 10.04, 0.04) == 8
    assert camera_frame_index(7, 10.0, 10.121, 0.04) == 10      # two frames dropped, 1 ms jitter
    assert camera_frame_index(7, 10.0, 10.015, 0.04) == 8       # never repeats a number
    assert camera_frame_index(7, 10.0, float('nan'), 0.04) == 8


def test_frame_number_is_the_camera_index_with_gaps_for_dropped_frames():
    tracker = Tracker(TrackerConfig(team_size=1, track_opponents=False,
                                    nominal_frame_interval_s=DT_S))
    image = render([ours(0, 0.0, 0.0, 0.0)])
    rng = np.random.default_rng(4)
    captured = [0, 1, 2, 5, 6, 9, 30]          # camera frames vision processed (others dropped)
    numbers = [tracker.process(image, 100.0 + k * DT_S + rng.uniform(-0.003, 0.003)).frame_number
               for k in captured]
    assert numbers == [k + 1 for k in captured]


def lose_two_robots_at_once(odometry: bool):
    """Robots 0 and 1 drive past each other (1.2 m/s, lanes 0.2 m apart) and are unseen for
    12 frames around the crossing, as in a dark corner: each comes back nearer the other's last
    position than its own."""
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False))
    rng = np.random.default_rng(5)
    step_m = 1.2 * DT_S
    results = []
    for k in range(23):
        truth = [ours(0, -0.35 + step_m * k, -0.1, 0.0), ours(1, 0.35 - step_m * k, 0.1, math.pi)]
        visible = truth if not 5 <= k < 17 else []
        motion = {0: Odometry(1.2, 0.0), 1: Odometry(1.2, 0.0)} if odometry else None
        results.append((truth, tracker.process(render(visible, rng=rng), k * DT_S, motion)))
    return results


def test_robots_lost_at_once_are_reported_missing_not_guessed():
    results = lose_two_robots_at_once(odometry=False)
    events = [e for _, result in results for e in result.events]
    assert sum(e.kind == LOST_TRACK for e in events) == 2
    assert not any(e.kind == NEW_TRACK and 're-acquired' in e.detail for e in events)
    for _, result in results[17:]:
        for robot_id in (0, 1):
            # nearest-last-position would name robot 1 as 0 here: missing is the right answer
            assert not estimate(result, robot_id).valid


def test_odometry_lets_robots_lost_at_once_be_reacquired_under_their_own_ids():
    results = lose_two_robots_at_once(odometry=True)
    found = [e for e in results[17][1].events if e.kind == NEW_TRACK]
    assert len(found) == 2 and all('dead-reckoned' in e.detail for e in found)
    for truth, result in results[17:]:
        for robot in truth:
            est = estimate(result, robot.robot_id)
            assert est.valid and math.hypot(est.x_m - robot.x_m, est.y_m - robot.y_m) < 0.003


def test_a_robot_lost_alone_is_reacquired_where_it_reappears_only_if_no_other_can_be_it():
    """Robot 1 is lost and reappears 1.2 m away, farther than it can drive in 0.2 s: moved by
    hand. While robot 0 is seen in the same frame, it can only be robot 1; while robot 0 is
    also unseen, it could be either, and robot 1 stays missing."""
    def lose_robot_1(seed):
        tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False, lost_after_frames=3))
        rng = np.random.default_rng(seed)
        for k in range(4):
            tracker.process(render([ours(0, -0.5, 0.0, 0.0), ours(1, 0.5, 0.3, 1.0)], rng=rng),
                            k * DT_S)
        for k in range(4, 8):                   # robot 1 unseen for 4 frames (0.16 s)
            result = tracker.process(render([ours(0, -0.5, 0.0, 0.0)], rng=rng), k * DT_S)
        assert not estimate(result, 1).valid
        return tracker, rng

    tracker, rng = lose_robot_1(2)
    result = tracker.process(render([ours(0, -0.5, 0.0, 0.0), ours(1, -0.5, -0.45, 0.0)],
                                    rng=rng), 8 * DT_S)
    robot_1 = estimate(result, 1)
    assert robot_1.valid and math.hypot(robot_1.x_m + 0.5, robot_1.y_m + 0.45) < 0.003
    assert any('the only robot lost' in e.detail for e in result.events)
    assert estimate(result, 0).valid

    tracker, rng = lose_robot_1(3)
    result = tracker.process(render([ours(1, -0.5, -0.45, 0.0)], rng=rng), 8 * DT_S)
    assert not estimate(result, 1).valid


def test_a_lost_opponent_is_reacquired_within_its_reach():
    tracker = Tracker(TrackerConfig(team_size=1, lost_after_frames=3))
    rng = np.random.default_rng(8)
    events = []
    for k in range(16):
        robots = [ours(0, -0.5, 0.0, 0.0)]
        if not 5 <= k < 12:            # the opponent leaves for 7 frames and comes back 0.3 m on
            robots.append(RobotPose(Team.THEIRS, 0, 0.5 if k < 5 else 0.8, 0.3, 0.0))
        result = tracker.process(render(robots, rng=rng), k * DT_S)
        events.extend(result.events)
    found = [e for e in events if e.kind == NEW_TRACK and e.team == Team.THEIRS
             and 're-acquired' in e.detail]
    assert len(found) == 1 and 'last position' in found[0].detail
    theirs = estimate(result, 0, Team.THEIRS)
    assert theirs.valid and math.hypot(theirs.x_m - 0.8, theirs.y_m - 0.3) < 0.003


def test_a_coasting_track_does_not_take_a_detection_a_lost_robot_can_be():
    """Robot 1 is lost (unseen since frame 4), robot 0 unseen for 3 frames (coasting, its gate
    widened to 0.56 m). A robot appears 0.3 m from robot 0's last place, where robot 1 can
    have driven too: either could be it, so neither takes it (the old widened gate gave it to
    track 0: issue 20's one swap of ours in steep_gradient)."""
    tracker = Tracker(TrackerConfig(team_size=2, track_opponents=False))
    rng = np.random.default_rng(6)
    robot_0, robot_1 = ours(0, -0.5, 0.0, 0.0), ours(1, 0.5, 0.3, 1.0)
    for k in range(15):
        visible = ([robot_0] if k < 12 else []) + ([robot_1] if k < 4 else [])
        result = tracker.process(render(visible, rng=rng), k * DT_S)
    assert not estimate(result, 0).valid and not estimate(result, 1).valid
    result = tracker.process(render([ours(1, -0.2, 0.0, 1.0)], rng=rng), 15 * DT_S)
    assert not estimate(result, 0).valid, 'a coasting track named a robot it cannot tell apart'
    assert not estimate(result, 1).valid
    # seen again where only robot 0 can be (its one-frame gate), robot 0 is taken up again
    result = tracker.process(render([ours(0, -0.49, 0.0, 0.0)], rng=rng), 16 * DT_S)
    robot_0 = estimate(result, 0)
    assert robot_0.valid and math.hypot(robot_0.x_m + 0.49, robot_0.y_m) < 0.003
    assert not estimate(result, 1).valid


def lose_two_opponents_at_once(guess: bool):
    """Two of theirs (one centre marker each) cross, unseen for 12 frames around the crossing,
    and come back nearer each other's last position than their own."""
    tracker = Tracker(TrackerConfig(team_size=2, guess_lost_opponents=guess))
    rng = np.random.default_rng(5)
    step_m = 1.2 * DT_S
    result = None
    for k in range(23):
        theirs = [RobotPose(Team.THEIRS, 0, -0.35 + step_m * k, -0.1, 0.0),
                  RobotPose(Team.THEIRS, 1, 0.35 - step_m * k, 0.1, math.pi)]
        visible = [ours(0, -0.9, 0.5, 0.0), ours(1, -0.9, -0.5, 0.0)]
        visible += theirs if not 5 <= k < 17 else []
        result = tracker.process(render(visible, rng=rng), k * DT_S)
    return theirs, result


def test_their_robots_lost_at_once_are_seen_again_as_obstacles():
    """Their identities are not used: lost at once, they are not left missing for good (the
    robot would drive into them); each detection is reported where one of theirs is."""
    theirs, result = lose_two_opponents_at_once(guess=True)
    reported = [r for r in result.robots if r.team == Team.THEIRS]
    assert all(r.valid for r in reported)
    for robot in theirs:
        assert min(math.hypot(r.x_m - robot.x_m, r.y_m - robot.y_m) for r in reported) < 0.01
    # without the guess they stay missing, as ours do without odometry
    _, result = lose_two_opponents_at_once(guess=False)
    assert not any(r.valid for r in result.robots if r.team == Team.THEIRS)
