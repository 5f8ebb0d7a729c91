"""Stage by stage tests of the vision core on images with known answers (paper section 2.2)."""
import math
from dataclasses import replace

import cv2
import numpy as np
import pytest

from roboroos_common import appearance
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import RobotPose, Team
from roboroos_sim.camera_render import Lighting, render_frame
from roboroos_vision.lighting import estimate_light, nominal_light
from roboroos_vision.regions import (
    RegionConfig,
    _mean_rgb,
    _sized_components,
    _subpixel_centroid,
    detect_ours_in_region,
    find_ball,
    find_markers,
    find_opponents,
    grow_region,
    prepare_frame,
    solid_mask,
)

CAMERA = CameraModel()
QUIET = Lighting(noise_std=1.0)
CONFIG = RegionConfig()


def make_field_image() -> np.ndarray:
    image = np.empty((CAMERA.height_px, CAMERA.width_px, 3), dtype=np.uint8)
    image[:] = appearance.FIELD_RGB
    return image


def render(robots, ball=None, lighting=QUIET, seed=0) -> np.ndarray:
    return render_frame(robots, ball, lighting, np.random.default_rng(seed), CAMERA)


def prepared(image, adaptive=True, config=CONFIG):
    light = estimate_light(image) if adaptive else nominal_light(image.shape[1])
    return prepare_frame(image, light, config)


def detect_one(image, x_m, y_m, adaptive=True, config=CONFIG):
    frame = prepared(image, adaptive, config)
    region = grow_region(frame, CAMERA.field_to_pixel(x_m, y_m), 20.0, config)
    assert region is not None, 'no stage-1 region at the robot'
    detections = detect_ours_in_region(frame, region, config, CAMERA)
    assert len(detections) == 1, f'expected one robot, got {detections}'
    return detections[0]


def test_neighbour_filter_keeps_a_solid_blob_and_drops_a_thin_streak():
    mask = np.zeros((60, 80), dtype=np.uint8)
    mask[10:24, 10:28] = 1          # 18 x 14 px: a robot's cover
    mask[40:42, 5:75] = 1           # 2 px wide, 70 px long: a cable or a shadow line
    solid = solid_mask(mask, CONFIG.min_neighbours)
    assert solid[12:22, 12:26].all(), 'the blob interior must survive'
    assert not solid[40:42, :].any(), 'the streak must be rejected'


def test_stage_one_grows_a_cover_but_not_a_streak():
    image = make_field_image()
    image[100:114, 100:118] = appearance.OUR_COVER_RGB
    image[50:53, 20:120] = appearance.OUR_COVER_RGB   # a 3 px dark streak
    frame = prepared(image)
    region = grow_region(frame, (109.0, 107.0), 20.0, CONFIG)
    assert region is not None
    assert 150 <= region.area_px <= 252
    assert abs(region.centroid_uv[0] - 109.0) < 0.5 and abs(region.centroid_uv[1] - 107.0) < 0.5
    assert grow_region(frame, (70.0, 51.5), 20.0, CONFIG) is None


def test_markers_found_and_front_told_from_back():
    image = render([RobotPose(Team.OURS, 0, 0.3, 0.2, 0.0)])
    frame = prepared(image)
    region = grow_region(frame, CAMERA.field_to_pixel(0.3, 0.2), 20.0, CONFIG)
    markers = sorted(find_markers(frame, region, CONFIG, CAMERA), key=lambda m: m.u)
    assert [m.kind for m in markers] == ['back', 'front']   # heading +x: front on the right
    offset_px = appearance.MARKER_OFFSET_M / CAMERA.metres_per_pixel
    centre_u, _ = CAMERA.field_to_pixel(0.3, 0.2)
    assert markers[1].u == pytest.approx(centre_u + offset_px, abs=0.1)
    assert markers[0].u == pytest.approx(centre_u - offset_px, abs=0.1)


def test_swapped_prototypes_swap_front_and_back():
    config = RegionConfig(front_prototype_rgb=appearance.OUR_BACK_MARKER_RGB,
                          back_prototype_rgb=appearance.OUR_FRONT_MARKER_RGB)
    image = render([RobotPose(Team.OURS, 0, 0.0, 0.0, 0.0)])
    detection = detect_one(image, 0.0, 0.0, config=config)
    assert abs(abs(detection.heading_rad) - math.pi) < math.radians(1.0)


