"""The overhead camera renderer: determinism, geometry against the truth, lighting, sub-pixels."""
import math

import cv2
import numpy as np
import pytest

from roboroos_common import appearance, field
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim import camera_render

LIGHTING_PROFILES = camera_render.LIGHTING_PROFILES
Lighting = camera_render.Lighting
RenderError = camera_render.RenderError
draw_scene = camera_render.draw_scene
render_frame = camera_render.render_frame

CAMERA = camera_render.DEFAULT_CAMERA
NOISELESS = Lighting(noise_std=0.0)


def make_robot(team=Team.OURS, robot_id=1, x_m=0.3, y_m=-0.2, heading_rad=0.7):
    return RobotPose(team, robot_id, x_m, y_m, heading_rad)


def pixel_of(x_m, y_m):
    u, v = CAMERA.field_to_pixel(x_m, y_m)
    return int(math.floor(v)), int(math.floor(u))


def colour_distance(image, row, col, rgb):
    return float(np.abs(image[row, col].astype(float) - np.array(rgb, float)).max())


def test_shape_and_dtype():
    image = render_frame([make_robot()], (0.0, 0.0), LIGHTING_PROFILES['nominal'],
                         np.random.default_rng(0))
    assert image.shape == (217, 376, 3)
    assert image.dtype == np.uint8


def test_same_seed_gives_identical_frames_and_other_seeds_differ():
    robots = [make_robot(), make_robot(Team.THEIRS, 2, -0.5, 0.4, -1.0)]
    lighting = LIGHTING_PROFILES['flicker']
    a = [render_frame(robots, (0.1, 0.1), lighting, np.random.default_rng(7)) for _ in range(2)]
    assert np.array_equal(a[0], a[1])
    b = render_frame(robots, (0.1, 0.1), lighting, np.random.default_rng(8))
    assert not np.array_equal(a[0], b)


@pytest.mark.parametrize('heading_rad', [0.0, 0.7, 2.5, -1.9, math.pi])
def test_markers_where_the_truth_says(heading_rad):
    robot = make_robot(heading_rad=heading_rad)
    image = draw_scene([robot], None)
    offset = appearance.MARKER_OFFSET_M
    front = pixel_of(robot.x_m + offset * math.cos(heading_rad),
                     robot.y_m + offset * math.sin(heading_rad))
    back = pixel_of(robot.x_m - offset * math.cos(heading_rad),
                    robot.y_m - offset * math.sin(heading_rad))
    assert colour_distance(image, *front, appearance.OUR_FRONT_MARKER_RGB) < 8
    assert colour_distance(image, *back, appearance.OUR_BACK_MARKER_RGB) < 8
    # between the markers' edges and the cover's end: black cover
    side = pixel_of(robot.x_m - 0.05 * math.sin(heading_rad),
                    robot.y_m + 0.05 * math.cos(heading_rad))
    assert colour_distance(image, *side, appearance.OUR_COVER_RGB) < 8


def test_a_team_wears_the_appearance_it_is_given():
    # opponents as the second roboroos team: black cover, red front and blue back markers
    robot = make_robot(Team.THEIRS, 2, -0.4, 0.3, 2.0)
    image = draw_scene([robot], None, appearances={Team.THEIRS: 'roboroos_b'})
    offset = appearance.MARKER_OFFSET_M
    front = pixel_of(-0.4 + offset * math.cos(2.0), 0.3 + offset * math.sin(2.0))
    back = pixel_of(-0.4 - offset * math.cos(2.0), 0.3 - offset * math.sin(2.0))
    assert colour_distance(image, *front, appearance.B_FRONT_MARKER_RGB) < 8
    assert colour_distance(image, *back, appearance.B_BACK_MARKER_RGB) < 8
    side = pixel_of(-0.4 - 0.05 * math.sin(2.0), 0.3 + 0.05 * math.cos(2.0))
    assert colour_distance(image, *side, appearance.OUR_COVER_RGB) < 8
    # ours as the scripted scheme: blue cover, yellow centre
    ours = draw_scene([make_robot()], None, appearances={Team.OURS: 'scripted'})
    assert colour_distance(ours, *pixel_of(0.3, -0.2), appearance.THEIR_MARKER_RGB) < 8
    with pytest.raises(RenderError, match='appearances'):
        draw_scene([], None, appearances={7: 'roboroos'})


