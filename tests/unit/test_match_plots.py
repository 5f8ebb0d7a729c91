"""The match's plots (roboroos_bringup.plots): Figure 4 from a grid message and the robot's status
(the robot's own flood fill, the path it walks), trails with the goals marked. Synthetic data."""
from types import SimpleNamespace

import numpy as np
from builtin_interfaces.msg import Time
from nav_msgs.msg import OccupancyGrid

from roboroos_bringup import plots
from roboroos_common import field, topics
from roboroos_msgs.msg import RefereeState, RobotStatus
from roboroos_robot.conversions import grid_to_msg
from roboroos_robot.flood_fill import flood_fill

GRID = f'{topics.robot_namespace(1)}/{topics.ROBOT_GRID}'
STATUS = f'{topics.robot_namespace(1)}/{topics.ROBOT_STATUS}'


def wall_grid(goal: field.Cell) -> OccupancyGrid:
    """A wall across the field at column 15, open only at the top row, as the robot sends it."""
    obstacles = np.zeros((field.GRID_ROWS, field.GRID_COLS), bool)
    obstacles[:-1, 15] = True
    return grid_to_msg(flood_fill(obstacles, goal), obstacles, Time())


def status_at(x_m: float, y_m: float, goal: field.Cell) -> RobotStatus:
    status = RobotStatus(robot_id=1, target_cell_x=goal.col, target_cell_y=goal.row)
    status.compensated_pose.x, status.compensated_pose.y = x_m, y_m
    return status


def test_figure_4_walks_the_robots_flood_fill_around_the_wall_to_the_goal(tmp_path):
    goal = field.Cell(25, 2)
    start_xy = field.cell_centre(field.Cell(5, 2))
    recording = {GRID: [(t, wall_grid(goal)) for t in (0, 10, 20)],
                 STATUS: [(t, status_at(*start_xy, goal)) for t in (1, 11, 21)]}
    obstacles, found_goal, start, _, values, path = plots.grid_figure_inputs(recording)
    assert found_goal == goal and start == field.Cell(5, 2) and values[goal.row, goal.col] == 0
    assert path[0] == start and path[-1] == goal
    assert not any(obstacles[cell.row, cell.col] for cell in path)
    assert any(cell.row == field.GRID_ROWS - 1 for cell in path)      # through the gap
    walked = [values[cell.row, cell.col] for cell in path]
    assert all(a > b for a, b in zip(walked, walked[1:], strict=False))   # steepest descent
    assert plots.plot_flood_fill(recording, tmp_path / 'flood_fill.png')
    assert (tmp_path / 'flood_fill.png').stat().st_size > 50_000


def test_goals_are_the_referees_score_changes():
    states = [RefereeState(), RefereeState(score_ours=1), RefereeState(score_ours=1),
              RefereeState(score_ours=1, score_theirs=1)]
    recording = {topics.REFEREE_STATE: list(enumerate(states))}
    assert plots._goals(recording) == [(1, 'ours 1:0'), (3, 'theirs 1:1')]


def test_trails_mark_time_and_goals(tmp_path):
    truth = []
    for i in range(200):                     # 20 s at 10 Hz, the ball rolling into their goal
        ball = SimpleNamespace(x=-1.0 + 0.012 * i, y=0.0)
        robot = SimpleNamespace(team=0, id=1, x=0.5, y=0.003 * i)
        truth.append((int(i * 1e8), SimpleNamespace(robots=[robot], ball=ball)))
    recording = {topics.GROUND_TRUTH: truth,
                 topics.REFEREE_STATE: [(int(19.5e9), RefereeState(score_ours=1))]}
    plots.plot_trails(recording, tmp_path / 'trails.png', 'synthetic')
    assert (tmp_path / 'trails.png').stat().st_size > 30_000
