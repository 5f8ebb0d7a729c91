"""Field geometry and the 30x15 grid (roboroos_common.field)."""
import math

import numpy as np
import pytest

from roboroos_common import field


def test_grid_cell_sizes_cover_the_table():
    assert field.CELL_LENGTH_M * field.GRID_COLS == pytest.approx(field.FIELD_LENGTH_M)
    assert field.CELL_WIDTH_M * field.GRID_ROWS == pytest.approx(field.FIELD_WIDTH_M)


def test_robot_covers_a_whole_cell_in_any_orientation():
    # paper 3.2.1: "each robot occupies at least one cell maximally"
    smaller_side = min(field.ROBOT_LENGTH_M, field.ROBOT_WIDTH_M)
    assert smaller_side >= max(field.CELL_LENGTH_M, field.CELL_WIDTH_M)
    assert field.ROBOT_LENGTH_M * field.ROBOT_WIDTH_M <= 0.0180 + 1e-9   # rules: 180 cm^2


def test_world_to_cell_round_trip_returns_the_cell_centre():
    rng = np.random.default_rng(3)
    for _ in range(500):
        x = rng.uniform(-field.FIELD_LENGTH_M / 2, field.FIELD_LENGTH_M / 2)
        y = rng.uniform(-field.FIELD_WIDTH_M / 2, field.FIELD_WIDTH_M / 2)
        cell = field.world_to_cell(x, y)
        cx, cy = field.cell_centre(cell)
        assert abs(cx - x) <= field.CELL_LENGTH_M / 2 + 1e-9
        assert abs(cy - y) <= field.CELL_WIDTH_M / 2 + 1e-9
        assert field.world_to_cell(cx, cy) == cell


def test_corners_map_to_corner_cells():
    half_l, half_w = field.FIELD_LENGTH_M / 2, field.FIELD_WIDTH_M / 2
    assert field.world_to_cell(-half_l, -half_w) == field.Cell(0, 0)
    assert field.world_to_cell(half_l, half_w) == field.Cell(29, 14)
    assert field.world_to_cell(0.0, 0.0) == field.Cell(15, 7)


@pytest.mark.parametrize('x, y', [(1.5, 0.0), (0.0, -0.8), (math.nan, 0.0), (0.0, math.inf)])
def test_off_field_points_are_rejected_with_the_value(x, y):
    with pytest.raises(field.OutsideField, match='outside'):
        field.world_to_cell(x, y)


def test_cells_outside_the_grid_are_rejected():
    with pytest.raises(field.OutsideField, match='30x15'):
        field.cell_centre(field.Cell(30, 0))


def test_defence_areas_are_in_front_of_each_goal():
    assert field.in_defence_area(-1.3, 0.0, ours=True)
    assert not field.in_defence_area(-1.3, 0.0, ours=False)
    assert field.in_defence_area(1.3, 0.2, ours=False)
    assert not field.in_defence_area(-1.0, 0.0, ours=True)
    assert not field.in_defence_area(-1.3, 0.5, ours=True)


def test_wrap_angle_range():
    for angle in np.linspace(-10, 10, 101):
        wrapped = field.wrap_angle(angle)
        assert -math.pi < wrapped <= math.pi
        assert math.isclose(math.cos(wrapped), math.cos(angle), abs_tol=1e-9)
    assert field.wrap_angle(-math.pi) == math.pi
