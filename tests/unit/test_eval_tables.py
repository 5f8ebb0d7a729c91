"""Evaluation tables, variants and trail plots (roboroos_eval)."""
import json
import math

from roboroos_bringup.variants import VARIANTS
from roboroos_common.field import Cell
from roboroos_eval import plots, tables
from roboroos_maps.planner import PlannerConfig


def test_markdown_table_formats_numbers_and_nan():
    table = tables.markdown_table(['a', 'b'], [['x', 0.12345], ['y', math.nan], ['z', 1234.5]])
    assert table.splitlines() == ['| a | b |', '|---|---|', '| x | 0.123 |', '| y | nan |',
                                  '| z | 1234 |']


def test_quantile_ignores_runs_without_a_value():
    assert tables.quantile([1.0, math.nan, 3.0], 50) == 2.0
    assert math.isnan(tables.quantile([math.nan], 50))


def test_paper_variant_is_the_paper_team_and_both_set_the_same_parameters():
    assert VARIANTS['paper'].keys() == VARIANTS['improved'].keys() == {'robot', 'maps'}
    for node in ('robot', 'maps'):
        assert VARIANTS['paper'][node].keys() == VARIANTS['improved'][node].keys()
    paper = VARIANTS['paper']['robot']
    assert paper['motion_mode'] == 'paper' and paper['look_ahead_cells'] == 0
    assert paper['obstacle_prediction_s'] == 0.0 and not paper['kick_aim_for_ball_motion']
    # the paper's MAPS is MAPS's defaults (every attack option off)
    defaults = PlannerConfig()
    assert all(getattr(defaults, name) == value
               for name, value in VARIANTS['paper']['maps'].items())


def test_plot_trails_writes_a_png_with_two_panels_a_row(tmp_path):
    panel = {'title': 'run', 'trail': [(-1.0, 0.0), (0.0, 0.2)], 'obstacles': [(0.3, 0.1)],
             'goal': Cell(25, 7), 'ball': [(0.0, 0.0), (0.5, 0.0)],
             'notes': [(0.0, 0.2, 'case 4')]}
    moving = dict(panel, obstacles=[[(0.2, 0.2), (0.3, 0.25)]])
    path = tmp_path / 'figure.png'
    plots.plot_trails(path, [panel, moving, panel], 'three panels')
    assert path.read_bytes()[:8] == b'\x89PNG\r\n\x1a\n' and path.stat().st_size > 10_000


def test_write_results_writes_missing_values_as_null(tmp_path):
    path = tmp_path / 'results.json'
    tables.write_results(path, {'runs': [{'time_s': math.nan, 'reached': False},
                                              {'time_s': 2.5, 'reached': True}],
                                     'row': (1, math.nan)})
    assert json.loads(path.read_text()) == {
        'runs': [{'time_s': None, 'reached': False}, {'time_s': 2.5, 'reached': True}],
        'row': [1, None]}
