"""Team against team: two roboroos appearances on one image, a tracker for each side."""
import math

import numpy as np
import pytest

from roboroos_common import appearance
from roboroos_common.camera_model import CameraModel
from roboroos_common.field import wrap_angle
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim.camera_render import LIGHTING_PROFILES, RenderError, render_frame
from roboroos_vision.parameters import VisionNodeConfig
from roboroos_vision.regions import RegionConfig, with_appearances
from roboroos_vision.tracker import Tracker
from roboroos_vision.vision_core import VisionCore

CAMERA = CameraModel()
TEAMS = {Team.THEIRS: 'roboroos_b'}   # the world's second team wears the second scheme
DT_S = 0.04


def scene(k: int) -> list[RobotPose]:
    """Team A (world OURS) drives +x, team B (world THEIRS) -x. Robots 0, 2 and 4 of both
    drive straight in the inner lanes, 0.125 m apart (5 mm between the covers), so A's and
    B's pass each other side by side; 1 and 3 turn as they go in the outer lanes."""
    t = k * DT_S
    robots = []
    for i in range(5):
        inner = i % 2 == 0
        robots.append(RobotPose(Team.OURS, i, -0.9 + 0.35 * i + 0.8 * t,
                                -0.0625 if inner else 0.35, 0.0 if inner else i + 0.6 * t))
        robots.append(RobotPose(Team.THEIRS, i, 0.9 - 0.35 * i - 0.8 * t,
                                0.0625 if inner else -0.35,
                                math.pi if inner else math.pi - i - 0.7 * t))
    return robots


def side_tracker(ours: str, theirs: str) -> Tracker:
    return Tracker(VisionNodeConfig(team_appearance=ours, opponent_appearance=theirs).to_core(),
                   CAMERA)


@pytest.mark.parametrize('profile', ['nominal', 'low_noisy', 'gradient'])
def test_each_side_tracks_its_five_with_headings_and_the_other_five_as_theirs(profile):
    rng = np.random.default_rng(4)
    side_a = side_tracker('roboroos', 'roboroos_b')
    side_b = side_tracker('roboroos_b', 'roboroos')
    # each tracker's own team, and the world team it sees as ours / as theirs
    checks = [(side_a, {Team.OURS: Team.OURS, Team.THEIRS: Team.THEIRS}),
              (side_b, {Team.OURS: Team.THEIRS, Team.THEIRS: Team.OURS})]
    ids: dict = {}
    for k in range(25):
        truth = scene(k)
        image = render_frame(truth, (0.0, 0.5), LIGHTING_PROFILES[profile], rng, CAMERA,
                             appearances=TEAMS)
        for side, (tracker, world_team_of) in enumerate(checks):
            result = tracker.process(image, k * DT_S)
            for estimate in result.robots:
                assert estimate.valid, f'frame {k}, side {side}: {estimate} not seen'
                world = world_team_of[estimate.team]
                robot = min((r for r in truth if r.team == world),
                            key=lambda r: math.hypot(r.x_m - estimate.x_m, r.y_m - estimate.y_m))
                assert math.hypot(robot.x_m - estimate.x_m, robot.y_m - estimate.y_m) < 0.004
                # headings in full (not modulo pi) for both teams
                assert abs(wrap_angle(robot.heading_rad - estimate.heading_rad)) < math.radians(2)
                # each track stays on one robot of the right team
                key = (side, estimate.team, estimate.robot_id)
                assert ids.setdefault(key, robot.robot_id) == robot.robot_id, f'{key} swapped'
    assert len(ids) == 20


def test_a_tracker_for_the_scripted_opponents_takes_no_second_team_robot_as_ours():
    truth = scene(0)
    image = render_frame(truth, None, LIGHTING_PROFILES['nominal'], np.random.default_rng(1),
                         CAMERA, appearances=TEAMS)
    result = Tracker(VisionNodeConfig().to_core(), CAMERA).process(image, 0.0)
    ours = [r for r in result.robots if r.team == Team.OURS]
    assert all(r.valid for r in ours)
    truth_a = [r for r in truth if r.team == Team.OURS]
    for estimate in ours:
        assert min(math.hypot(r.x_m - estimate.x_m, r.y_m - estimate.y_m) for r in truth_a) < 0.004
    # the red/blue robots are not the scripted opponents' blue covers either
    assert not any(r.valid for r in result.robots if r.team == Team.THEIRS)


