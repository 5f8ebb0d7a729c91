"""The two stages of the paper's robot finder, plus opponents and ball (paper section 2.2).

Stage 1 (black covers): from a seed pixel (a robot's predicted position) grow the region of dark
pixels, i.e. pixels whose average RGB, taken under nominal light (lighting.py), is below
`dark_threshold`. A pixel with fewer than `min_neighbours` dark pixels among its 8 neighbours is
rejected, so solid blobs grow and thin streaks do not. Region growing is done as "connected
component of the neighbour-filtered dark mask that contains (or lies nearest to) the seed" inside a
search window, which gives the same region as a breadth-first grow from the seed, at OpenCV speed.
Regions of robot-like size and shape (area; width from the second moments) pass on.

Stage 2 (markers): inside the convex hull of the region, pixels brighter than the same threshold
form the marker regions (the table showing through the hull edge is removed by a nearest-prototype
test against the table green). Each marker region's mean RGB is compared with the front and back
prototype colours by Euclidean distance; the nearer prototype names it. Heading is the direction
from the back marker's centroid to the front marker's centroid; the robot's centre is their
midpoint (the markers sit symmetrically at +/-MARKER_OFFSET_M on the heading axis).

Beyond the paper, centroids are sub-pixel: the renderer (and a real lens) gives each pixel the
area-weighted colour of what it covers, so a pixel on a marker edge is a mixture
p = c + a (m - c) + b (f - c) of cover c, marker m and table f. Solving this 3x2 linear system
(least squares) gives a, the fraction of the pixel the marker covers, and the centroid weighted by
a is the marker's area centroid to a small fraction of a pixel. Heading error then comes from
~0.05 px over a 10.8 px baseline instead of the paper's +/-15 degrees.

Opponents (dark-blue cover, one yellow centre marker) are found as blue-dominant solid blobs; their
position is the yellow marker's sub-pixel centroid, their heading the cover's long axis (known only
modulo pi: the caller resolves it by continuity). The ball is an orange blob.

Opponents wearing a front/back scheme too (a second roboroos team, appearance 'roboroos_b', or
ours as the second team sees them: `their_front_prototype_rgb` / `their_back_prototype_rgb`) are
found by the same two stages: each marker blob is named by the nearest of all four prototypes,
and front and back are paired only within a team.

Pixel coordinates (u, v) are continuous: pixel (i, j) covers [i, i+1) x [j, j+1), its centre is
(i + 0.5, j + 0.5) (roboroos_common.camera_model). Colours are RGB 0-255 under nominal light.
"""
import math
from dataclasses import dataclass, field, replace
from functools import lru_cache

import cv2
import numpy as np

from roboroos_common import appearance
from roboroos_common import field as field_geometry
from roboroos_common.camera_model import CameraModel
from roboroos_common.vocabulary import Team
from roboroos_vision.lighting import LightEstimate

DEFAULT_CAMERA = CameraModel()
_DILATE_KERNEL = np.ones((3, 3), dtype=np.uint8)
_REGION_MARGIN_PX = 2    # a region's mask reaches this far past its pixels: its hull, dilated


@dataclass(frozen=True)
class RegionConfig:
    """Thresholds and sizes of both stages (pixels, RGB 0-255 under nominal light)."""

    dark_threshold: float = 40.0          # average RGB below: cover; above: marker
    min_neighbours: int = 6               # of 8; fewer: pixel rejected (kills streaks)
    smoothing_px: int = 3                 # cover masks threshold the mean of this box (1: none)
    min_region_area_px: int = 80          # one robot's cover, after filtering (~170 px nominal)
    max_region_area_px: int = 420         # larger regions are treated as touching robots
    max_merged_robots: int = 3            # up to this many touching robots in one region
    min_region_width_px: float = 7.0      # equivalent-rectangle width from second moments
    marker_min_area_px: int = 6           # a marker is ~28 px (radius 3 px)
    marker_max_area_px: int = 60
    marker_max_distance_rgb: float = 110.0   # mean RGB farther than this from both: not a marker
    front_prototype_rgb: tuple = appearance.OUR_FRONT_MARKER_RGB
    back_prototype_rgb: tuple = appearance.OUR_BACK_MARKER_RGB
    their_front_prototype_rgb: tuple | None = None   # opponents with front/back markers; None:
    their_back_prototype_rgb: tuple | None = None    # ... they wear the scripted centre marker
    cover_rgb: tuple = appearance.OUR_COVER_RGB
    field_rgb: tuple = appearance.FIELD_RGB
    separation_tolerance_px: float = 0.8  # |marker distance - 2*MARKER_OFFSET| allowed
    subpixel: bool = True                 # False: plain centroid of the marker pixels
    # opponents: b - max(r, g) above this (nominal light); their cover's is 80, and 25 keeps
    # it found at 13 % of the light under noise (40 did not: docs/vision.md, dim_gradient)
    blue_margin: float = 25.0
    opponent_min_neighbours: int = 5      # their cover is less contrasted: a milder filter
    min_opponent_area_px: int = 100
    max_opponent_area_px: int = 600
    ball_min_area_px: int = 3
    ball_max_area_px: int = 80

    def validate(self) -> list[str]:
        """Errors in the values (empty when usable)."""
        errors = []
        if not 5.0 <= self.dark_threshold <= 250.0:
            errors.append(f'dark_threshold {self.dark_threshold} must be in [5, 250]')
        if self.smoothing_px not in (1, 3, 5):
            errors.append(f'smoothing_px {self.smoothing_px} must be 1, 3 or 5 (an odd box)')
        if not 0 <= self.min_neighbours <= 8:
            errors.append(f'min_neighbours {self.min_neighbours} must be in [0, 8]')
        if not 0 < self.min_region_area_px < self.max_region_area_px:
            errors.append('need 0 < min_region_area_px < max_region_area_px')
        if not 0 < self.marker_min_area_px < self.marker_max_area_px:
            errors.append('need 0 < marker_min_area_px < marker_max_area_px')
        names = ['front_prototype_rgb', 'back_prototype_rgb']
        if (self.their_front_prototype_rgb is None) != (self.their_back_prototype_rgb is None):
            errors.append('their_front_prototype_rgb and their_back_prototype_rgb must both be '
                          'set or both be None')
        elif self.their_front_prototype_rgb is not None:
            names += ['their_front_prototype_rgb', 'their_back_prototype_rgb']
        for name in names:
            value = getattr(self, name)
            if len(value) != 3 or not all(0 <= c <= 255 for c in value):
                errors.append(f'{name} {value} must be three values in [0, 255]')
        if len({tuple(getattr(self, name)) for name in names}) < len(names):
            errors.append('the marker prototypes ' + ', '.join(names) + ' must all differ')
        if self.separation_tolerance_px <= 0.0:
            errors.append('separation_tolerance_px must be > 0')
        return errors

    @property
    def opponents_have_markers(self) -> bool:
        """True when the opponents wear front/back markers (found by stages 1 and 2)."""
        return self.their_front_prototype_rgb is not None

    def marker_prototypes(self) -> tuple:
        """(team, kind, rgb) of every marker colour stage 2 names blobs by, ours first."""
        prototypes = ((Team.OURS, 'front', tuple(self.front_prototype_rgb)),
                      (Team.OURS, 'back', tuple(self.back_prototype_rgb)))
        if self.opponents_have_markers:
            prototypes += ((Team.THEIRS, 'front', tuple(self.their_front_prototype_rgb)),
                           (Team.THEIRS, 'back', tuple(self.their_back_prototype_rgb)))
        return prototypes


