"""Match plots from the recording: trails over the field with time markers and the goals (paper
Figures 5 and 6) and one robot's flood-fill grid with each cell's value, the obstacles, the goal
cell and the path it gives (paper Figure 4). Field frame, metres; times in seconds from the
recording's first ground-truth state.

The recording holds whatever was published on the graph: trail points that are not finite or lie
more than OFF_TABLE_M off the table, and grids whose data does not fill their size, are left out
instead of raising or overflowing.
"""
import bisect
import math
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
from roboroos_robot import flood_fill  # noqa: E402

FIGURE_SIZE_IN = (13.0, 7.5)   # 1430 x 825 pixels at DPI: reads on a laptop screen
DPI = 110
TIME_MARK_PERIOD_S = 10.0      # a dot on every trail each this many seconds
GRID_OBSTACLE = 100            # the grid message's obstacle value (roboroos_robot.conversions)
_MAX_PATH_CELLS = geometry.GRID_COLS * geometry.GRID_ROWS
FIGURE_CANDIDATES = 200        # grids Figure 4 chooses from (a flood fill each)


def _draw_field(axes) -> None:
    half_l, half_w = geometry.HALF_LENGTH_M, geometry.HALF_WIDTH_M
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
    return (abs(x_m) <= geometry.HALF_LENGTH_M + OFF_TABLE_M
            and abs(y_m) <= geometry.HALF_WIDTH_M + OFF_TABLE_M)   # False for nan too


def _continuous_segments(points: np.ndarray) -> list[np.ndarray]:
    """Split a trail where an object was placed by hand (a jump), so no line crosses the field."""
    if len(points) < 2:
        return [points]
    jumps = np.nonzero(np.linalg.norm(np.diff(points, axis=0), axis=1) > _PLACEMENT_JUMP_M)[0]
    return [segment for segment in np.split(points, jumps + 1) if len(segment) > 1]


def _goals(recording: dict) -> list[tuple[int, str]]:
    """(log time ns, 'ours 1:0') of every score change the referee published."""
    goals, last = [], (0, 0)
    for log_time_ns, state in recording.get(topics.REFEREE_STATE, []):
        score = (int(state.score_ours), int(state.score_theirs))
        if score != last and sum(score) > sum(last):
            side = 'ours' if score[0] > last[0] else 'theirs'
            goals.append((log_time_ns, f'{side} {score[0]}:{score[1]}'))
        last = score
    return goals