def test_opponent_cover_and_marker_and_ball():
    robot = make_robot(Team.THEIRS, 3, -0.8, 0.5, 0.4)
    image = draw_scene([robot], (0.9, -0.3))
    assert colour_distance(image, *pixel_of(-0.8, 0.5), appearance.THEIR_MARKER_RGB) < 8
    corner_x = -0.8 + 0.06 * math.cos(0.4) - 0.0 * math.sin(0.4)
    corner_y = 0.5 + 0.06 * math.sin(0.4)
    assert colour_distance(image, *pixel_of(corner_x, corner_y), appearance.THEIR_COVER_RGB) < 8
    assert colour_distance(image, *pixel_of(0.9, -0.3), appearance.BALL_RGB) < 40


def test_static_scene_table_walls_goals():
    image = draw_scene([], None)
    assert colour_distance(image, *pixel_of(0.0, 0.0), appearance.FIELD_RGB) == 0
    wall_y = field.FIELD_WIDTH_M / 2.0 + field.WALL_THICKNESS_M / 2.0
    assert colour_distance(image, *pixel_of(0.5, wall_y), appearance.WALL_RGB) == 0
    goal_x = field.FIELD_LENGTH_M / 2.0 + field.GOAL_DEPTH_M / 2.0
    for sign in (-1, 1):
        assert colour_distance(image, *pixel_of(sign * goal_x, 0.0), appearance.GOAL_RGB) == 0
        # behind the table's end wall beside the goal: not goal floor
        assert colour_distance(image, *pixel_of(sign * goal_x, 0.5), appearance.GOAL_RGB) > 20


def test_sub_pixel_motion_moves_the_centroid():
    background = draw_scene([], None).astype(float)
    rows, cols = np.mgrid[0:CAMERA.height_px, 0:CAMERA.width_px]
    errors = []
    for step in range(6):
        x_m = 0.1 + step * CAMERA.metres_per_pixel / 5.0
        weight = np.abs(draw_scene([], (x_m, 0.2)).astype(float) - background).sum(axis=2)
        u = float((weight * (cols + 0.5)).sum() / weight.sum())
        errors.append(u - CAMERA.field_to_pixel(x_m, 0.2)[0])
    assert max(abs(e) for e in errors) < 0.05   # pixels


def test_lighting_level_gradient_and_noise():
    nominal = draw_scene([], None).astype(float)
    rng = np.random.default_rng(1)
    low = render_frame([], None, Lighting(level_ratio=0.4, noise_std=0.0), rng).astype(float)
    inside = nominal > 20
    ratio = low[inside] / nominal[inside]
    assert abs(float(np.median(ratio)) - 0.4) < 0.02
    grad = render_frame([], None, Lighting(gradient_ratio=0.5, noise_std=0.0), rng).astype(float)
    row = CAMERA.height_px // 2
    left, right = grad[row, 40, 1] / nominal[row, 40, 1], grad[row, 335, 1] / nominal[row, 335, 1]
    assert right > left + 0.3
    noisy = render_frame([], None, Lighting(noise_std=5.0), rng).astype(float)
    residual = (noisy - nominal)[inside & (nominal < 200)]
    assert abs(float(residual.std()) - 5.0) < 0.3
    assert abs(float(residual.mean())) < 0.2


@pytest.mark.parametrize('lighting', [Lighting(), Lighting(noise_std=0.0),
                                      Lighting(level_ratio=0.45, gradient_ratio=0.4,
                                               flicker_ratio=0.15, noise_std=10.0),
                                      Lighting(level_ratio=1.6, gradient_ratio=1.99)])
