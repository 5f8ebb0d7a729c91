"""Markdown tables, quantiles and results files of the scripts/eval_*.py studies (no ROS)."""
import json
import math
import statistics
from pathlib import Path

import numpy as np

from roboroos_common import intervals


def markdown_table(headers: list[str], rows: list[list]) -> str:
    def cell(value):
        if isinstance(value, float):
            return 'nan' if math.isnan(value) else f'{value:.3g}' if abs(value) < 100 \
                else f'{value:.0f}'
        return str(value)
    lines = ['| ' + ' | '.join(headers) + ' |', '|' + '---|' * len(headers)]
    lines += ['| ' + ' | '.join(cell(v) for v in row) + ' |' for row in rows]
    return '\n'.join(lines)


def write_results(path: Path, results: dict) -> None:
    """results as JSON, a missing value (nan: a run that never reached its goal, a kick that
    never happened) written as null: json would write the non-standard NaN."""
    def clean(value):
        if isinstance(value, float) and math.isnan(value):
            return None
        if isinstance(value, dict):
            return {key: clean(item) for key, item in value.items()}
        if isinstance(value, (list, tuple)):
            return [clean(item) for item in value]
        return value
    path.write_text(json.dumps(clean(results), indent=1, allow_nan=False))


def quantile(values, q: float) -> float:
    """The q-th percentile of the values that are not nan (nan when none is)."""
    finite = [v for v in values if not math.isnan(v)]
    return float(np.percentile(finite, q)) if finite else math.nan


def median_interval(values, seed: int = 1,
                    resamples: int = intervals.BOOTSTRAP_RESAMPLES) -> str:
    """'[low, high]': the 95 % percentile bootstrap interval of the median of the finite values
    (intervals.bootstrap_interval, the tournament's seeded bootstrap), '–' below two values."""
    interval = intervals.bootstrap_interval(values, seed, resamples, statistic=statistics.median)
    return '–' if interval is None else interval.text(digits=3)
