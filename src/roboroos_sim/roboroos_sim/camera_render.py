"""Overhead colour CCD image of the field (paper 2.2: 376x217 RGB at 25 Hz), numpy/OpenCV only.

render_frame() draws what a camera straight above the field centre sees: the green table, the
white walls (a band WALL_THICKNESS_M wide around the table, seen from above), the corner panels,
the goal boxes (GOAL_DEPTH_M deep, GOAL_WIDTH_M wide, walled) behind each goal line, the robots'
covers with their markers (roboroos_common.appearance; robots are vocabulary.RobotPose, the team a
vocabulary.Team) and the orange ball. Each team wears the appearance it is given (`appearances`,
{Team: name in appearance.APPEARANCES}; by default ours 'roboroos', theirs 'scripted'): a team
against team match draws the opponents as 'roboroos_b' (docs/vision.md, "Team against team").
Geometry comes from roboroos_common.field; field metres map to pixels with
roboroos_common.camera_model.

Anti-aliasing: the scene is drawn SUPERSAMPLE times larger with sub-pixel vertex coordinates
(OpenCV's `shift` fixed point, anti-aliased edges) and box-averaged down to the camera size, so each
pixel holds (very nearly) the area-weighted colour of what it covers and a shift of a fraction of
a pixel changes the image: the tracker's sub-pixel centroids depend on it.

Lighting is applied after drawing, in this order (all factors multiply the RGB values):
    gain(u) = level_ratio * (1 + flicker) * (1 + gradient_ratio * (u / (W - 1) - 1/2))
    flicker ~ U(-flicker_ratio, +flicker_ratio), drawn once per frame
    pixel   = clip(round(colour * gain(u) + N(0, noise_std^2)), 0, 255)
so gradient_ratio is the fractional brightness difference between the right and the left edge,
centred so that the mean level stays level_ratio. The Gaussian noise is drawn by inverse-CDF
lookup: 16 random bits per value index a table of the 65536 standard-normal quantiles (tails cut
at 4.3 sigma), four times cheaper than numpy's normal generator on a 376x217x3 frame. All
randomness comes from the caller's rng: the same seed gives identical frames.
"""
import statistics
import threading
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache

import cv2
import numpy as np

from roboroos_common import appearance, camera_model, field
from roboroos_common.vocabulary import RobotPose, Team

CameraModel = camera_model.CameraModel
DEFAULT_CAMERA = CameraModel()

SUPERSAMPLE = 4          # drawing resolution / camera resolution (per axis)
_SHIFT_BITS = 4          # OpenCV fixed-point fraction bits for vertex coordinates
FLOOR_RGB = (60, 60, 60)  # the hall floor outside the walls


class RenderError(ValueError):
    """A scene that cannot be drawn (unknown team, non-finite pose, invalid lighting)."""


@dataclass(frozen=True)
class Lighting:
    """Illumination and sensor noise of one camera setting (ratios are unitless)."""

    level_ratio: float = 1.0      # overall brightness relative to nominal
    gradient_ratio: float = 0.0   # brightness(right edge) - brightness(left edge), fraction
    flicker_ratio: float = 0.0    # amplitude of the per-frame random level change, fraction
    noise_std: float = 2.0        # Gaussian sensor noise, 0-255 units

    def validate(self) -> list[str]:
        """Errors in the values (empty when usable)."""
        errors = []
        if not (np.isfinite(self.level_ratio) and self.level_ratio >= 0.0):
            errors.append(f'level_ratio {self.level_ratio} must be >= 0')
        if not (np.isfinite(self.gradient_ratio) and abs(self.gradient_ratio) < 2.0):
            errors.append(f'gradient_ratio {self.gradient_ratio} must be in (-2, 2)')
        if not (np.isfinite(self.flicker_ratio) and 0.0 <= self.flicker_ratio < 1.0):
            errors.append(f'flicker_ratio {self.flicker_ratio} must be in [0, 1)')
        if not (np.isfinite(self.noise_std) and self.noise_std >= 0.0):
            errors.append(f'noise_std {self.noise_std} must be >= 0')
        return errors


