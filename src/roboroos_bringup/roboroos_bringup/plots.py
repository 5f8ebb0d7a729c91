"""Match plots from the recording: trails over the field (paper Figures 5 and 6) and one robot's
flood-fill grid (paper Figure 4). Field frame, metres.

The recording holds whatever was published on the graph: trail points that are not finite or lie
more than OFF_TABLE_M off the table, and grids whose data does not fill their size, are left out
instead of raising or overflowing.
"""
from collections import defaultdict
from pathlib import Path

import matplotlib

matplotlib.use('Agg')
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from roboroos_bringup.match_config import GRID_ROBOT_ID  # noqa: E402
from roboroos_common import field as geometry  # noqa: E402
from roboroos_common import topics  # noqa: E402
from roboroos_common.vocabulary import Team  # noqa: E402


def _draw_field(axes) -> None:
    half_l, half_w = geometry.FIELD_LENGTH_M / 2, geometry.FIELD_WIDTH_M / 2
    axes.add_patch(plt.Rectangle((-half_l, -half_w), 2 * half_l, 2 * half_w,
                                 color=(0.13, 0.44, 0.2), zorder=0))
    for sign in (-1, 1):
        axes.add_patch(plt.Rectangle((sign * half_l if sign > 0 else -half_l -
                                      geometry.GOAL_DEPTH_M, -geometry.GOAL_WIDTH_M / 2),
                                     geometry.GOAL_DEPTH_M, geometry.GOAL_WIDTH_M,
                                     color='0.4', zorder=0))
        axes.add_patch(plt.Rectangle((sign * half_l - (geometry.DEFENCE_AREA_DEPTH_M
                                                       if sign > 0 else 0),
                                      -geometry.DEFENCE_AREA_WIDTH_M / 2),
                                     geometry.DEFENCE_AREA_DEPTH_M,
                                     geometry.DEFENCE_AREA_WIDTH_M, fill=False,
                                     edgecolor='white', zorder=1))
    axes.set_xlim(-half_l - 0.2, half_l + 0.2)
    axes.set_ylim(-half_w - 0.05, half_w + 0.05)
    axes.set_aspect('equal')
    axes.set_xlabel('x (m), toward the opponent goal')
    axes.set_ylabel('y (m)')


_OUR_COLOURS = ('tab:blue', 'tab:green', 'tab:red', 'tab:purple', 'tab:cyan')
_PLACEMENT_JUMP_M = 0.15   # farther than anything moves between two ground-truth samples
OFF_TABLE_M = 1.0          # trail points farther off the table are no place in the plot


def _near_table(x_m: float, y_m: float) -> bool:
    return (abs(x_m) <= geometry.FIELD_LENGTH_M / 2 + OFF_TABLE_M
            and abs(y_m) <= geometry.FIELD_WIDTH_M / 2 + OFF_TABLE_M)   # False for nan too


def _continuous_segments(points: np.ndarray) -> list[np.ndarray]:
    """Split a trail where an object was placed by hand (a jump), so no line crosses the field."""
    if len(points) < 2:
        return [points]
    jumps = np.nonzero(np.linalg.norm(np.diff(points, axis=0), axis=1) > _PLACEMENT_JUMP_M)[0]
    return [segment for segment in np.split(points, jumps + 1) if len(segment) > 1]


def plot_trails(recording: dict, path: Path, title: str) -> None:
    """Robot and ball trails over the field from ground truth (the paper's Figures 5 and 6)."""
    truth = [m for _, m in recording.get(topics.GROUND_TRUTH, [])]
    trails = defaultdict(list)
    for frame in truth:
        for robot in frame.robots:
            if _near_table(robot.x, robot.y):
                trails[(robot.team, robot.id)].append((robot.x, robot.y))
        if _near_table(frame.ball.x, frame.ball.y):
            trails['ball'].append((frame.ball.x, frame.ball.y))
    figure, axes = plt.subplots(figsize=(10, 6))
    _draw_field(axes)
    for key, points in sorted(trails.items(), key=str):
        if key == 'ball':
            style = {'color': 'orange', 'lw': 1.2, 'label': 'ball'}
        elif key[0] == Team.OURS:
            style = {'color': _OUR_COLOURS[key[1] % len(_OUR_COLOURS)], 'lw': 1.0,
                     'label': f'robot {key[1]}'}
        else:
            style = {'color': '0.85', 'lw': 0.6, 'ls': '--'}
        for segment in _continuous_segments(np.array(points)):
            axes.plot(segment[:, 0], segment[:, 1], **style)
            style.pop('label', None)
    axes.set_title(title)
    if trails:
        axes.legend(loc='upper right', fontsize=7)
    figure.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(figure)


def plot_flood_fill(recording: dict, path: Path, robot_id: int = GRID_ROBOT_ID) -> bool:
    """Contour of one robot's flood-fill grid half way through the match (paper Figure 4)."""
    grids = [m for _, m in recording.get(
        f'{topics.robot_namespace(robot_id)}/{topics.ROBOT_GRID}', [])
        if m.info.width > 0 and m.info.height > 0
        and len(m.data) == m.info.width * m.info.height]
    if not grids:
        return False
    grid = grids[len(grids) // 2]
    values = np.array(grid.data, dtype=float).reshape(grid.info.height, grid.info.width)
    values[values < 0] = np.nan
    figure, axes = plt.subplots(figsize=(10, 6))
    xs = np.linspace(-geometry.FIELD_LENGTH_M / 2, geometry.FIELD_LENGTH_M / 2,
                     grid.info.width + 1)
    ys = np.linspace(-geometry.FIELD_WIDTH_M / 2, geometry.FIELD_WIDTH_M / 2,
                     grid.info.height + 1)
    mesh = axes.pcolormesh(xs, ys, values, cmap='viridis_r', shading='flat')
    centres_x, centres_y = (xs[:-1] + xs[1:]) / 2, (ys[:-1] + ys[1:]) / 2
    axes.contour(centres_x, centres_y, values, levels=12, colors='white', linewidths=0.5)
    figure.colorbar(mesh, ax=axes, label='flood-fill value (0 = goal cell, 100 = obstacle)')
    axes.set_aspect('equal')
    axes.set_title(f'robot {robot_id}: occupancy grid and flood fill (paper Figure 4)')
    figure.savefig(path, dpi=110, bbox_inches='tight')
    plt.close(figure)
    return True

