"""scripts/bench_yardstick.py refuses a bad reference or pass count before anything runs."""
import subprocess
import sys
from pathlib import Path

SCRIPT = Path(__file__).resolve().parents[2] / 'scripts' / 'bench_yardstick.py'


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True,
                          timeout=60)


def test_a_reference_that_is_no_commit_is_refused_naming_the_flag():
    result = run('--reference', 'no-such-commit-anywhere')
    assert result.returncode == 2
    assert '--reference' in result.stderr and 'no-such-commit-anywhere' in result.stderr


def test_zero_passes_are_refused_naming_the_flag():
    result = run('--passes', '0')
    assert result.returncode == 2
    assert '--passes' in result.stderr