LIGHTING_PROFILES: dict[str, Lighting] = {
    'nominal': Lighting(),
    'low': Lighting(level_ratio=0.4),                 # the Singapore hall (paper 4.4)
    'bright': Lighting(level_ratio=1.3),
    'gradient': Lighting(gradient_ratio=0.5),
    'flicker': Lighting(flicker_ratio=0.15),
    'low_noisy': Lighting(level_ratio=0.4, noise_std=6.0),
}


@lru_cache(maxsize=1)
def _normal_quantiles() -> np.ndarray:
    unit = statistics.NormalDist()
    return np.array([unit.inv_cdf((k + 0.5) / 65536.0) for k in range(65536)], dtype=np.float32)


@lru_cache(maxsize=8)
def _scaled_quantiles(noise_std: float) -> np.ndarray:
    """The quantile table times noise_std, each entry rounded to float32 as the product of a
    drawn sample and noise_std is: scaling the table or the samples gives the same values."""
    return _normal_quantiles() * np.float32(noise_std)


def _gaussian_noise(rng: np.random.Generator, shape: tuple[int, ...],
                    noise_std: float = 1.0) -> np.ndarray:
    """Normal float32 samples of the given shape, standard deviation noise_std (see the module
    docstring)."""
    count = int(np.prod(shape))
    # 16 bits a value from the generator's raw 64-bit words, little-endian: the same bits as
    # rng.bytes(2 * count) when that is a whole number of words (a 376x217x3 frame is), drawn
    # in half the time (bytes() goes through integers() and two copies; 116 against 231 us a
    # frame, measured 2026-12-25)
    words = rng.bit_generator.random_raw((2 * count + 7) // 8)
    indices = words.astype('<u8', copy=False).view('<u2')[:count]
    table = _normal_quantiles() if noise_std == 1.0 else _scaled_quantiles(noise_std)
    return table.take(indices).reshape(shape)


def _to_fixed(camera: CameraModel, points_m: np.ndarray) -> np.ndarray:
    """Field points (N, 2) in metres -> OpenCV fixed-point supersampled pixel coordinates.

    OpenCV puts integer coordinates at pixel centres; supersampled pixel k covers camera
    coordinates [k/S, (k+1)/S), so camera coordinate u sits at supersampled u*S - 1/2.
    """
    u = camera.width_px / 2.0 + points_m[:, 0] / camera.metres_per_pixel
    v = camera.height_px / 2.0 - points_m[:, 1] / camera.metres_per_pixel
    scale = float(1 << _SHIFT_BITS)
    fixed = np.empty((points_m.shape[0], 2), dtype=np.int32)
    fixed[:, 0] = np.rint((u * SUPERSAMPLE - 0.5) * scale)
    fixed[:, 1] = np.rint((v * SUPERSAMPLE - 0.5) * scale)
    return fixed


def _fill_polygon(canvas: np.ndarray, camera: CameraModel, points_m, rgb) -> None:
    pts = _to_fixed(camera, np.asarray(points_m, dtype=np.float64))
    cv2.fillPoly(canvas, [pts], rgb, lineType=cv2.LINE_AA, shift=_SHIFT_BITS)


def _fill_rect(canvas, camera, x0_m, y0_m, x1_m, y1_m, rgb) -> None:
    _fill_polygon(canvas, camera, [(x0_m, y0_m), (x1_m, y0_m), (x1_m, y1_m), (x0_m, y1_m)], rgb)


def _fill_disc(canvas, camera: CameraModel, x_m: float, y_m: float, radius_m: float,
               rgb) -> None:
    centre = _to_fixed(camera, np.array([[x_m, y_m]]))[0]
    radius = int(round(radius_m / camera.metres_per_pixel * SUPERSAMPLE * (1 << _SHIFT_BITS)))
    cv2.circle(canvas, (int(centre[0]), int(centre[1])), radius, rgb, thickness=-1,
               lineType=cv2.LINE_AA, shift=_SHIFT_BITS)


@lru_cache(maxsize=4)
def _background(camera: CameraModel) -> np.ndarray:
    """The static scene (floor, walls, corner panels, goals, table), supersampled, read-only."""
    canvas = np.empty((camera.height_px * SUPERSAMPLE, camera.width_px * SUPERSAMPLE, 3),
                      dtype=np.uint8)
    canvas[:] = FLOOR_RGB
    half_l = field.HALF_LENGTH_M
    half_w = field.HALF_WIDTH_M
    wall = field.WALL_THICKNESS_M
    goal_half_w = field.GOAL_WIDTH_M / 2.0
    depth = field.GOAL_DEPTH_M
    # Walls: the outer rectangle of the wall band, then the goal boxes with their own walls.
    _fill_rect(canvas, camera, -half_l - wall, -half_w - wall, half_l + wall, half_w + wall,
               appearance.WALL_RGB)
    for sign in (-1.0, 1.0):
        back = sign * (half_l + depth)
        _fill_rect(canvas, camera, sign * half_l, -goal_half_w - wall, back + sign * wall,
                   goal_half_w + wall, appearance.WALL_RGB)
        _fill_rect(canvas, camera, sign * half_l, -goal_half_w, back, goal_half_w,
                   appearance.GOAL_RGB)
    _fill_rect(canvas, camera, -half_l, -half_w, half_l, half_w, appearance.FIELD_RGB)
    # Corner panels: triangles across each corner, legs CORNER_PANEL_LEG_M along each wall.
    leg = field.CORNER_PANEL_LEG_M
    for sx in (-1.0, 1.0):
        for sy in (-1.0, 1.0):
            cx, cy = sx * half_l, sy * half_w
            _fill_polygon(canvas, camera,
                          [(cx, cy), (cx - sx * leg, cy), (cx, cy - sy * leg)],
                          appearance.WALL_RGB)
    canvas.setflags(write=False)
    return canvas


def _cover_corners(robot: RobotPose) -> np.ndarray:
    c, s = np.cos(robot.heading_rad), np.sin(robot.heading_rad)
    half_l, half_w = field.ROBOT_LENGTH_M / 2.0, field.ROBOT_WIDTH_M / 2.0
    local = np.array([(half_l, half_w), (-half_l, half_w), (-half_l, -half_w), (half_l, -half_w)])
    rotation = np.array([[c, -s], [s, c]])
    return local @ rotation.T + np.array([robot.x_m, robot.y_m])


def _check_robot(robot: RobotPose) -> Team:
    """The robot's team, after checking it can be drawn.

    Raises:
        RenderError: an unknown team or a non-finite pose.
    """
    try:
        team = Team(robot.team)
    except ValueError:
        raise RenderError(f'robot team {robot.team!r} must be Team.OURS or Team.THEIRS') from None
    values = (robot.x_m, robot.y_m, robot.heading_rad)
    if not all(np.isfinite(v) for v in values):
        raise RenderError(f'robot {team.label} {robot.robot_id}: non-finite pose {values}')
    return team


def _draw_robot(canvas: np.ndarray, camera: CameraModel, robot: RobotPose,
                look: appearance.TeamAppearance) -> None:
    c, s = np.cos(robot.heading_rad), np.sin(robot.heading_rad)
    _fill_polygon(canvas, camera, _cover_corners(robot), look.cover_rgb)
    if look.has_heading_markers:
        offset = appearance.MARKER_OFFSET_M
        _fill_disc(canvas, camera, robot.x_m + offset * c, robot.y_m + offset * s,
                   appearance.MARKER_RADIUS_M, look.front_marker_rgb)
        _fill_disc(canvas, camera, robot.x_m - offset * c, robot.y_m - offset * s,
                   appearance.MARKER_RADIUS_M, look.back_marker_rgb)
    else:
        _fill_disc(canvas, camera, robot.x_m, robot.y_m, appearance.THEIR_MARKER_RADIUS_M,
                   look.centre_marker_rgb)


def team_appearances(appearances: Mapping | None) -> dict:
    """{Team: TeamAppearance} for every team: the given names over DEFAULT_APPEARANCES.

    Raises:
        RenderError: a key that is not a Team or a name not in appearance.APPEARANCES.
    """
    names = dict(appearance.DEFAULT_APPEARANCES)
    for team, name in (appearances or {}).items():
        if team not in set(Team):
            raise RenderError(f'appearances: key {team!r} must be Team.OURS or Team.THEIRS')
        team = Team(team)
        errors = appearance.appearance_errors(name, f'appearances[{team.label}]')
        if errors:
            raise RenderError(errors[0])
        names[team] = name
    return {team: appearance.APPEARANCES[name] for team, name in names.items()}


def draw_scene(robots: Sequence[RobotPose], ball_xy_m: tuple[float, float] | None,
               camera: CameraModel = DEFAULT_CAMERA,
               appearances: Mapping | None = None) -> np.ndarray:
    """The noiseless, nominally lit image (H, W, 3) uint8 RGB of the scene.

    Args:
        appearances: {Team: appearance name} (render_frame).

    Raises:
        RenderError: a robot has an unknown team or a non-finite pose, or an appearance is
            unknown.
    """
    looks = team_appearances(appearances)
    canvas = _scene_canvas(camera)
    with canvas.lock:
        return canvas.draw(robots, ball_xy_m, looks)


# Drawn objects reach at most this far from their centre (m): a cover's half diagonal is
# 0.096 m, the markers lie inside it, the ball's radius is 0.021 m.
_ROBOT_REACH_M = 0.1
_AA_MARGIN_PX = 2 * SUPERSAMPLE     # anti-aliased edges, in supersampled pixels


class _SceneCanvas:
    """One camera's supersampled canvas, redrawn only where objects are.

    Drawing the whole supersampled scene and box-averaging it down costs 1.7 ms a frame, nearly
    all in copying the static background and averaging it again. Each output pixel is the mean
    of its own SUPERSAMPLE x SUPERSAMPLE block, so only the blocks around this frame's objects
    need averaging (the rest is the averaged background, kept once), and only the blocks drawn
    last frame need the background back. The pixels are the same as drawing and averaging the
    whole canvas (tests/unit/test_camera_render.py compares them).
    """

    def __init__(self, camera: CameraModel):
        self.lock = threading.Lock()
        self._camera = camera
        self._background = _background(camera)
        self._canvas = self._background.copy()
        self._small_background = cv2.resize(self._background, (camera.width_px,
                                                               camera.height_px),
                                             interpolation=cv2.INTER_AREA)
        self._dirty: list[tuple[int, int, int, int]] = []

    def _block(self, x_m: float, y_m: float,
               reach_m: float) -> tuple[int, int, int, int] | None:
        """The whole blocks (output pixels x0, y0, x1, y1) a disc of reach_m at (x, y) touches;
        None when it lies entirely outside the image (nothing to draw: a pose far off the table,
        from a hostile message, would also overflow the drawing's fixed-point coordinates)."""
        camera = self._camera
        u = camera.width_px / 2.0 + x_m / camera.metres_per_pixel
        v = camera.height_px / 2.0 - y_m / camera.metres_per_pixel
        reach_px = reach_m / camera.metres_per_pixel + _AA_MARGIN_PX / SUPERSAMPLE
        if not (-reach_px < u < camera.width_px + reach_px
                and -reach_px < v < camera.height_px + reach_px):
            return None
        x0 = max(0, int(np.floor(u - reach_px)))
        y0 = max(0, int(np.floor(v - reach_px)))
        x1 = min(camera.width_px, int(np.ceil(u + reach_px)) + 1)
        y1 = min(camera.height_px, int(np.ceil(v + reach_px)) + 1)
        return x0, y0, max(x0, x1), max(y0, y1)

    def draw(self, robots: Sequence[RobotPose], ball_xy_m, looks: dict) -> np.ndarray:
        canvas, background, s = self._canvas, self._background, SUPERSAMPLE
        for x0, y0, x1, y1 in self._dirty:
            canvas[y0 * s:y1 * s, x0 * s:x1 * s] = background[y0 * s:y1 * s, x0 * s:x1 * s]
        drawn: list[tuple[int, int, int, int]] = []
        try:
            for robot in robots:
                team = _check_robot(robot)
                block = self._block(robot.x_m, robot.y_m, _ROBOT_REACH_M)
                if block is not None:
                    _draw_robot(canvas, self._camera, robot, looks[team])
                    drawn.append(block)
            if ball_xy_m is not None and all(np.isfinite(v) for v in ball_xy_m):
                x_m, y_m = float(ball_xy_m[0]), float(ball_xy_m[1])
                block = self._block(x_m, y_m, field.BALL_RADIUS_M)
                if block is not None:
                    _fill_disc(canvas, self._camera, x_m, y_m, field.BALL_RADIUS_M,
                               appearance.BALL_RGB)
                    drawn.append(block)
        finally:
            self._dirty = drawn
        image = self._small_background.copy()
        for x0, y0, x1, y1 in drawn:
            if x1 > x0 and y1 > y0:
                image[y0:y1, x0:x1] = cv2.resize(canvas[y0 * s:y1 * s, x0 * s:x1 * s],
                                                 (x1 - x0, y1 - y0),
                                                 interpolation=cv2.INTER_AREA)
        return image


@lru_cache(maxsize=4)
def _scene_canvas(camera: CameraModel) -> _SceneCanvas:
    return _SceneCanvas(camera)


def apply_lighting(image: np.ndarray, lighting: Lighting, rng: np.random.Generator) -> np.ndarray:
    """Lighting (level, gradient, flicker) and sensor noise applied to a nominal image, clipped."""
    height, width = image.shape[:2]
    flicker = 0.0
    if lighting.flicker_ratio > 0.0:
        flicker = rng.uniform(-lighting.flicker_ratio, lighting.flicker_ratio)
    ramp = np.linspace(-0.5, 0.5, width, dtype=np.float32) if width > 1 else np.zeros(1, np.float32)
    gain = np.float32(lighting.level_ratio * (1.0 + flicker)) * (
        np.float32(1.0) + np.float32(lighting.gradient_ratio) * ramp)
    # in place, one pass each: a gain of exactly 1 leaves every value as it is. Clipped to
    # 0..255 before rounding, with float32 bounds (np.clip's fast path, a quarter of the cost of
    # np.minimum and np.maximum): rint maps [0, 255] into itself, so the bytes are the same as
    # rounding first (no NaN can occur)
    out = image.astype(np.float32)
    if not np.all(gain == np.float32(1.0)):
        out *= gain[None, :, None]
    if lighting.noise_std > 0.0:
        out += _gaussian_noise(rng, out.shape, lighting.noise_std)
    np.clip(out, np.float32(0.0), np.float32(255.0), out=out)
    np.rint(out, out=out)
    return out.astype(np.uint8)


def render_frame(robots: Sequence[RobotPose], ball_xy_m: tuple[float, float] | None,
                 lighting: Lighting, rng: np.random.Generator,
                 camera: CameraModel = DEFAULT_CAMERA,
                 appearances: Mapping | None = None) -> np.ndarray:
    """One camera frame (camera.height_px, camera.width_px, 3) uint8 RGB.

    Args:
        robots: the robots to draw (any number, any team order).
        ball_xy_m: ball centre in the field frame (m), or None when there is no ball.
        lighting: illumination and noise (LIGHTING_PROFILES or a custom Lighting).
        rng: source of flicker and noise; the same seed gives the same frames.
        camera: calibration (field metres <-> pixels).
        appearances: {Team: name in appearance.APPEARANCES} for the teams not wearing their
            default (ours 'roboroos', theirs 'scripted'); e.g. {Team.THEIRS: 'roboroos_b'}
            for a team against team match.

    Raises:
        RenderError: the lighting is invalid (Lighting.validate names the field), a robot
            has an unknown team or a non-finite pose, or an appearance is unknown.
    """
    errors = lighting.validate()
    if errors:
        raise RenderError('invalid lighting: ' + '; '.join(errors))
    return apply_lighting(draw_scene(robots, ball_xy_m, camera, appearances), lighting, rng)