@pytest.mark.parametrize('heading_deg', [30.0, 120.0, -150.0, -60.0, 0.0, 90.0, 180.0, -90.0])
def test_heading_right_in_all_four_quadrants(heading_deg):
    heading = math.radians(heading_deg)
    image = render([RobotPose(Team.OURS, 0, -0.4, 0.25, heading)])
    detection = detect_one(image, -0.4, 0.25)
    assert abs(math.remainder(detection.heading_rad - heading, 2 * math.pi)) < math.radians(1.0)
    assert math.hypot(detection.x_m + 0.4, detection.y_m - 0.25) < 0.001


def test_subpixel_centroid_follows_a_third_of_a_pixel_shift():
    shift_m = CAMERA.metres_per_pixel / 3.0
    base = detect_one(render([RobotPose(Team.OURS, 0, 0.1, 0.0, 0.4)]), 0.1, 0.0)
    moved = detect_one(render([RobotPose(Team.OURS, 0, 0.1 + shift_m, 0.0, 0.4)]), 0.1 + shift_m,
                       0.0)
    assert moved.x_m - base.x_m == pytest.approx(shift_m, abs=0.05 * CAMERA.metres_per_pixel)
    plain = RegionConfig(subpixel=False)
    coarse = detect_one(render([RobotPose(Team.OURS, 0, 0.1 + shift_m, 0.0, 0.4)]), 0.1 + shift_m,
                        0.0, config=plain)
    assert abs(moved.x_m - 0.1 - shift_m) < abs(coarse.x_m - 0.1 - shift_m) + 1e-4


@pytest.mark.parametrize('level', [0.4, 0.7, 1.0, 1.3])
def test_adaptive_thresholds_work_from_40_to_130_percent_light(level):
    image = render([RobotPose(Team.OURS, 0, 0.5, -0.3, 2.0)], lighting=Lighting(level_ratio=level))
    detection = detect_one(image, 0.5, -0.3)
    assert math.hypot(detection.x_m - 0.5, detection.y_m + 0.3) < 0.002
    assert abs(math.remainder(detection.heading_rad - 2.0, 2 * math.pi)) < math.radians(2.0)


@pytest.mark.parametrize('heading', [0.0, 1.2, 2.5, -2.0])
def test_saturated_markers_and_ball_found_at_a_steep_gradients_bright_edge(heading):
    """Gradient 1.5 (steep_gradient): at x = 1.2 m the gain is about 1.6 and the camera clips
    the markers' bright channels at 255; compared with the unclipped prototypes the cyan
    marker was 137 from its own, beyond marker_max_distance_rgb, and the ball's 2 r > 3 g
    failed on the clipped red."""
    lighting = Lighting(gradient_ratio=1.5)
    image = render([RobotPose(Team.OURS, 0, 1.2, -0.3, heading)], ball=(1.25, 0.3),
                   lighting=lighting)
    detection = detect_one(image, 1.2, -0.3)
    assert math.hypot(detection.x_m - 1.2, detection.y_m + 0.3) < 0.002
    assert abs(math.remainder(detection.heading_rad - heading, 2 * math.pi)) < math.radians(2.0)
    ball = find_ball(prepared(image), CONFIG, camera=CAMERA)
    assert ball is not None and math.hypot(ball.x_m - 1.25, ball.y_m - 0.3) < 0.002


def test_fixed_threshold_fails_in_low_light_where_adaptive_succeeds():
    image = render([RobotPose(Team.OURS, 0, 0.5, -0.3, 2.0)], lighting=Lighting(level_ratio=0.4))
    frame = prepared(image, adaptive=False)
    region = grow_region(frame, CAMERA.field_to_pixel(0.5, -0.3), 20.0, CONFIG)
    found = [] if region is None else detect_ours_in_region(frame, region, CONFIG, CAMERA)
    assert not found, 'at 40 % light the table is darker than the nominal threshold'
    detect_one(image, 0.5, -0.3, adaptive=True)


def test_light_estimate_follows_a_gradient():
    image = render([], lighting=Lighting(gradient_ratio=0.5, noise_std=2.0))
    light = estimate_light(image)
    assert light.gain_per_column[0] == pytest.approx(0.75, abs=0.03)
    assert light.gain_per_column[-1] == pytest.approx(1.25, abs=0.03)