def with_appearances(config: RegionConfig, ours: str, theirs: str) -> RegionConfig:
    """config with the marker prototypes of the appearances our team and the opponents wear
    (names in roboroos_common.appearance.APPEARANCES; docs/vision.md "Team against team").

    Raises:
        ValueError: an unknown name, ours without front/back markers, or both the same.
    """
    errors = (appearance.appearance_errors(ours, 'team_appearance')
              + appearance.appearance_errors(theirs, 'opponent_appearance'))
    if not errors and not appearance.APPEARANCES[ours].has_heading_markers:
        errors.append(f'team_appearance {ours!r} has no front/back markers: our tracker needs '
                      'headings')
    if not errors and ours == theirs:
        errors.append(f'team_appearance and opponent_appearance are both {ours!r}: the teams '
                      'could not be told apart')
    if errors:
        raise ValueError('; '.join(errors))
    our_look, their_look = appearance.APPEARANCES[ours], appearance.APPEARANCES[theirs]
    return replace(config, front_prototype_rgb=our_look.front_marker_rgb,
                   back_prototype_rgb=our_look.back_marker_rgb, cover_rgb=our_look.cover_rgb,
                   their_front_prototype_rgb=their_look.front_marker_rgb,
                   their_back_prototype_rgb=their_look.back_marker_rgb)


@dataclass
class PreparedFrame:
    """One image with its light estimate and the full-frame masks both stages share."""

    image: np.ndarray          # (H, W, 3) uint8 RGB
    light: LightEstimate
    inv_gain: np.ndarray       # (W,) float32, 1 / gain(u)
    rgb_sum: np.ndarray        # (H, W) uint16 R + G + B as captured
    solid_dark: np.ndarray     # (H, W) uint8 0/1: dark with enough dark neighbours
    channels: tuple            # the (H, W) uint8 R, G and B planes


@dataclass(frozen=True)
class Region:
    """A stage-1 region: its mask, cut to its bounding box plus a margin, and the window it was
    grown in (whose edges, where they are not the image's, may cut markers)."""

    u0: int                    # mask origin (column, row) in the image
    v0: int
    mask: np.ndarray           # (h, w) uint8 0/1 in mask coordinates
    area_px: int
    centroid_uv: tuple         # continuous pixel coordinates in the image
    width_px: float            # equivalent-rectangle minor dimension
    length_px: float           # equivalent-rectangle major dimension
    window: tuple              # (u0, v0, u1, v1) of the search window in the image


@dataclass(frozen=True)
class Marker:
    """One stage-2 marker region."""

    kind: str                  # 'front' or 'back'
    u: float                   # sub-pixel centroid (continuous image coordinates)
    v: float
    area_px: float             # mask pixels
    mean_rgb: tuple            # under nominal light
    distance_rgb: float        # Euclidean distance of mean_rgb to its prototype
    team: Team = Team.OURS     # whose prototype it matched


@dataclass(frozen=True)
class RobotDetection:
    """A robot found in one image: field pose and the evidence it rests on."""

    team: Team
    x_m: float
    y_m: float
    heading_rad: float         # theirs: known modulo pi only
    u: float
    v: float
    separation_px: float = 0.0
    confidence: float = 1.0
    markers: tuple = field(default=(), compare=False)


