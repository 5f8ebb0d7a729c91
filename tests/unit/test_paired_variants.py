"""scripts/paired_variants.py: every variant plays the same seeds; a re-run plays nothing new."""
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / 'scripts' / 'paired_variants.py'
FIRST_SEEDS = (1000, 1017)


def _run(argv):
    return subprocess.run([sys.executable, str(SCRIPT), *argv], capture_output=True, text=True,
                          timeout=300, cwd=REPO)


def test_two_variants_on_the_same_seeds_and_a_rerun_from_the_rows(tmp_path):
    argv = ['paper', 'improved', '--matches', '2', '--half-length-s', '1', '--workers', '1',
            '--out', str(tmp_path)]
    first = _run(argv)
    assert first.returncode == 0, first.stderr
    rows = sorted(p.name for p in tmp_path.glob('*.json'))
    assert rows == sorted(f'{v}_chaser_{s}.json' for v in ('paper', 'improved')
                          for s in FIRST_SEEDS)
    assert '| paper |' in first.stdout and 'minus paper' in first.stdout
    stamps = {p: p.stat().st_mtime_ns for p in tmp_path.glob('*.json')}
    again = _run(argv)
    assert again.returncode == 0 and again.stdout == first.stdout
    assert {p: p.stat().st_mtime_ns for p in tmp_path.glob('*.json')} == stamps


def test_a_bad_variant_is_refused_before_anything_plays(tmp_path):
    result = _run(['improved', 'fastest', '--out', str(tmp_path / 'rows')])
    assert result.returncode == 2
    assert "variant 'fastest' is not paper, improved" in result.stderr
    assert not (tmp_path / 'rows').exists()


def test_a_kept_row_of_other_parameters_is_played_again(tmp_path):
    """A variant file changed since its rows were kept (or 'improved' redefined) plays anew:
    the row under the same name is not of this match."""
    variant = tmp_path / 'mine.yaml'
    variant.write_text('robot: {look_ahead_cells: 1}\n')
    argv = [str(variant), '--matches', '2', '--half-length-s', '1', '--workers', '1',
            '--out', str(tmp_path / 'rows')]
    assert _run(argv).returncode == 0
    row = tmp_path / 'rows' / f'mine_chaser_{FIRST_SEEDS[0]}.json'
    stamp = row.stat().st_mtime_ns
    variant.write_text('robot: {look_ahead_cells: 2}\n')
    assert _run(argv).returncode == 0
    assert row.stat().st_mtime_ns != stamp
    assert '"look_ahead_cells": 2' in row.read_text()