def test_touching_robots_in_one_region_are_both_found():
    a = RobotPose(Team.OURS, 0, 0.0, 0.0, 0.0)
    b = RobotPose(Team.OURS, 1, 0.0, 0.125, 0.0)        # side by side, 5 mm between covers
    image = render([a, b])
    frame = prepared(image)
    region = grow_region(frame, CAMERA.field_to_pixel(0.0, 0.06), 25.0, CONFIG)
    detections = detect_ours_in_region(frame, region, CONFIG, CAMERA)
    found = sorted(round(d.y_m, 3) for d in detections)
    assert found == [0.0, 0.125]


def test_opponent_found_by_its_markings():
    image = render([RobotPose(Team.THEIRS, 0, -0.7, 0.4, 0.5),
                    RobotPose(Team.OURS, 0, 0.7, 0.0, 0.0)])
    opponents = find_opponents(prepared(image), CONFIG, CAMERA)
    assert len(opponents) == 1
    assert math.hypot(opponents[0].x_m + 0.7, opponents[0].y_m - 0.4) < 0.001
    error = abs(math.remainder(opponents[0].heading_rad - 0.5, math.pi))
    assert min(error, math.pi - error) < math.radians(3.0)


def test_ball_found_by_its_colour():
    image = render([RobotPose(Team.OURS, 0, 0.0, 0.0, 0.0)], ball=(0.31, -0.22))
    ball = find_ball(prepared(image), CONFIG, camera=CAMERA)
    assert ball is not None
    assert math.hypot(ball.x_m - 0.31, ball.y_m + 0.22) < 0.001
    assert find_ball(prepared(render([])), CONFIG, camera=CAMERA) is None


def test_covers_and_opponents_found_in_dim_noisy_flickering_light():
    """Issue 20's 'everything at once' (level 0.45, gradient 0.4, flicker 0.15, noise 10), in
    the darker half: single pixels scatter across the thresholds, the box mean does not."""
    lighting = Lighting(level_ratio=0.45, gradient_ratio=0.4, flicker_ratio=0.15, noise_std=10.0)
    rng = np.random.default_rng(7)
    for seed in range(20):
        x_m, y_m = rng.uniform(-1.2, -0.2), rng.uniform(-0.6, 0.6)
        heading = rng.uniform(-math.pi, math.pi)
        ours = RobotPose(Team.OURS, 0, x_m, y_m, heading)
        theirs = RobotPose(Team.THEIRS, 0, x_m + 0.3 * math.copysign(1.0, -x_m - 0.7),
                           -y_m, heading)
        image = render([ours, theirs], lighting=lighting, seed=seed)
        found = detect_one(image, x_m, y_m)
        assert math.hypot(found.x_m - x_m, found.y_m - y_m) < 0.005
        opponents = find_opponents(prepared(image), CONFIG, CAMERA)
        assert [round(o.x_m - theirs.x_m, 2) for o in opponents] == [0.0], f'frame {seed}'


def _dark_edge_opponents_found(config: RegionConfig, renders: int = 30) -> tuple[int, int]:
    """(opponents found within 10 mm, false ones) over renders of one opponent and one of ours
    at the dark edge of eval_vision's dim_gradient (level 0.6, gradient 1.5, flicker 0.15,
    noise 10: 13-30 % of the light there)."""
    lighting = Lighting(level_ratio=0.6, gradient_ratio=1.5, flicker_ratio=0.15, noise_std=10.0)
    rng = np.random.default_rng(11)
    found = false = 0
    for seed in range(renders):
        x_m, y_m = rng.uniform(-1.25, -1.0), rng.uniform(-0.6, 0.6)
        heading = rng.uniform(-math.pi, math.pi)
        image = render([RobotPose(Team.THEIRS, 0, x_m, y_m, heading),
                        RobotPose(Team.OURS, 0, x_m + 0.25, -y_m, heading)],
                       lighting=lighting, seed=seed)
        for opponent in find_opponents(prepared(image), config, CAMERA):
            if math.hypot(opponent.x_m - x_m, opponent.y_m - y_m) < 0.01:
                found += 1
            else:
                false += 1
    return found, false


def test_opponents_found_at_a_dim_gradients_dark_edge():
    """blue_margin 25 (of the cover's 80): at 13-30 % of the light the cover's blue excess is
    10-24 under noise sigma 10, and a margin of 40 x gain missed opponents there (issue 20,
    dim_gradient theirs 99.55 % on 10 000 frames, every miss at x < -0.9 m)."""
    found, false = _dark_edge_opponents_found(CONFIG)
    assert (found, false) == (30, 0)
    old_found, _ = _dark_edge_opponents_found(replace(CONFIG, blue_margin=40.0))
    assert old_found < found


