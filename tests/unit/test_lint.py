"""ruff over everything we ship, as a test (STYLE.md: lint runs as a test too)."""
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def test_ruff_is_clean():
    ruff = Path(sys.executable).parent / 'ruff'
    result = subprocess.run([str(ruff), 'check', 'src', 'tests', 'scripts'], cwd=REPO,
                            capture_output=True, text=True)
    assert result.returncode == 0, result.stdout + result.stderr