@dataclass(frozen=True)
class BallDetection:
    x_m: float
    y_m: float
    u: float
    v: float
    area_px: int


def prepare_frame(image: np.ndarray, light: LightEstimate, config: RegionConfig) -> PreparedFrame:
    """Light-normalised average RGB and the neighbour-filtered dark mask of a whole image."""
    inv_gain = (1.0 / light.gain_per_column).astype(np.float32)
    channels = tuple(cv2.split(image))
    r, g, b = channels
    # exact integer sums (at most 765), in place: a third of two cv2.add calls' time, as those
    # convert each operand to 16 bits first
    total = r.astype(np.uint16)
    total += g
    total += b
    # average RGB / gain(u) < threshold  <=>  R + G + B < 3 threshold gain(u), and for an
    # integer sum, < L  <=>  < ceil(L): one integer comparison per pixel
    limit = 3.0 * config.dark_threshold * light.gain_per_column
    dark = np.less(total, _integer_limit(limit, 1)[None, :])
    box = config.smoothing_px
    if box > 1:
        # the box mean of the sum, each pixel capped at the table's brightness so that a
        # bright marker cannot lift the cover pixels next to it above the threshold
        cap = _integer_limit(float(sum(config.field_rgb)) * light.gain_per_column, 1)
        mean = _box_sum(np.minimum(total, cap[None, :]), box)
        dark |= np.less(mean, _integer_limit(limit, box ** 2)[None, :])
    solid = solid_mask(dark.view(np.uint8), config.min_neighbours)
    return PreparedFrame(image, light, inv_gain, total, solid, channels)


def _integer_limit(limit: np.ndarray, scale: int) -> np.ndarray:
    """ceil(scale * limit) as uint16: an integer x is < scale * limit <=> x < that."""
    return np.minimum(np.ceil((scale * limit).astype(np.float32)), 65535.0).astype(np.uint16)


def _box_sum(plane: np.ndarray, size_px: int) -> np.ndarray:
    """Sum (uint16) over the size x size box around each pixel.

    Averaging n x n pixels divides the sensor noise by n: under strong noise in dim light it
    keeps a cover solid where single pixels scatter across the threshold.
    """
    return cv2.boxFilter(plane, cv2.CV_16U, (size_px, size_px), normalize=False,
                         borderType=cv2.BORDER_REPLICATE)


def solid_mask(mask: np.ndarray, min_neighbours: int) -> np.ndarray:
    """Pixels of a 0/1 mask that have at least min_neighbours set pixels among their 8."""
    if min_neighbours <= 0:
        return mask.copy()
    # the 3x3 sum counts the pixel itself too: a set pixel needs min_neighbours + 1
    count = cv2.boxFilter(mask, -1, (3, 3), normalize=False, borderType=cv2.BORDER_CONSTANT)
    return cv2.bitwise_and(mask, cv2.compare(count, min_neighbours + 1, cv2.CMP_GE))


def _components(mask: np.ndarray):
    """8-connected components of a 0/1 uint8 mask with their stats and centroids.

    16-bit labels: OpenCV computes the stats of 32-bit labels three times slower, and an image
    has far fewer than 65536 components.
    """
    return cv2.connectedComponentsWithStats(mask, connectivity=8, ltype=cv2.CV_16U)


def _sized_components(mask: np.ndarray, min_area_px: int, max_area_px: int):
    """Labels of a 0/1 uint8 mask's 8-connected components, and (label, left, top, width,
    height) of those with min_area_px..max_area_px pixels, in label order.

    The same components and boxes as _components, in a third of its time on a whole image:
    OpenCV's stats visit every pixel, here only the set ones are counted.
    """
    count, labels = cv2.connectedComponents(mask, connectivity=8, ltype=cv2.CV_16U)
    points = cv2.findNonZero(mask)
    if points is None:
        return labels, []
    points = points.reshape(-1, 2)
    of_point = labels[points[:, 1], points[:, 0]]
    areas = np.bincount(of_point, minlength=count)
    # the set pixels grouped by label (a stable sort keeps each label's pixels together): a
    # label's box from its slice instead of a comparison over all the pixels per label
    by_label = points[np.argsort(of_point, kind='stable')]
    ends = np.cumsum(areas).tolist()
    boxes = []
    for label in np.flatnonzero((areas >= min_area_px) & (areas <= max_area_px)).tolist():
        if label > 0:
            boxes.append((label, *cv2.boundingRect(by_label[ends[label - 1]:ends[label]])))
    return labels, boxes


def _window(frame: PreparedFrame, u: float, v: float, radius_px: float):
    height, width = frame.solid_dark.shape
    u0 = max(0, int(math.floor(u - radius_px)))
    v0 = max(0, int(math.floor(v - radius_px)))
    u1 = min(width, int(math.ceil(u + radius_px)) + 1)
    v1 = min(height, int(math.ceil(v + radius_px)) + 1)
    return u0, v0, u1, v1


def _shape(mask: np.ndarray) -> tuple[float, float]:
    """Equivalent-rectangle (width, length) in pixels from the mask's second moments."""
    return _shape_of_moments(cv2.moments(mask, binaryImage=True))