def test_sized_components_match_opencvs_stats():
    """_sized_components (find_opponents' whole-image pass) gives OpenCV's labels, and the
    boxes of exactly the components in the size range, on a noisy opponents' mask."""
    lighting = Lighting(level_ratio=0.45, gradient_ratio=0.4, flicker_ratio=0.15, noise_std=10.0)
    image = render([RobotPose(Team.THEIRS, i, -1.0 + 0.5 * i, 0.3, 0.4 * i) for i in range(5)]
                   + [RobotPose(Team.OURS, 0, 0.2, -0.3, 0.0)], lighting=lighting, seed=3)
    frame = prepared(image)
    r, g, b = frame.channels
    mask = solid_mask((np.subtract(b, np.maximum(r, g), dtype=np.int16) > 8).astype(np.uint8),
                      3)
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask, connectivity=8,
                                                               ltype=cv2.CV_16U)
    sized_labels, boxes = _sized_components(mask, 100, 600)
    assert np.array_equal(sized_labels, labels)
    expected = [(label, *(int(v) for v in stats[label, :4])) for label in range(1, count)
                if 100 <= stats[label, cv2.CC_STAT_AREA] <= 600]
    assert len(expected) == 5
    assert boxes == expected
    assert _sized_components(np.zeros((5, 5), np.uint8), 1, 10)[1] == []


def test_mean_rgb_is_numpys_float32_mean_bit_for_bit():
    """_mean_rgb replaces pixels.mean(axis=0) in stage 2: the same float32 sums, the same
    division and rounding, so every marker's colour (and the tracker's output) is unchanged."""
    rng = np.random.default_rng(7)
    for count in list(range(1, 70)) + [97, 128, 500]:
        pixels = (rng.random((count, 3)) * 300.0).astype(np.float32)
        assert _mean_rgb(pixels) == tuple(float(c) for c in pixels.mean(axis=0)), count


def _centroid_steps(rgb, u, v, radius_px, row, base, steps):
    """The sub-pixel centroid's refinement written out step by step, every step taken."""
    coverage = np.clip((rgb - np.float32(base)) @ row, 0.0, 1.0)
    cols = np.arange(rgb.shape[1], dtype=np.float32) + 0.5
    rows = np.arange(rgb.shape[0], dtype=np.float32) + 0.5
    for _ in range(steps):
        near = (cols[None, :] - np.float32(u)) ** 2 + (rows[:, None] - np.float32(v)) ** 2 \
            <= radius_px ** 2
        weights = coverage * near
        weight = float(weights.sum())
        u = float(weights.sum(axis=0) @ cols) / weight
        v = float(weights.sum(axis=1) @ rows) / weight
    return u, v, weight


def test_subpixel_centroid_stops_when_its_disc_repeats_with_the_values_of_every_step():
    """The refinement stops once a step's disc holds the same pixels as the step before
    (a fixed point): the result must be the one all the requested steps give, whether the
    start is near (the disc repeats at once) or 2 px off (it moves first)."""
    base, target = (18.0, 18.0, 18.0), (240.0, 200.0, 40.0)
    rgb = np.empty((24, 24, 3), dtype=np.float32)
    rgb[:] = base
    yy, xx = np.mgrid[0:24, 0:24] + 0.5
    # a disc of radius 3 px at (11.3, 12.6), each pixel's colour mixed by its coverage
    coverage = np.clip(3.5 - np.hypot(xx - 11.3, yy - 12.6), 0.0, 1.0)
    rgb += coverage[..., None] * (np.float32(target) - np.float32(base))
    direction = np.subtract(target, base).astype(np.float32)
    row = direction / float(direction @ direction)
    for start in ((11.5, 12.5), (9.4, 14.1)):
        for steps in (1, 2, 3, 6):
            found = _subpixel_centroid(rgb, None, float(start[0]), float(start[1]), 4.5, row,
                                       base, iterations=steps)
            expected = _centroid_steps(rgb, start[0], start[1], 4.5, row, base, steps)
            assert found == pytest.approx(expected, abs=1e-5), (start, steps)
        assert math.hypot(found[0] - 11.3, found[1] - 12.6) < 0.05