def test_default_appearances_draw_the_same_pixels_as_naming_them():
    truth = scene(3)
    plain = render_frame(truth, (0.1, 0.1), LIGHTING_PROFILES['flicker'],
                         np.random.default_rng(2), CAMERA)
    named = render_frame(truth, (0.1, 0.1), LIGHTING_PROFILES['flicker'],
                         np.random.default_rng(2), CAMERA,
                         appearances={Team.OURS: 'roboroos', Team.THEIRS: 'scripted'})
    assert np.array_equal(plain, named)
    assert VisionNodeConfig().to_core().regions == RegionConfig()


def test_unknown_or_clashing_appearances_are_refused_by_name():
    with pytest.raises(RenderError, match=r'appearances\[theirs\] .roboroos_c.'):
        render_frame([], None, LIGHTING_PROFILES['nominal'], np.random.default_rng(0),
                     appearances={Team.THEIRS: 'roboroos_c'})
    assert any('team_appearance' in e
               for e in VisionNodeConfig(team_appearance='scripted').validate())
    assert any('opponent_appearance' in e
               for e in VisionNodeConfig(opponent_appearance='blue').validate())
    assert any('both' in e for e in VisionNodeConfig(opponent_appearance='roboroos').validate())
    with pytest.raises(ValueError, match='team_appearance'):
        with_appearances(RegionConfig(), 'nobody', 'roboroos')


def test_the_second_stack_names_its_robots_from_the_world_theirs_kickoff_places():
    from roboroos_common import kickoff
    config = VisionNodeConfig(team_appearance='roboroos_b', opponent_appearance='roboroos')
    core = VisionCore(config, CAMERA, world_team=Team.THEIRS)
    truth = list(kickoff.kickoff_formation(None))
    image = render_frame(truth, None, LIGHTING_PROFILES['nominal'], np.random.default_rng(0),
                         CAMERA, appearances=TEAMS)
    result = core.tracker.process(image, 0.0)
    for estimate in result.robots:
        world = Team.THEIRS if estimate.team == Team.OURS else Team.OURS
        robot = next(r for r in truth if r.team == world and r.robot_id == estimate.robot_id)
        assert estimate.valid
        assert math.hypot(robot.x_m - estimate.x_m, robot.y_m - estimate.y_m) < 0.004


def test_second_scheme_markers_are_far_from_every_other_colour():
    others = [appearance.OUR_FRONT_MARKER_RGB, appearance.OUR_BACK_MARKER_RGB,
              appearance.FIELD_RGB, appearance.BALL_RGB, appearance.WALL_RGB,
              appearance.THEIR_MARKER_RGB, appearance.THEIR_COVER_RGB]
    for marker in (appearance.B_FRONT_MARKER_RGB, appearance.B_BACK_MARKER_RGB):
        nearest = min(float(np.linalg.norm(np.subtract(marker, c))) for c in others)
        assert nearest > RegionConfig().marker_max_distance_rgb
        r, g, b = marker
        assert not (2 * g > 3 * r and 2 * g > 3 * b), 'would count as table green'


def test_tracks_restart_at_a_kickoff_also_when_it_is_the_first_state_heard():
    from roboroos_common.vocabulary import Side, Stage
    late = VisionCore(VisionNodeConfig(), CAMERA)
    assert late.on_referee(Stage.KICKOFF, Side.OURS)          # heard only from the kickoff on
    assert not late.on_referee(Stage.KICKOFF, Side.OURS)      # the same kickoff: no restart
    assert not late.on_referee(Stage.PLAY, Side.NONE)
    assert late.on_referee(Stage.KICKOFF, Side.THEIRS)        # the next one
    early = VisionCore(VisionNodeConfig(), CAMERA)
    assert not early.on_referee(Stage.PLACEMENT, Side.OURS)
    assert early.on_referee(Stage.KICKOFF, Side.OURS)
