"""MAPS potential field: how good each point of the field is for one of our field robots.

Paper section 2.3: "MAPS is based on the use of potential fields. Cooperation results in an
emergent fashion without explicit communication being required. [...] The potential field
incorporates sensory knowledge with the overall goals and strategies of the team."

Lower is better (a robot descends the field). Field frame, metres; distances are normalised by the
field length L = 2.74 m so every gain is unitless. For a point p, ball b, opponent goal centre
G+ = (L/2, 0), our goal centre G- = (-L/2, 0):

    U(p) = attack_gain  * |p - G+| / L                              advance toward their goal
         + support_gain * | |p - b| - support_radius_m | / L          be near the ball, not on it
         + defend_gain  * w(b) * dist(p, [b, G-]) / L                 cover the ball-goal line,
                w(b) = clip(1/2 - b_x / L, 0, 1)                        more so in our half
         + spacing_gain  * sum_teammates exp(-|p - q|^2 / 2 s_s^2)     keep apart from teammates
         + opponent_gain * sum_opponents exp(-|p - o|^2 / 2 s_o^2)     keep away from opponents
         + open_gain     * sum_opponents exp(-dist(o, [b, p])^2 / 2 s_p^2)
                                                                       stay open for a pass: no
                                                                       opponent on the ball-p line
         + wall_gain * exp(-d_wall(p) / s_w)                          keep off the walls

The planner (planner.py) adds each robot's own travel cost and the hard constraints (inside the
field, outside our defence area, no occupied cell); this module only evaluates U.
"""
from dataclasses import dataclass, fields

import numpy as np

from roboroos_common import field

OPPONENT_GOAL_XY = (field.HALF_LENGTH_M, 0.0)
OUR_GOAL_XY = (-field.HALF_LENGTH_M, 0.0)


@dataclass(frozen=True)
class FieldConfig:
    """Gains (unitless) and widths (m) of the potential field terms."""

    attack_gain: float = 1.0
    support_gain: float = 1.5
    support_radius_m: float = 0.40
    defend_gain: float = 3.0
    spacing_gain: float = 0.8
    spacing_sigma_m: float = 0.25
    opponent_gain: float = 0.4
    opponent_sigma_m: float = 0.15
    open_gain: float = 0.4
    open_sigma_m: float = 0.08
    wall_gain: float = 0.3
    wall_sigma_m: float = 0.06

    def validate(self) -> list[str]:
        errors = []
        for f in fields(self):
            value = getattr(self, f.name)
            if not np.isfinite(value):
                errors.append(f'{f.name}={value} is not finite')
            elif f.name.endswith('_gain') and value < 0.0:
                errors.append(f'{f.name}={value} must be >= 0')
            elif f.name.endswith('_m') and value <= 0.0:
                errors.append(f'{f.name}={value} m must be > 0')
        return errors


def grid_centres(cols: int = field.GRID_COLS, rows: int = field.GRID_ROWS) -> np.ndarray:
    """Centres of a cols x rows grid over the field: (rows, cols, 2), [row, col] = (x, y) m."""
    xs = -field.HALF_LENGTH_M + (np.arange(cols) + 0.5) * field.FIELD_LENGTH_M / cols
    ys = -field.HALF_WIDTH_M + (np.arange(rows) + 0.5) * field.FIELD_WIDTH_M / rows
    grid_x, grid_y = np.meshgrid(xs, ys)
    return np.stack([grid_x, grid_y], axis=-1)


def segment_distance(points: np.ndarray, start: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Distance (m) from each point to the segment start->end, elementwise over broadcast shapes.

    Args:
        points: (..., 2) query points.
        start: (..., 2) segment starts.
        ends: (..., 2) segment ends.
    """
    return Segments(start, ends).distance(points)


class Segments:
    """Segments start->end with their lengths worked out once, for the distance of several
    point sets to the same segments (FrameField: every opponent to the ball->point lines)."""

    def __init__(self, start: np.ndarray, ends: np.ndarray):
        self._start = start
        self._direction = direction = ends - start
        length_sq = _dot(direction, direction)
        self._long = length_sq > 1e-12
        self._safe = np.where(self._long, length_sq, 1.0)

    def distance(self, points: np.ndarray) -> np.ndarray:
        """Distance (m) from each point to its segment (shapes broadcast as in
        segment_distance)."""
        start, direction = self._start, self._direction
        # a dot product of exactly 0 may come out -0 here where a sum over the axis gave +0;
        # the clip makes both +0 (clip(-0.0, 0.0, 1.0) is 0.0)
        t = np.asarray(_dot(points - start, direction) / self._safe).clip(0.0, 1.0)
        t = np.where(self._long, t, 0.0)
        closest = start + t[..., None] * direction
        return norms(points - closest)


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The dot products of 2-vectors along the last axis: np.sum(a * b, axis=-1) (the same
    products and sum), without the reduction over an axis of length 2 (several us a call)."""
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1]


def norms(vectors: np.ndarray) -> np.ndarray:
    """np.linalg.norm(vectors, axis=-1) of 2-vectors, to the last bit (numpy works it out as
    sqrt(add.reduce(v * v)): the squares are >= +0, so their sum is the same either way)."""
    return np.sqrt(_dot(vectors, vectors))