def test_lighting_is_the_module_docstring_formula_in_float32(lighting):
    """apply_lighting works in place and skips a gain of exactly 1; the pixels are still
    clip(round(colour * gain(u) + noise), 0, 255) computed step by step in float32."""
    image = draw_scene([make_robot(), make_robot(Team.THEIRS, 2, -0.4, 0.1)], (0.1, 0.2))
    got = camera_render.apply_lighting(image, lighting, np.random.default_rng(5))
    rng = np.random.default_rng(5)
    flicker = (rng.uniform(-lighting.flicker_ratio, lighting.flicker_ratio)
               if lighting.flicker_ratio > 0.0 else 0.0)
    ramp = np.linspace(-0.5, 0.5, CAMERA.width_px, dtype=np.float32)
    gain = np.float32(lighting.level_ratio * (1.0 + flicker)) * (
        np.float32(1.0) + np.float32(lighting.gradient_ratio) * ramp)
    value = image.astype(np.float32) * gain[None, :, None]
    if lighting.noise_std > 0.0:
        draws = np.frombuffer(rng.bytes(2 * image.size), dtype='<u2')
        noise = camera_render._normal_quantiles()[draws].reshape(image.shape)
        value = value + noise * np.float32(lighting.noise_std)
    expected = np.clip(np.rint(value), 0.0, 255.0).astype(np.uint8)
    assert np.array_equal(got, expected)


def test_flicker_changes_level_between_frames():
    rng = np.random.default_rng(3)
    lighting = Lighting(flicker_ratio=0.2, noise_std=0.0)
    means = [float(render_frame([], None, lighting, rng).mean()) for _ in range(10)]
    assert max(means) - min(means) > 5.0


def test_profiles_validate_and_bad_lighting_reported():
    for name in ('nominal', 'low', 'bright', 'gradient', 'flicker'):
        assert LIGHTING_PROFILES[name].validate() == []
    assert LIGHTING_PROFILES['low'].level_ratio == pytest.approx(0.4)
    assert LIGHTING_PROFILES['bright'].level_ratio == pytest.approx(1.3)
    assert Lighting(level_ratio=float('nan')).validate()
    assert Lighting(noise_std=-1.0).validate()


def test_bad_robot_rejected():
    with pytest.raises(RenderError):
        draw_scene([make_robot(team='blue')], None)
    with pytest.raises(RenderError):
        draw_scene([make_robot(x_m=float('nan'))], None)


def _whole_canvas_scene(robots, ball_xy_m, camera=camera_render.DEFAULT_CAMERA):
    """The straightforward rendering: draw everything on the whole canvas, average it all."""
    canvas = camera_render._background(camera).copy()
    looks = camera_render.team_appearances(None)
    for robot in robots:
        camera_render._draw_robot(canvas, camera, robot, looks[Team(robot.team)])
    if ball_xy_m is not None:
        camera_render._fill_disc(canvas, camera, ball_xy_m[0], ball_xy_m[1],
                                 field.BALL_RADIUS_M, appearance.BALL_RGB)
    return cv2.resize(canvas, (camera.width_px, camera.height_px), interpolation=cv2.INTER_AREA)


def test_redrawing_only_around_objects_gives_the_whole_canvas_pixels():
    rng = np.random.default_rng(7)
    scenes = []
    for k in range(150):
        robots = [RobotPose(Team(int(rng.integers(0, 2))), i, float(rng.uniform(-1.7, 1.7)),
                            float(rng.uniform(-1.0, 1.0)), float(rng.uniform(-3.2, 3.2)))
                  for i in range(int(rng.integers(0, 11)))]
        if len(robots) > 1 and k % 3 == 0:      # touching covers: drawing order matters
            robots[1] = RobotPose(robots[1].team, 1, robots[0].x_m + 0.05, robots[0].y_m, 0.4)
        ball = (float(rng.uniform(-1.6, 1.6)), float(rng.uniform(-0.95, 0.95))) if k % 4 else None
        scenes.append((robots, ball))
    corner = [RobotPose(Team.OURS, 0, -1.55, 0.86, 0.7), RobotPose(Team.THEIRS, 1, 1.56, -0.87, 2)]
    scenes += [(corner, (1.56, 0.87)), ([], None), (corner, None)]
    for robots, ball in scenes:
        assert np.array_equal(camera_render.draw_scene(robots, ball),
                              _whole_canvas_scene(robots, ball))


def test_objects_far_off_the_table_are_not_drawn_and_do_not_break_the_renderer():
    far = [RobotPose(Team.OURS, 0, 1e308, -1e308, 0.0), RobotPose(Team.THEIRS, 1, -3e5, 2.0, 1.0)]
    image = camera_render.draw_scene(far, (0.0, 1e308))
    assert np.array_equal(image, camera_render.draw_scene([], None))
    with pytest.raises(camera_render.RenderError, match='non-finite'):
        camera_render.draw_scene([RobotPose(Team.OURS, 2, 5e3, float('nan'), 0.0)], None)