def _shape_of_moments(m: dict) -> tuple[float, float]:
    """_shape from a mask's moments (cv2.moments)."""
    if m['m00'] <= 0:
        return 0.0, 0.0
    mu20, mu02, mu11 = m['mu20'] / m['m00'], m['mu02'] / m['m00'], m['mu11'] / m['m00']
    spread = math.sqrt(max(0.0, ((mu20 - mu02) / 2.0) ** 2 + mu11 ** 2))
    mean = (mu20 + mu02) / 2.0
    lam_max, lam_min = mean + spread, max(0.0, mean - spread)
    # a rectangle of side s has variance s^2 / 12 along that side
    return math.sqrt(12.0 * lam_min), math.sqrt(12.0 * lam_max)


def grow_region(frame: PreparedFrame, seed_uv: tuple, radius_px: float,
                config: RegionConfig, regrow: int = 2) -> Region | None:
    """Stage 1: the solid dark region containing the seed, or nearest to it within radius_px.

    A region cut by the window's edge (the seed was off-centre, or touching robots make it
    long) is grown again, up to `regrow` times, in a window centred on it and large enough for
    all of it that was seen plus a margin, so stage 2 sees whole markers.

    Returns None when no robot-like region (size and shape) is there.
    """
    u0, v0, u1, v1 = _window(frame, seed_uv[0], seed_uv[1], radius_px)
    if u1 - u0 < 3 or v1 - v0 < 3:
        return None
    window = frame.solid_dark[v0:v1, u0:u1]
    count, labels, stats, centroids = _components(window)
    if count <= 1:
        return None
    su, sv = int(seed_uv[0]) - u0, int(seed_uv[1]) - v0
    best = 0
    if 0 <= su < u1 - u0 and 0 <= sv < v1 - v0 and labels[sv, su] > 0:
        best = int(labels[sv, su])
        if stats[best, cv2.CC_STAT_AREA] < config.min_region_area_px:
            best = 0
    if best == 0:
        best_distance = radius_px
        for label in range(1, count):
            if stats[label, cv2.CC_STAT_AREA] < config.min_region_area_px:
                continue
            cu, cv_ = centroids[label]
            distance = math.hypot(cu + 0.5 - (seed_uv[0] - u0), cv_ + 0.5 - (seed_uv[1] - v0))
            if distance < best_distance:
                best, best_distance = label, distance
    if best == 0:
        return None
    if regrow > 0:
        height, width = frame.solid_dark.shape
        x, y = stats[best, cv2.CC_STAT_LEFT], stats[best, cv2.CC_STAT_TOP]
        w, h = stats[best, cv2.CC_STAT_WIDTH], stats[best, cv2.CC_STAT_HEIGHT]
        if ((x == 0 and u0 > 0) or (y == 0 and v0 > 0)
                or (x + w == u1 - u0 and u1 < width) or (y + h == v1 - v0 and v1 < height)):
            centre = (u0 + x + w / 2.0, v0 + y + h / 2.0)
            return grow_region(frame, centre, max(radius_px, max(w, h) / 2.0 + 8.0), config,
                               regrow - 1)
    return _region_from_label(labels, stats, centroids, best, u0, v0, config)


def _region_from_label(labels, stats, centroids, label: int, u0: int, v0: int,
                       config: RegionConfig) -> Region | None:
    """The region of one component (labels of the window at (u0, v0)), cut to its bounding box
    plus a margin for the dilated hull; None when it is not robot-like."""
    area = int(stats[label, cv2.CC_STAT_AREA])
    if not (config.min_region_area_px <= area
            <= config.max_region_area_px * config.max_merged_robots):
        return None
    height, width = labels.shape
    x, y = int(stats[label, cv2.CC_STAT_LEFT]), int(stats[label, cv2.CC_STAT_TOP])
    x0, y0 = max(0, x - _REGION_MARGIN_PX), max(0, y - _REGION_MARGIN_PX)
    x1 = min(width, x + int(stats[label, cv2.CC_STAT_WIDTH]) + _REGION_MARGIN_PX)
    y1 = min(height, y + int(stats[label, cv2.CC_STAT_HEIGHT]) + _REGION_MARGIN_PX)
    mask = (labels[y0:y1, x0:x1] == label).view(np.uint8)
    width_px, length_px = _shape(mask)
    if width_px < config.min_region_width_px:
        return None
    cu, cv_ = centroids[label]
    return Region(u0 + x0, v0 + y0, mask, area, (u0 + cu + 0.5, v0 + cv_ + 0.5), width_px,
                  length_px, (u0, v0, u0 + width, v0 + height))


def find_regions(frame: PreparedFrame, config: RegionConfig) -> list[Region]:
    """Global search: every robot-like solid dark region of the whole image."""
    count, labels, stats, centroids = _components(frame.solid_dark)
    regions = []
    for label in range(1, count):
        region = _region_from_label(labels, stats, centroids, label, 0, 0, config)
        if region is not None:
            regions.append(region)
    return regions


def _normalised_rgb(frame: PreparedFrame, u0: int, v0: int, u1: int, v1: int) -> np.ndarray:
    patch = frame.image[v0:v1, u0:u1].astype(np.float32)
    return patch * frame.inv_gain[None, u0:u1, None]