def evaluate(points: np.ndarray, ball_xy, opponents_xy, teammates_xy,
             config: FieldConfig) -> np.ndarray:
    """The potential U at each point (lower is better), see the module docstring.

    Args:
        points: (..., 2) field points (m).
        ball_xy: (x, y) of the ball (m).
        opponents_xy: (M, 2) opponent positions (m), M may be 0.
        teammates_xy: (K, 2) positions the robot should keep apart from (m), K may be 0.
        config: gains and widths.

    Returns:
        U with the shape of points[..., 0].
    """
    return FrameField(points, ball_xy, opponents_xy, config).value(teammates_xy)


class StaticTerms:
    """The terms of U that depend only on the points and the config (attack, walls): the same
    in every frame, so the planner computes them once (FrameField's static argument)."""

    def __init__(self, points: np.ndarray, config: FieldConfig):
        self.points = points = np.asarray(points, dtype=float)
        self.config = config
        self.attack = (config.attack_gain
                       * np.linalg.norm(points - np.asarray(OPPONENT_GOAL_XY), axis=-1)
                       / field.FIELD_LENGTH_M)
        wall_distance = np.minimum(field.HALF_LENGTH_M - np.abs(points[..., 0]),
                                   field.HALF_WIDTH_M - np.abs(points[..., 1]))
        self.walls = config.wall_gain * np.exp(-np.maximum(wall_distance, 0.0)
                                               / config.wall_sigma_m)

    def holds_for(self, points: np.ndarray, config: FieldConfig) -> bool:
        """These terms are those of points (the same array, not changed in place) and config."""
        return self.points is points and self.config == config


class FrameField:
    """The terms of U that are the same for every robot of one frame, computed once.

    Only the spacing from teammates differs between the robots MAPS places in a frame; value()
    adds the terms in the same order evaluate() always has, so the result is the same to the
    last bit whether the terms were computed for this robot or kept from the frame's first.
    static: StaticTerms of these points and config, kept from frame to frame (None: made here).
    The segment distances take the ball and each opponent as single points: broadcasting them
    gives the same element-wise arithmetic as the arrays of copies they once were.
    """

    def __init__(self, points: np.ndarray, ball_xy, opponents_xy, config: FieldConfig,
                 static: StaticTerms | None = None):
        points = np.asarray(points, dtype=float)
        if static is None or not static.holds_for(points, config):
            static = StaticTerms(points, config)
        self.static = static
        ball = np.asarray(ball_xy, dtype=float)
        opponents = np.asarray(opponents_xy, dtype=float).reshape(-1, 2)
        length = field.FIELD_LENGTH_M
        goal_minus = np.asarray(OUR_GOAL_XY)
        self._points = points
        self._config = config
        to_ball = norms(points - ball)
        value = static.attack.copy()
        value += config.support_gain * np.abs(to_ball - config.support_radius_m) / length
        defend_weight = float(np.clip(0.5 - ball[0] / length, 0.0, 1.0))
        value += (config.defend_gain * defend_weight
                  * segment_distance(points, goal_minus, ball) / length)
        self._goals_and_ball = value
        # (their push, the open-for-pass push) per opponent, all opponents in one set of numpy
        # calls (the opponents on a leading axis: the same element-wise arithmetic as one at a
        # time, a tenth of the calls)
        self._opponent_terms = []
        if len(opponents):
            stacked = opponents.reshape((len(opponents),) + (1,) * (points.ndim - 1) + (2,))
            blocked = Segments(ball, points).distance(stacked)
            pushes = config.opponent_gain * _gaussian(points - stacked, config.opponent_sigma_m)
            opens = config.open_gain * np.exp(-0.5 * (blocked / config.open_sigma_m) ** 2)
            self._opponent_terms = list(zip(pushes, opens, strict=True))
        self._walls = static.walls

    def value(self, teammates_xy) -> np.ndarray:
        """U at the points with the spacing from teammates_xy ((K, 2) m, K may be 0)."""
        config = self._config
        teammates = np.asarray(teammates_xy, dtype=float).reshape(-1, 2)
        value = self._goals_and_ball.copy()
        for mate in teammates:
            value += config.spacing_gain * _gaussian(self._points - mate, config.spacing_sigma_m)
        for opponent_push, open_push in self._opponent_terms:
            value += opponent_push
            value += open_push
        value += self._walls
        return value


def _gaussian(offsets: np.ndarray, sigma_m: float) -> np.ndarray:
    return np.exp(-0.5 * _dot(offsets, offsets) / (sigma_m * sigma_m))


def scale_to_occupancy(values: np.ndarray, forbidden: np.ndarray | None = None) -> np.ndarray:
    """Map potentials to OccupancyGrid values 0..100 (int8): min -> 0, max -> 100, forbidden 100.

    Args:
        values: potentials, any shape.
        forbidden: boolean mask of the same shape, or None.
    """
    values = np.asarray(values, dtype=float)
    allowed = np.isfinite(values)
    if forbidden is not None:
        allowed &= ~forbidden
    scaled = np.full(values.shape, 100, dtype=np.int8)
    if np.any(allowed):
        low = float(np.min(values[allowed]))
        high = float(np.max(values[allowed]))
        span = high - low if high > low else 1.0
        scaled[allowed] = np.round(100.0 * (values[allowed] - low) / span).astype(np.int8)
    return scaled