def plot_trails(recording: dict, path: Path, title: str) -> None:
    """Robot and ball trails over the field from ground truth (the paper's Figures 5 and 6): a
    dot every TIME_MARK_PERIOD_S on each trail (the ball's labelled with the time), a star where
    the ball was when each goal was given."""
    truth = recording.get(topics.GROUND_TRUTH, [])
    start_ns = truth[0][0] if truth else 0
    trails, marks = defaultdict(list), defaultdict(list)
    next_mark_s = 0.0
    for log_time_ns, frame in truth:
        at_s = (log_time_ns - start_ns) * 1e-9
        marking = at_s >= next_mark_s
        if marking:
            next_mark_s += TIME_MARK_PERIOD_S * (1 + int((at_s - next_mark_s)
                                                         // TIME_MARK_PERIOD_S))
        for robot in frame.robots:
            if _near_table(robot.x, robot.y):
                trails[(robot.team, robot.id)].append((robot.x, robot.y))
                if marking:
                    marks[(robot.team, robot.id)].append((robot.x, robot.y, at_s))
        if _near_table(frame.ball.x, frame.ball.y):
            trails['ball'].append((frame.ball.x, frame.ball.y))
            if marking:
                marks['ball'].append((frame.ball.x, frame.ball.y, at_s))
    figure, axes = plt.subplots(figsize=FIGURE_SIZE_IN)
    _draw_field(axes)
    for key, points in sorted(trails.items(), key=str):
        if key == 'ball':
            style = {'color': 'orange', 'lw': 1.4, 'label': 'ball'}
        elif key[0] == Team.OURS:
            style = {'color': _OUR_COLOURS[key[1] % len(_OUR_COLOURS)], 'lw': 1.1,
                     'label': f'robot {key[1]}'}
        else:
            style = {'color': '0.85', 'lw': 0.6, 'ls': '--'}
        for segment in _continuous_segments(np.array(points)):
            axes.plot(segment[:, 0], segment[:, 1], **style)
            style.pop('label', None)
        dots = np.array(marks[key]).reshape(-1, 3)
        axes.plot(dots[:, 0], dots[:, 1], 'o', ms=3.5, color=style['color'], zorder=3)
        if key == 'ball':
            for x_m, y_m, at_s in dots:
                axes.annotate(f'{at_s:.0f} s', (x_m, y_m), xytext=(3, 3),
                              textcoords='offset points', fontsize=8, color='orange')
    balls = [(t, f.ball) for t, f in truth if _near_table(f.ball.x, f.ball.y)]
    for goal_ns, label in _goals(recording):
        before = [ball for t, ball in balls if t <= goal_ns]
        if not before:
            continue
        ball = before[-1]
        axes.plot(ball.x, ball.y, '*', ms=18, color='gold', mec='black', zorder=4)
        axes.annotate(f'goal {label} at {(goal_ns - start_ns) * 1e-9:.0f} s', (ball.x, ball.y),
                      xytext=(0, 14), textcoords='offset points', ha='center', fontsize=10,
                      fontweight='bold', color='black',
                      bbox={'boxstyle': 'round', 'fc': 'gold', 'alpha': 0.8})
    axes.set_title(f'{title}: trails from ground truth, a dot every '
                   f'{TIME_MARK_PERIOD_S:.0f} s, goals starred')
    if trails:
        axes.legend(loc='upper right', fontsize=9)
    figure.savefig(path, dpi=DPI, bbox_inches='tight')
    plt.close(figure)


def _filled(grid) -> bool:
    """A grid that fills its size and carries a flood fill (not all free-or-obstacle)."""
    if not (grid.info.width == geometry.GRID_COLS and grid.info.height == geometry.GRID_ROWS
            and len(grid.data) == grid.info.width * grid.info.height):
        return False
    values = set(grid.data)
    return 0 in values and any(0 < v < GRID_OBSTACLE for v in values)


def _nearest(samples: list, times_ns: list[int], at_ns: int):
    """The message of time-ordered (log time ns, message) samples nearest at_ns, or None;
    times_ns are the samples' times (made once by the caller: a match has thousands)."""
    if not samples:
        return None
    index = bisect.bisect_left(times_ns, at_ns)
    near = samples[max(0, index - 1):index + 1]
    return min(near, key=lambda sample: abs(sample[0] - at_ns))[1]


def _grid_inputs(grid, status):
    """(obstacles, goal, start, heading, values, path) of one grid message and the robot's
    status nearest it."""
    cells = np.array(grid.data, dtype=int).reshape(geometry.GRID_ROWS, geometry.GRID_COLS)
    obstacles = cells == GRID_OBSTACLE
    zero = np.argwhere(cells == 0)
    goal = geometry.Cell(int(zero[0][1]), int(zero[0][0]))
    start, heading_rad = None, 0.0
    if status is not None:
        target = geometry.Cell(int(status.target_cell_x), int(status.target_cell_y))
        if (0 <= target.col < geometry.GRID_COLS and 0 <= target.row < geometry.GRID_ROWS
                and cells[target.row, target.col] == 0):
            goal = target
        pose = status.compensated_pose
        if geometry.in_field(pose.x, pose.y):
            start = geometry.world_to_cell(pose.x, pose.y)
            heading_rad = float(pose.theta)
    values = flood_fill.flood_fill(obstacles, goal)
    return (obstacles, goal, start, heading_rad, values,
            _descent(values, obstacles, start, heading_rad))


def grid_figure_inputs(recording: dict, robot_id: int = GRID_ROBOT_ID):
    """What Figure 4 shows: of up to FIGURE_CANDIDATES grids of the robot spread over the
    match, the one whose path from the robot's cell (its status then) is longest: (obstacles
    (rows, cols) bool, goal Cell, start Cell or None, heading rad, values in cells from the
    robot's own flood fill, path [Cell] from start to goal), or None without a usable grid."""
    namespace = topics.robot_namespace(robot_id)
    grids = [(t, m) for t, m in recording.get(f'{namespace}/{topics.ROBOT_GRID}', [])
             if _filled(m)]
    if not grids:
        return None
    statuses = recording.get(f'{namespace}/{topics.ROBOT_STATUS}', [])
    stride = max(1, len(grids) // FIGURE_CANDIDATES)
    # from the middle on first: of equal paths, max() keeps the first
    spread = grids[len(grids) // 2::stride] + grids[:len(grids) // 2:stride]
    times_ns = [t for t, _ in statuses]
    candidates = [_grid_inputs(grid, _nearest(statuses, times_ns, at_ns))
                  for at_ns, grid in spread]
    return max(candidates, key=lambda inputs: len(inputs[5]))


def _descent(values, obstacles, start, heading_rad: float) -> list:
    """The cells the robot's choose_next_cell walks from start to the goal."""
    if start is None:
        return []
    path = [start]
    try:
        while len(path) < _MAX_PATH_CELLS:
            choice = flood_fill.choose_next_cell(values, obstacles, path[-1], heading_rad)
            if choice is None:
                break
            path.append(choice.cell)
            heading_rad = flood_fill.step_heading_rad(choice.step)
    except flood_fill.NavigationError:
        pass                                # the path so far: no way on from there
    return path


def plot_flood_fill(recording: dict, path: Path, robot_id: int = GRID_ROBOT_ID) -> bool:
    """One robot's occupancy grid and flood fill at its longest path of the match
    (grid_figure_inputs), as the paper's Figure 4: every free cell's value (cells of path
    length to the goal, recomputed from the grid's obstacles and goal by the robot's own flood
    fill), darker lower; obstacles black; the goal cell and the path of steepest descent from
    the robot's cell."""
    inputs = grid_figure_inputs(recording, robot_id)
    if inputs is None:
        return False
    obstacles, goal, start, _, values, cells = inputs
    shown = np.where(np.isfinite(values), values, np.nan)
    xs = np.linspace(-geometry.HALF_LENGTH_M, geometry.HALF_LENGTH_M,
                     geometry.GRID_COLS + 1)
    ys = np.linspace(-geometry.HALF_WIDTH_M, geometry.HALF_WIDTH_M,
                     geometry.GRID_ROWS + 1)
    figure, axes = plt.subplots(figsize=FIGURE_SIZE_IN)
    mesh = axes.pcolormesh(xs, ys, shown, cmap='Blues_r', shading='flat', vmin=0,
                           vmax=np.nanmax(shown) * 1.4, edgecolors='0.75', linewidth=0.3)
    axes.pcolormesh(xs, ys, np.where(obstacles, 1.0, np.nan), cmap='Greys', vmin=0, vmax=1,
                    shading='flat')
    for row in range(geometry.GRID_ROWS):
        for col in range(geometry.GRID_COLS):
            x_m, y_m = geometry.cell_centre(geometry.Cell(col, row))
            if obstacles[row, col]:
                label, colour = 'X', 'white'
            elif math.isfinite(values[row, col]):
                label, colour = f'{values[row, col]:.1f}', 'black'
            else:
                label, colour = '-', 'black'
            axes.text(x_m, y_m, label, ha='center', va='center', fontsize=7, color=colour)
    goal_x, goal_y = xs[goal.col], ys[goal.row]
    axes.add_patch(plt.Rectangle((goal_x, goal_y), xs[1] - xs[0], ys[1] - ys[0], fill=False,
                                 edgecolor='gold', lw=3, zorder=4, label='goal cell'))
    if cells:
        centres = np.array([geometry.cell_centre(cell) for cell in cells])
        axes.plot(centres[:, 0], centres[:, 1], '-o', color='red', lw=2.5, ms=4, zorder=5,
                  label=f'path ({len(cells) - 1} steps)')
        axes.plot(*centres[0], 's', color='red', ms=12, mfc='none', mew=2, zorder=5,
                  label="robot's cell")
    figure.colorbar(mesh, ax=axes, label='flood-fill value (cells to the goal)', shrink=0.8)
    axes.set_xlim(xs[0], xs[-1])
    axes.set_ylim(ys[0], ys[-1])
    axes.set_aspect('equal')
    axes.set_xlabel('x (m), toward the opponent goal')
    axes.set_ylabel('y (m)')
    axes.legend(loc='upper left', bbox_to_anchor=(0.0, -0.08), ncol=3, fontsize=9)
    axes.set_title(f'robot {robot_id}: occupancy grid (X: obstacle) and flood fill at its '
                   'longest path of the match (paper Figure 4)')
    figure.savefig(path, dpi=DPI, bbox_inches='tight')
    plt.close(figure)
    return True