@dataclass(frozen=True)
class _PrototypeTerms:
    """What stage 2 computes from the marker prototypes (made once per set of colours)."""

    colours: tuple          # each prototype's RGB as Python floats (cheaper than numpy calls)
    weights: np.ndarray     # -2 Q^T (3, n + 1) for the prototypes q and, last, the table
    offsets: np.ndarray     # |q|^2: p @ -2 Q^T + |q|^2 = |p - q|^2 - |p|^2 for each q
    coverage_rows: tuple    # each prototype's first unmixing row over cover and table


@lru_cache(maxsize=16)
def _prototype_terms(prototypes: tuple, cover_rgb: tuple, field_rgb: tuple) -> _PrototypeTerms:
    """The stage-2 terms of prototypes ((team, kind, rgb) ..., RegionConfig.marker_prototypes)."""
    colours = np.array([rgb for _, _, rgb in prototypes] + [field_rgb], dtype=np.float32)
    weights, offsets = -2.0 * colours.T, (colours ** 2).sum(axis=1)
    for array in (weights, offsets):
        array.setflags(write=False)
    return _PrototypeTerms(
        tuple(tuple(float(c) for c in rgb) for _, _, rgb in prototypes), weights, offsets,
        tuple(_unmixing_matrix(rgb, cover_rgb, field_rgb)[0] for _, _, rgb in prototypes))


@lru_cache(maxsize=64)
def _unmixing_matrix(target_rgb: tuple, base_rgb: tuple, other_rgb: tuple) -> np.ndarray:
    """P (2x3) with [a, b] = P (p - base) for p = base + a (target - base) + b (other - base)."""
    basis = np.array([np.subtract(target_rgb, base_rgb), np.subtract(other_rgb, base_rgb)],
                     dtype=np.float64).T
    matrix = np.linalg.pinv(basis).astype(np.float32)
    matrix.setflags(write=False)
    return matrix


def _disc_bounds(shape: tuple, u: float, v: float, radius_px: float) -> tuple:
    """(u0, v0, u1, v1) of the pixels a disc of radius_px around (u, v) can touch, in shape."""
    h, w = shape[:2]
    reach = int(math.ceil(radius_px)) + 2
    return (max(0, int(u) - reach), max(0, int(v) - reach),
            min(w, int(u) + reach + 1), min(h, int(v) + reach + 1))


@lru_cache(maxsize=16)
def _float32_rgb(rgb: tuple) -> np.ndarray:
    """A colour as a read-only float32 (3,) array, made once per colour."""
    array = np.asarray(rgb, dtype=np.float32)
    array.setflags(write=False)
    return array


@lru_cache(maxsize=8192)
def _pixel_centres(start: int, stop: int, dtype=np.float32) -> np.ndarray:
    """Centres (k + 0.5) of pixels start..stop-1 in dtype, read-only: made once per range."""
    centres = np.arange(start, stop, dtype=dtype) + 0.5
    centres.setflags(write=False)
    return centres


@lru_cache(maxsize=4)
def _ball_coverage_row(field_rgb: tuple) -> np.ndarray:
    """(ball - f) / |ball - f|^2 (float32, read-only): a = (p - f).(ball - f) / |ball - f|^2
    is the ball's coverage of a pixel p over the table f."""
    direction = np.subtract(appearance.BALL_RGB, field_rgb).astype(np.float32)
    row = direction / float(direction @ direction)
    row.setflags(write=False)
    return row


def _subpixel_centroid(rgb: np.ndarray, allowed: np.ndarray | None, u_rough: float,
                       v_rough: float, radius_px: float, coverage_row: np.ndarray, base_rgb,
                       iterations: int = 2) -> tuple | None:
    """Coverage-weighted centroid (window coordinates) of a disc-like blob near (u, v).

    Only the pixels a disc of radius_px around (u, v) can reach are touched (_disc_bounds);
    allowed (bool, the shape of rgb's first two axes; None: all) masks out pixels of other
    things. coverage_row (3,) maps p - base to the blob's coverage of the pixel (first row of
    the unmixing matrix).
    """
    su0, sv0, su1, sv1 = _disc_bounds(rgb.shape, u_rough, v_rough, radius_px)
    if su1 <= su0 or sv1 <= sv0:
        return None
    patch = rgb[sv0:sv1, su0:su1] - _float32_rgb(tuple(base_rgb))
    coverage = patch @ coverage_row
    # clip to [0, 1] (the same values as np.clip, whose wrapper costs more than both calls)
    np.maximum(coverage, 0.0, out=coverage)
    np.minimum(coverage, 1.0, out=coverage)
    if allowed is not None:
        coverage *= allowed[sv0:sv1, su0:su1]
    centres_u, centres_v = _pixel_centres(su0, su1), _pixel_centres(sv0, sv1)
    u, v, weight = u_rough, v_rough, 0.0
    radius_sq = radius_px ** 2
    disc_before = None
    for _ in range(iterations):
        # squared distances per column and per row, added by broadcasting: fewer numpy calls
        # than squaring the whole patch, the same values
        du_sq, dv_sq = centres_u - u, centres_v - v
        du_sq *= du_sq
        dv_sq *= dv_sq
        near = du_sq[None, :] + dv_sq[:, None] <= radius_sq
        # the same disc as the step before: the same weights, so (u, v) is already its fixed
        # point and every further step would return these values again
        disc = near.tobytes()
        if disc == disc_before:
            break
        disc_before = disc
        weights = coverage * near
        # np.add.reduce is what ndarray.sum calls (numpy/_core/_methods.py, _sum): the same
        # sums without the method's Python layer
        weight = float(np.add.reduce(weights, axis=None))
        if weight <= 0.0:
            return None
        u = float(np.add.reduce(weights, axis=0) @ centres_u) / weight
        v = float(np.add.reduce(weights, axis=1) @ centres_v) / weight
    return u, v, weight


