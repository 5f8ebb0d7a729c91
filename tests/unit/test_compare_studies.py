"""One study on two engines side by side (roboroos_eval.compare, scripts/compare_studies.py):
the rows the fidelity tables of docs/results.md are printed from, and bad folders refused."""
import importlib.util
import json
from pathlib import Path

import pytest

from roboroos_eval import compare

# the script, loaded as test_cli_help.py loads the studies' scripts
_SPEC = importlib.util.spec_from_file_location(
    'compare_studies', Path(__file__).resolve().parents[2] / 'scripts' / 'compare_studies.py')
compare_studies = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(compare_studies)


def navigation(folder: Path, engine: str, efficiencies: list[float]) -> Path:
    runs = [{'name': f'static-{k:02d}', 'suite': 'static', 'variant': 'paper', 'reached': e > 0,
             'efficiency': e, 'collisions': k % 2, 'collisions_ours': 0, 'aligns': 2,
             'twitches': k % 3} for k, e in enumerate(efficiencies)]
    folder.mkdir()
    (folder / 'results.json').write_text(json.dumps({'engine': engine, 'runs': runs}))
    return folder


def kicking(folder: Path, engine: str, errors_deg: list[float]) -> Path:
    runs = [{'name': f'k{k}', 'variant': 'improved', 'kicked': k != 0, 'error_deg': -e}
            for k, e in enumerate(errors_deg)]
    folder.mkdir()
    (folder / 'results.json').write_text(json.dumps({'engine': engine, 'runs': runs}))
    return folder


def test_a_navigation_gap_comes_with_its_interval(tmp_path):
    arena = [0.5 + 0.01 * ((7 * k) % 30) for k in range(30)]
    same = compare.load(navigation(tmp_path / 'a', 'arena', arena))
    lower = compare.load(navigation(tmp_path / 'g', 'graph', [e - 0.2 for e in arena]))
    headers, rows = compare.rows([same, lower])
    first, second = (dict(zip(headers, row, strict=True)) for row in rows)
    assert (first['engine'], second['engine'], first['crossings']) == ('arena', 'graph', 30)
    assert abs(first['efficiency median'] - second['efficiency median'] - 0.2) < 1e-9
    assert first['median minus the first [95 %]'] == ''
    gap, interval = second['median minus the first [95 %]'].split(' ', 1)
    assert float(gap) == pytest.approx(-0.2)
    low, high = (float(v) for v in interval.strip('[]').split(','))
    assert low < -0.2 < high < 0.0
    assert first['contacts (ours)'] == '15 (0)' and first['twitches/run'] == 1.0


def test_kick_errors_are_absolute_and_only_of_kicks_made(tmp_path):
    errors = [90.0] + [float(k % 10) for k in range(1, 41)]   # the 90 deg run did not kick
    one = compare.load(kicking(tmp_path / 'a', 'arena', errors))
    two = compare.load(kicking(tmp_path / 'g', 'graph', [e + 3.0 for e in errors]))
    headers, rows = compare.rows([one, two])
    first, second = (dict(zip(headers, row, strict=True)) for row in rows)
    assert first['success'] == pytest.approx(40 / 41)
    assert first['|error| p95 deg'] < 10.0           # the 90 deg non-kick left out
    assert second['median minus the first [95 %]'].startswith('+3.000')
    assert second['p95 minus the first [95 %]'].startswith('+3.000')


def test_bad_folders_are_refused_naming_the_file(tmp_path, capsys):
    with pytest.raises(compare.StudyError, match='results.json'):
        compare.load(tmp_path)
    (tmp_path / 'results.json').write_text('{"runs": [{"x": 1}]}')
    with pytest.raises(compare.StudyError, match='neither navigation'):
        compare.load(tmp_path)
    nav = compare.load(navigation(tmp_path / 'n', 'arena', [0.5, 0.6]))
    kick = compare.load(kicking(tmp_path / 'k', 'arena', [1.0, 2.0]))
    with pytest.raises(compare.StudyError, match='different studies'):
        compare.rows([nav, kick])
    assert compare_studies.main([str(tmp_path / 'n'), str(tmp_path / 'missing')]) == 2
    assert 'missing' in capsys.readouterr().err
    assert compare_studies.main([str(tmp_path / 'n'), str(tmp_path / 'n')]) == 0