def find_markers(frame: PreparedFrame, region: Region, config: RegionConfig,
                 camera: CameraModel = DEFAULT_CAMERA) -> list[Marker]:
    """Stage 2: the front and back marker regions inside a stage-1 region."""
    points = cv2.findNonZero(region.mask)
    hull = cv2.convexHull(points)
    hull_mask = np.zeros_like(region.mask)
    cv2.fillConvexPoly(hull_mask, hull, 1)
    inside = cv2.dilate(hull_mask, _DILATE_KERNEL) > 0
    h, w = region.mask.shape
    u0, v0 = region.u0, region.v0
    rgb = _normalised_rgb(frame, u0, v0, u0 + w, v0 + h)
    # average RGB / gain(u) > threshold  <=>  R + G + B > 3 threshold gain(u)
    limit = (3.0 * config.dark_threshold) * frame.light.gain_per_column[u0:u0 + w]
    bright = (frame.rgb_sum[v0:v0 + h, u0:u0 + w] > limit) & inside
    prototypes = config.marker_prototypes()
    terms = _prototype_terms(prototypes, tuple(config.cover_rgb), tuple(config.field_rgb))
    rows_b, cols_b = np.nonzero(bright)
    # squared distances to the marker prototypes and the table colour, less the candidate's
    # own |p|^2 (the same for all): |q|^2 - 2 p.q
    distances = rgb[rows_b, cols_b] @ terms.weights + terms.offsets
    # the nearest prototype's distance, one column at a time (min is exact: the same values
    # as distances[:, :-1].min(axis=1), in fewer calls for the two or four prototypes)
    nearest_prototype = distances[:, 0]
    for k in range(1, len(prototypes)):
        nearest_prototype = np.minimum(nearest_prototype, distances[:, k])
    keep = nearest_prototype < distances[:, -1]
    marker_mask = np.zeros((h, w), dtype=np.uint8)
    marker_mask[rows_b[keep], cols_b[keep]] = 1
    count, labels, stats, centroids = _components(marker_mask)
    stats = stats.tolist()    # Python ints: cheaper to index than numpy's, the same values
    radius_px = appearance.MARKER_RADIUS_M / camera.metres_per_pixel
    near_sq = (4 * radius_px) ** 2
    image_h, image_w = frame.solid_dark.shape

    wu0, wv0, wu1, wv1 = region.window

    def clipped(label: int) -> bool:
        # a blob on the window's edge (where that edge is not the image's) is not seen whole
        x, y = u0 + stats[label][cv2.CC_STAT_LEFT], v0 + stats[label][cv2.CC_STAT_TOP]
        x1, y1 = x + stats[label][cv2.CC_STAT_WIDTH], y + stats[label][cv2.CC_STAT_HEIGHT]
        return ((x == wu0 and wu0 > 0) or (y == wv0 and wv0 > 0)
                or (x1 == wu1 and wu1 < image_w) or (y1 == wv1 and wv1 < image_h))

    blobs = [label for label in range(1, count)
             if config.marker_min_area_px <= stats[label][cv2.CC_STAT_AREA]
             <= config.marker_max_area_px and not clipped(label)]
    markers = []
    # numpy float64 centres: the first refinement step then computes its distances in float64
    # as it always has (a Python float would make them float32, other last bits)
    centres = {label: (centroids[label][0] + 0.5, centroids[label][1] + 0.5) for label in blobs}
    outside_blobs = None    # inside the hull and in no marker blob: made once, when needed
    for label in blobs:
        x, y, box_w, box_h, area = stats[label]
        # the blob's pixels inside its bounding box (the same pixels, in the same order, as
        # over the whole region: the same mean)
        box = (slice(y, y + box_h), slice(x, x + box_w))
        mean_rgb = _mean_rgb(rgb[box][labels[box] == label])
        cu, cv_ = centres[label]
        # A channel the camera clips at 255 shows at most 255 / gain(u) under nominal light,
        # so a prototype is compared as the camera can show it there: min(prototype, that).
        # Unclipped, a saturated cyan marker at gain 1.56 is 137 from its prototype, beyond
        # marker_max_distance_rgb (docs/vision.md, steep_gradient).
        ceiling = 255.0 * float(frame.inv_gain[min(u0 + int(cu), len(frame.inv_gain) - 1)])
        # the nearest prototype names the blob (the first on a tie)
        nearest, distance = 0, math.inf
        for k, colour in enumerate(terms.colours):
            if ceiling < 255.0:
                colour = tuple(min(c, ceiling) for c in colour)
            to_colour = math.dist(mean_rgb, colour)
            if to_colour < distance:
                nearest, distance = k, to_colour
        team, kind, _ = prototypes[nearest]
        if distance > config.marker_max_distance_rgb:
            continue
        if config.subpixel:
            # only the pixels the centroid's disc can reach: exclude the other markers' pixels,
            # and every pixel nearer to another marker than to this one, so a touching
            # neighbour cannot pull the centroid
            su0, sv0, su1, sv1 = _disc_bounds((h, w), cu, cv_, radius_px + 1.5)
            if outside_blobs is None:
                outside_blobs = inside & (labels == 0)
            # its own pixels are all inside the hull (bright is): hull and (no blob or this)
            allowed = outside_blobs[sv0:sv1, su0:su1] | (labels[sv0:sv1, su0:su1] == label)
            cols = _pixel_centres(su0, su1, np.float64)[None, :]
            rows = _pixel_centres(sv0, sv1, np.float64)[:, None]
            own = None
            for other in blobs:
                ou, ov = centres[other]
                if other != label and (ou - cu) ** 2 + (ov - cv_) ** 2 < near_sq:
                    if own is None:
                        own = (cols - cu) ** 2 + (rows - cv_) ** 2
                    allowed &= own <= (cols - ou) ** 2 + (rows - ov) ** 2
            refined = _subpixel_centroid(rgb[sv0:sv1, su0:su1], allowed, cu - su0, cv_ - sv0,
                                         radius_px + 1.5, terms.coverage_rows[nearest],
                                         config.cover_rgb)
            if refined is not None:
                cu, cv_ = su0 + refined[0], sv0 + refined[1]
        markers.append(Marker(kind, u0 + cu, v0 + cv_, area, mean_rgb, distance, team))
    return markers


def _mean_rgb(pixels: np.ndarray) -> tuple:
    """Mean of (n, 3) float32 pixels as Python floats, the same values as pixels.mean(axis=0).

    numpy's mean sums in float32, divides in float64 by the count and rounds the quotient to
    float32 (numpy/_core/_methods.py, _mean). Dividing in float32 instead gives the same
    quotient: float64 has more than 2 x 24 + 2 bits, so the correctly rounded float64 quotient,
    rounded again to float32, is the correctly rounded float32 one (double rounding is
    innocuous for division at that precision). Here: the same sum, one float32 division.
    """
    return tuple((np.add.reduce(pixels, axis=0) / len(pixels)).tolist())


def pair_markers(markers: list[Marker], config: RegionConfig,
                 camera: CameraModel = DEFAULT_CAMERA) -> list[RobotDetection]:
    """Robots from front/back marker pairs of one team at the markers' spacing, each marker
    used once."""
    expected = 2.0 * appearance.MARKER_OFFSET_M / camera.metres_per_pixel
    candidates = []
    for i, f in enumerate(markers):
        if f.kind != 'front':
            continue
        for j, b in enumerate(markers):
            if b.kind != 'back' or b.team != f.team:
                continue
            separation = math.hypot(f.u - b.u, f.v - b.v)
            error = abs(separation - expected)
            if error <= config.separation_tolerance_px:
                candidates.append((error, i, j, separation))
    candidates.sort()
    used: set[int] = set()
    robots = []
    for error, i, j, separation in candidates:
        if i in used or j in used:
            continue
        used.update((i, j))
        f, b = markers[i], markers[j]
        u, v = (f.u + b.u) / 2.0, (f.v + b.v) / 2.0
        x_m, y_m = camera.pixel_to_field(u, v)
        heading = math.atan2(-(f.v - b.v), f.u - b.u)
        confidence = max(0.1, 1.0 - error / config.separation_tolerance_px * 0.5)
        robots.append(RobotDetection(f.team, x_m, y_m, heading, u, v, separation, confidence,
                                     (f, b)))
    return robots


def detect_ours_in_region(frame: PreparedFrame, region: Region, config: RegionConfig,
                          camera: CameraModel = DEFAULT_CAMERA) -> list[RobotDetection]:
    """Both stages on one region: the robots (one, or several touching) it holds, of our
    team and, when the opponents wear front/back markers, of theirs."""
    return pair_markers(find_markers(frame, region, config, camera), config, camera)


def find_opponents(frame: PreparedFrame, config: RegionConfig,
                   camera: CameraModel = DEFAULT_CAMERA) -> list[RobotDetection]:
    """Opponents: solid blue-dominant blobs, positioned by their yellow centre marker."""
    r, g, b = frame.channels
    excess = cv2.subtract(b, cv2.max(r, g))          # saturates at 0 where b <= max(r, g)
    # an integer excess is > m  <=>  > floor(m)
    margin = config.blue_margin / frame.inv_gain
    blue = np.greater(excess, np.minimum(np.floor(margin), 255.0).astype(np.uint8)[None, :])
    box = config.smoothing_px
    if box > 1:
        # the box sum of the excess: the yellow marker adds 0 to it (saturated), so it does
        # not eat into the blue ring around it
        blue |= np.greater(_box_sum(excess, box),
                           np.minimum(np.floor(box ** 2 * margin), 65535.0)
                           .astype(np.uint16)[None, :])
    blue = blue.view(np.uint8)
    solid = solid_mask(blue, config.opponent_min_neighbours)
    labels, boxes = _sized_components(solid, config.min_opponent_area_px,
                                      config.max_opponent_area_px)
    marker_radius_px = appearance.THEIR_MARKER_RADIUS_M / camera.metres_per_pixel
    unmix = _unmixing_matrix(appearance.THEIR_MARKER_RGB, appearance.THEIR_COVER_RGB,
                             tuple(config.field_rgb))[0]
    found = []
    for label, x, y, w, h in boxes:
        u0, v0 = max(0, x - 2), max(0, y - 2)
        u1, v1 = min(labels.shape[1], x + w + 2), min(labels.shape[0], y + h + 2)
        mask = (labels[v0:v1, u0:u1] == label).view(np.uint8)
        hull = cv2.convexHull(cv2.findNonZero(mask))
        hull_mask = np.zeros_like(mask)
        cv2.fillConvexPoly(hull_mask, hull, 1)
        m = cv2.moments(hull_mask, binaryImage=True)
        width_px, _ = _shape_of_moments(m)
        if width_px < config.min_region_width_px:
            continue
        cu, cv_ = m['m10'] / m['m00'] + 0.5, m['m01'] / m['m00'] + 0.5
        su0, sv0, su1, sv1 = _disc_bounds(hull_mask.shape, cu, cv_, marker_radius_px + 1.5)
        rgb = _normalised_rgb(frame, u0 + su0, v0 + sv0, u0 + su1, v0 + sv1)
        # the 0/1 hull mask seen as bool: the same mask as hull_mask > 0, without a copy
        refined = _subpixel_centroid(rgb, hull_mask[sv0:sv1, su0:su1].view(bool), cu - su0,
                                     cv_ - sv0, marker_radius_px + 1.5, unmix,
                                     appearance.THEIR_COVER_RGB, iterations=3)
        confidence = 0.5
        if refined is not None and refined[2] > 0.5 * math.pi * marker_radius_px ** 2:
            cu, cv_ = su0 + refined[0], sv0 + refined[1]
            confidence = 0.8
        angle_image = 0.5 * math.atan2(2.0 * m['mu11'], m['mu20'] - m['mu02'])
        heading = math.atan2(-math.sin(angle_image), math.cos(angle_image))
        x_m, y_m = camera.pixel_to_field(u0 + cu, v0 + cv_)
        found.append(RobotDetection(Team.THEIRS, x_m, y_m, heading, u0 + cu, v0 + cv_,
                                    confidence=confidence))
    return found


def find_ball(frame: PreparedFrame, config: RegionConfig, seed_uv: tuple | None = None,
              radius_px: float = 0.0,
              camera: CameraModel = DEFAULT_CAMERA) -> BallDetection | None:
    """The orange blob nearest the seed (within radius_px), or the largest one without a seed."""
    height, width = frame.solid_dark.shape
    if seed_uv is None:
        u0, v0, u1, v1 = 0, 0, width, height
    else:
        u0, v0, u1, v1 = _window(frame, seed_uv[0], seed_uv[1], radius_px)
    # each channel from its contiguous plane: the int16 operations below then run on
    # contiguous arrays (a third of their time on the interleaved image's strided views)
    r, g, b = (plane[v0:v1, u0:u1].astype(np.int16) for plane in frame.channels)
    bright = r * frame.inv_gain[None, u0:u1] > 0.5 * appearance.BALL_RGB[0]
    # red clipped at 255 was at least that: under gain(u) > 1 the ball's red is 255 gain(u),
    # and 2 r > 3 g would fail on the clipped value once g > 170 (steep_gradient's bright
    # edge). Not where green is clipped too: that is brighter than the ball's green (128)
    # can be below gain 2, e.g. the opponents' yellow marker
    double_red = 2 * r
    clipped = (r == 255) & (g < 255)
    if clipped.any():
        top = np.maximum(255.0, 255.0 / frame.inv_gain[u0:u1])
        double_red = np.where(clipped, 2.0 * top[None, :], double_red)
    orange = ((double_red > 3 * g) & (2 * b < g) & bright).astype(np.uint8)
    count, labels, stats, centroids = _components(orange)
    best, best_score = 0, None
    for label in range(1, count):
        area = int(stats[label, cv2.CC_STAT_AREA])
        if not config.ball_min_area_px <= area <= config.ball_max_area_px:
            continue
        cu, cv_ = centroids[label] + 0.5
        if seed_uv is None:
            score = -area
        else:
            score = math.hypot(u0 + cu - seed_uv[0], v0 + cv_ - seed_uv[1])
        if best_score is None or score < best_score:
            best, best_score = label, score
    if best == 0:
        return None
    cu, cv_ = centroids[best] + 0.5
    if config.subpixel:
        bu0, bv0 = max(0, int(u0 + cu) - 5), max(0, int(v0 + cv_) - 5)
        bu1, bv1 = min(width, int(u0 + cu) + 6), min(height, int(v0 + cv_) + 6)
        rgb = _normalised_rgb(frame, bu0, bv0, bu1, bv1)
        radius_px = field_geometry.BALL_RADIUS_M / camera.metres_per_pixel
        # every pixel allowed (None: the same values as multiplying by an all-True mask)
        refined = _subpixel_centroid(rgb, None, u0 + cu - bu0, v0 + cv_ - bv0,
                                     radius_px + 1.5, _ball_coverage_row(tuple(config.field_rgb)),
                                     config.field_rgb)
        if refined is not None:
            return BallDetection(*camera.pixel_to_field(bu0 + refined[0], bv0 + refined[1]),
                                 bu0 + refined[0], bv0 + refined[1],
                                 int(stats[best, cv2.CC_STAT_AREA]))
    x_m, y_m = camera.pixel_to_field(u0 + cu, v0 + cv_)
    return BallDetection(x_m, y_m, u0 + cu, v0 + cv_, int(stats[best, cv2.CC_STAT_AREA]))
